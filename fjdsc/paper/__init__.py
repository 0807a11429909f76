"""The paper's section 4 reproduced: its runs, figures and claims, and the report of ``fjdsc reproduce``."""
