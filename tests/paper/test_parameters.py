"""``fjdsc.paper.parameters``: the paper's printed θ against fjdsc's values."""

from __future__ import annotations

from fjdsc.paper.parameters import agrees_with_print, parameter_table
from tests.paper.synthetic import pulse, record


def test_paper_theta_agreement_is_to_printed_digits(baseline_setup):
    """A value agrees with the paper when it rounds to the printed digits; 2.754 does not round to 2.84."""
    assert agrees_with_print(0.76596527, "0.766") and agrees_with_print(0.93312, "0.9331")
    assert not agrees_with_print(2.75383, "2.84")
    assert agrees_with_print(0.0, "0") and not agrees_with_print(1e-6, "0")
    table, notes = parameter_table([record(baseline_setup, "baseline", pulse(0.1, 0.01))])
    first = table.rows[0]
    assert first[3] == "2.84" and first[5].startswith("no") and notes
