"""The sections of the report of ``fjdsc reproduce``, one module each."""
