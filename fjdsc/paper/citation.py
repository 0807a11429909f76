"""The paper reproduced: its title and authors, and the reference line the report cites it by.

The paper's text gives no journal, year, volume, pages or DOI; ``CITATION.cff`` holds the same data.
"""

from __future__ import annotations

#: The paper's title, as its text gives it.
PAPER_TITLE = "Adaptive dynamic surface control of a flexible-joint robot with parametric uncertainties"
#: (given names, family name) of the five people the paper's "Contributors" section names, in its order.
PAPER_AUTHORS = (("Chenggang", "Li"), ("Wen", "Cui"), ("Dengdeng", "Yan"), ("Yan", "Wang"), ("Chunming", "Wang"))


def paper_citation() -> str:
    """The paper as a reference line: "Li, C., Cui, W., ... and Wang, C. “Title”"."""
    names = [f"{family}, {given[0]}." for given, family in PAPER_AUTHORS]
    return f"{', '.join(names[:-1])} and {names[-1]} “{PAPER_TITLE}”"
