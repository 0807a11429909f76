"""No measured figure in the prose of README.md or docs/: measurements come from saved data, through generated blocks.

A *figure* is a number with a decimal point or an exponent, or a number with a unit (s, ms, µs, Hz,
kHz, %, ×, "times", rad, N.m, GB, ...), or a count of outcomes ("13 of 18", "18 hold"). Outside the
generated blocks (each between two ``<!-- ... -->`` markers, rendered by ``tools/docs.py`` from data saved
under ``benchmarks/results/``; a test runs its ``--check``), outside code and inline code, a figure may only be
an *input*: a value of a bundled config, a number printed in the paper, or one of ``STATED`` below, each with the
reason it is not a measurement. Anything else is a measurement typed by hand, which drifts from what the code
gives: render it from saved data, or say it without a number.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
#: Pages written whole by a generator from saved data (and held to it by their own tests).
GENERATED_PAGES = {"docs/real_loop.md": "rendered whole by tools/docs.py from benchmarks/results/real_loop.json "
                                         "(tests/docs/test_real_loop_doc.py)"}
PAGES = ["README.md", "examples/README.md", *sorted(str(p.relative_to(ROOT)) for p in (ROOT / "docs").glob("*.md"))]

#: Figures that are not measurements, with the reason.
STATED: dict[str, str] = {
    "3.10": "the oldest Python the package supports (pyproject's requires-python)",
    "3.11": "a Python version named in the install notes",
    "3.12": "a Python version named in the install notes",
    "3.13": "a Python version named in the install notes",
    "3.14": "a Python version named in the install notes",
    "2.28": "the glibc version Pinocchio's wheels require",
    "4.1": "the pin version the notes name",
    "3.9": "a version named in the install notes",
    "10.9": "the macOS version Pinocchio's wheels require",
    "127.0": "the loopback address 127.0.0.1",
    "1e-9": "the tolerance tests/loop_effects/test_effects.py holds the two engines to",
    "1e-10": "the tolerance tests/model/test_symbolic.py holds the graph to Pinocchio at",
    "76": "tanh(1) of the Coulomb term's smoothing (docs/loop_effects.md), arithmetic",
    "99.5": "tanh(3) of the Coulomb term's smoothing (docs/loop_effects.md), arithmetic",
    "4.5": "3 % of UR5's URDF effort limit of 150 N.m (docs/loop_effects.md), arithmetic",
    "0.84": "3 % of UR5's URDF effort limit of 28 N.m (docs/loop_effects.md), arithmetic",
    "8 MB": "the bound on generated C, fjdsc.native.MAX_SOURCE_BYTES (checked below)",
}

_UNIT = (r"%|×|x\b|times\b|s\b|ms\b|µs\b|us\b|Hz\b|kHz\b|MHz\b|GB\b|MB\b|KB\b|1/s\b|rad/s\b|rad\b|N·m\b|N\.m\b|"
         r"kg\.m²|kg\.m\^2|kg\b|m/s\^2|steps\b|runs\b|claims\b|hold\b|diverge\w*|of\s+(?:the\s+)?\d+")
_NUMBER = r"(?<![\w.\-/^])[-−+]?\d+(?:,\d{3})*(?:\.\d+)?(?:e[-+]?\d+)?"
_FIGURE = re.compile(rf"({_NUMBER})(\s?(?:{_UNIT}))?")
_SCALE = {"ms": 1e-3, "µs": 1e-6, "us": 1e-6, "kHz": 1e3, "MHz": 1e6, "%": 1e-2}


def prose_lines(text: str):
    """(line number, text) of the prose: no code, no inline code, no generated block."""
    fenced, block, indented = False, False, False
    previous_blank = True
    for number, line in enumerate(text.splitlines(), 1):
        stripped = line.strip()
        indented = line.startswith("    ") and (previous_blank or indented)  # an indented code block
        previous_blank = not stripped
        if stripped.startswith("```"):
            fenced = not fenced
            continue
        if fenced or indented:
            continue
        if stripped.startswith("<!--"):
            block = not re.search(r"\bend\b", stripped)
            continue
        if block:
            continue
        yield number, re.sub(r"`[^`]*`", "", line)


def figures(line: str) -> list[tuple[str, float, str]]:
    """The figures of a prose line: (as written, value, unit)."""
    out = []
    for m in _FIGURE.finditer(line):
        written, unit = m.group(1), (m.group(2) or "").strip()
        if not unit and not re.search(r"[.e]", written):
            continue  # a bare integer: a count, an equation or section number
        out.append((m.group(0).strip(), float(written.replace("−", "-").replace(",", "")), unit))
    return out


def _numbers_of(value) -> set[float]:
    if isinstance(value, bool):
        return set()
    if isinstance(value, (int, float)):
        return {float(value)}
    if isinstance(value, dict):
        return set().union(*(_numbers_of(v) for v in value.values())) if value else set()
    if isinstance(value, list):
        return set().union(*(_numbers_of(v) for v in value)) if value else set()
    if isinstance(value, str):
        return {float(s) for s in re.findall(r"\d+(?:\.\d+)?(?:e[-+]?\d+)?", value)}
    return set()


def input_values() -> set[float]:
    """Every number of a bundled config (its values, not its comments)."""
    values: set[float] = set()
    for path in (ROOT / "configs").rglob("*.yaml"):
        values |= _numbers_of(yaml.safe_load(path.read_text()))
    return values


def paper_figures() -> set[tuple[float, str]]:
    """The paper's own figures, with their units: what a page may quote of it ("5%", "0.1 s")."""
    paper = ROOT.parent / "shared" / "paper" / "adaptive-dsc-flexible-joint-robot.txt"
    if not paper.exists():
        return set()
    return {(value, unit) for line in paper.read_text().splitlines() for _, value, unit in figures(line) if unit}


def is_input(value: float, unit: str, inputs: set[float], quoted: set[tuple[float, str]] = frozenset()) -> bool:
    """Whether a figure is an input: a config value (in the config's units or as written), or a figure of the paper."""
    if (abs(value), unit) in quoted:
        return True
    candidates = {abs(value), abs(value) * _SCALE.get(unit, 1.0)}
    return any(math.isclose(c, v, rel_tol=1e-9, abs_tol=1e-15) for c in candidates for v in inputs)


@pytest.fixture(scope="module")
def inputs() -> set[float]:
    return input_values()


@pytest.fixture(scope="module")
def quoted() -> set[tuple[float, str]]:
    return paper_figures()


@pytest.mark.parametrize("page", PAGES)
def test_prose_states_no_measured_figure(page, inputs, quoted):
    """Every figure in a page's prose is an input; measurements live in generated blocks only."""
    path = ROOT / page
    if not path.exists() or page in GENERATED_PAGES:
        pytest.skip(GENERATED_PAGES.get(page, "no such page"))
    typed = [f"{page}:{n}: {written}" for n, line in prose_lines(path.read_text())
             for written, value, unit in figures(line)
             if written not in STATED and written.split()[0] not in STATED
             and not is_input(value, unit, inputs, quoted)]
    assert not typed, ("figures typed by hand, not from saved data (render them in a generated block, or say them "
                       "without a number):\n" + "\n".join(typed))


def test_the_check_catches_a_typed_measurement(inputs):
    """A measured figure typed into prose is caught; a config value and a generated block are not."""
    page = ("The run takes 20.7 s and holds 13 of 18.\n"
            "<!-- generated:x (tools/docs.py) -->\nIt took 33.2 s.\n<!-- generated:x end -->\n\n"
            "    fjdsc run paper/baseline --duration 99.5\n\n"
            "The loop runs at 1 kHz with `tau1 = 0.00123`.\n")
    found = [w for _, line in prose_lines(page) for w, value, unit in figures(line)
             if not is_input(value, unit, inputs)]
    assert found == ["20.7 s", "13 of 18"]


def test_stated_arithmetic_is_right():
    """The STATED figures that are arithmetic are what the arithmetic gives."""
    assert round(100 * math.tanh(1)) == 76 and round(100 * math.tanh(3), 1) == 99.5
    assert math.isclose(0.03 * 150, 4.5) and math.isclose(0.03 * 28, 0.84)


def test_stated_code_constants_are_the_code_s():
    """The STATED figures that are constants of the code are what the code holds."""
    from fjdsc.native import MAX_SOURCE_BYTES

    assert MAX_SOURCE_BYTES == 8_000_000
