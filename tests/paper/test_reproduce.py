"""``fjdsc reproduce``: runs, report sections and figures, claims, parameters, reproducibility, CLI errors."""

from __future__ import annotations

import contextlib
import hashlib
import io
import json
import re
from pathlib import Path

import numpy as np
import pytest
import yaml

from fjdsc._resources import configs_dir
from fjdsc.cli.main import EXIT_USER_ERROR, main
from fjdsc.config import load_experiment
from fjdsc.experiment.build import build
from fjdsc.paper.builder import SECTION_KEYS
from fjdsc.paper.citation import PAPER_AUTHORS, PAPER_TITLE, paper_citation
from fjdsc.paper.claims import CLAIMS
from fjdsc.paper.evidence import Verdict
from fjdsc.paper.reproduce import paper_configs, run_experiments
from fjdsc.paper.sections.paper_figures import PAPER_FIGURES
from fjdsc.report.document import BulletList, Document, Paragraph, Section, Table
from fjdsc.report.provenance import PACKAGE_DIR, deterministic_metrics
from fjdsc.report.render import render_html

SHORT = 0.3  # [s] simulated per run
SIGNAL_FIGURES = ("torque_baseline", "torque_start", "theta_hat_baseline", "theta_error", "lyapunov")
ROOT = Path(__file__).resolve().parents[2]
#: The packages of the report: the document layer and the paper.
#: Keys every CITATION.cff must have (Citation File Format 1.2.0), and every entry of its references.
CFF_KEYS = ("cff-version", "message", "title", "authors")
CFF_REFERENCE_KEYS = ("type", "title", "authors")


@pytest.fixture(scope="module")
def short_report(tmp_path_factory):
    """One ``fjdsc reproduce --duration 0.3 --jobs 2`` through the command line: (output folder, stdout)."""
    out = tmp_path_factory.mktemp("reproduce") / "out"
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        code = main(["reproduce", "--out", str(out), "--duration", str(SHORT), "--jobs", "2"])  # worker processes
    assert code == 0, buf.getvalue()
    return out, buf.getvalue()


def _section(md: str, key: str) -> str:
    """The Markdown text of one section."""
    start = md.index(f'<a id="{key}"></a>')
    nxt = md.find('<a id="', start + 1)
    return md[start : nxt if nxt > 0 else len(md)]


def test_every_paper_experiment_gets_a_run_folder(short_report):
    """Each config of configs/paper/ is run and written as a run folder with metrics, series and config."""
    out, stdout = short_report
    for config in paper_configs():
        folder = out / config.stem
        for name in ("metrics.json", "timeseries.csv", "config.yaml"):
            assert (folder / name).is_file(), folder / name
        assert json.loads((folder / "metrics.json").read_text())["sim_time_s"] == pytest.approx(SHORT)
        assert not list(folder.glob("*.png")), "the report draws each run; its folder holds no second drawing"
        assert config.stem in stdout


def test_markdown_has_every_section_and_figure(short_report):
    """report.md has each section heading and references every figure as an existing PNG."""
    out, _ = short_report
    md = (out / "report.md").read_text(encoding="utf-8")
    for key in SECTION_KEYS:
        assert f'<a id="{key}"></a>' in md, key
    assert md.count("\n## ") == len(SECTION_KEYS)
    for key in PAPER_FIGURES + SIGNAL_FIGURES:
        assert f"](figures/{key}.png)" in md, key
        png = (out / "figures" / f"{key}.png").read_bytes()
        assert png.startswith(b"\x89PNG\r\n\x1a\n")
    assert "Figure 2" in _section(md, "figures") and "Figure 5" in _section(md, "figures")


def test_html_is_self_contained(short_report):
    """report.html embeds every figure as base64 PNG and references nothing over http(s)."""
    out, _ = short_report
    page = (out / "report.html").read_text(encoding="utf-8")
    for key in SECTION_KEYS:
        assert f'<section id="{key}">' in page, key
    for key in PAPER_FIGURES + SIGNAL_FIGURES:
        assert re.search(rf'<figure id="{key}"><img [^>]*src="data:image/png;base64,[A-Za-z0-9+/=]+"', page), key
    assert not re.search(r"https?://", page, re.IGNORECASE)
    assert not re.search(r"<(script|link|iframe)\b", page, re.IGNORECASE)
    srcs = re.findall(r'src="([^"]*)"', page)
    assert srcs and all(s.startswith("data:image/png;base64,") for s in srcs)


def test_claims_table_lists_every_claim_with_a_verdict(short_report):
    """Every claim appears in the claims section and claims.json with one of the three verdicts."""
    out, _ = short_report
    md = _section((out / "report.md").read_text(encoding="utf-8"), "claims")
    data = json.loads((out / "claims.json").read_text(encoding="utf-8"))
    assert [d["key"] for d in data] == [cl.key for cl in CLAIMS]
    allowed = {v.value for v in Verdict}
    for d in data:
        assert d["verdict"] in allowed
        assert f"(`{d['key']}`)" in md
    by_key = {d["key"]: d["verdict"] for d in data}
    # Runs of 0.3 s cannot decide claims about the last second or the first full period.
    for key in ("fig2_small", "beginning_15", "insignificant", "fig5_weak"):
        assert by_key[key] == Verdict.CANNOT_BE_CHECKED.value
    # ... nor compare controllers (tests/paper/test_comparison_claims.py judges them on given rows).
    for key in ("nn_error", "nn_time", "abstract_faster", "faster", "less_error", "easier_gains"):
        assert by_key[key] == Verdict.CANNOT_BE_CHECKED.value


def test_parameter_section_shows_paper_and_fjdsc_values(short_report):
    """The parameter section lists the paper's θ1..θ4, fjdsc's β with its expressions, and flags 2.84."""
    out, _ = short_report
    md = _section((out / "report.md").read_text(encoding="utf-8"), "parameters")
    setup = build(load_experiment("paper/baseline"))
    for expr in setup.base.expressions():
        assert expr in md
    for printed in ("2.84", "0.9331", "0.2197", "0.0197", "1.42", "2.27"):
        assert printed in md
    assert f"{setup.nominal.theta1[0]:.6g}" in md
    assert "fractions of its printed θ1" in md


def test_reproducibility_section_records_command_versions_and_digests(short_report):
    """The command, versions of fjdsc/numpy/scipy/pin/python and each config's SHA-256 are recorded."""
    out, _ = short_report
    md = _section((out / "report.md").read_text(encoding="utf-8"), "reproducibility")
    assert f"fjdsc reproduce --out <report folder> --duration {SHORT:g}" in md
    for package in ("python", "fjdsc", "numpy", "scipy", "pin"):
        assert f"| {package} |" in md
    for config in (configs_dir() / "paper").glob("*.yaml"):
        assert hashlib.sha256(config.read_bytes()).hexdigest() in md


#: Width of the browser window the report must fit [px].
WINDOW_PX = 1000


def _scroll_width(browser, page_file: Path) -> int:
    """document.documentElement.scrollWidth of a page in a WINDOW_PX-wide chromium window [px]."""
    page = browser.new_page(viewport={"width": WINDOW_PX, "height": 800})
    try:
        page.goto(page_file.resolve().as_uri())
        return int(page.evaluate("document.documentElement.scrollWidth"))
    finally:
        page.close()


def test_html_fits_a_1000_px_window(short_report, browser, tmp_path):
    """report.html, and a page of unbroken 400-character tokens in text, lists, tables and code, need no
    horizontal scrolling in a 1000-px-wide chromium window."""
    out, _ = short_report
    assert _scroll_width(browser, out / "report.html") <= WINDOW_PX
    token = "a1b2c3d4" * 50
    section = Section("s", "S " + token)
    section.add(
        Paragraph(f"{token} `{token}` **{token}**"),
        BulletList((token, f"`/{token}/{token}.yaml`")),
        Table(("run", "config", "digest") * 3, ((token, f"`{token}`", token) * 3,), token),
    )
    page = tmp_path / "wide.html"
    page.write_text(render_html(Document("t", [section])), encoding="utf-8")
    assert _scroll_width(browser, page) <= WINDOW_PX


def test_report_prints_no_absolute_local_path(short_report):
    """Neither report.md nor report.html names the output folder, fjdsc's folder or the home folder absolutely."""
    out, _ = short_report
    local = {str(out.absolute()), str(out.resolve()), str(PACKAGE_DIR), str(PACKAGE_DIR.parent), str(Path.home())}
    for name in ("report.md", "report.html"):
        text = (out / name).read_text(encoding="utf-8")
        for path in local - {"/"}:
            assert path not in text, (name, path)
    md = (out / "report.md").read_text(encoding="utf-8")
    assert "`<fjdsc checkout>/configs/paper/baseline.yaml`" in md or "`fjdsc/bundled/configs/paper/baseline.yaml`" in md


def test_report_cites_the_paper_as_citation_cff_does(short_report):
    """CITATION.cff has the keys CFF 1.2.0 requires, its paper entry is the report's, and the report cites it."""
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text(encoding="utf-8"))
    for key in CFF_KEYS:
        assert cff.get(key), key
    assert cff["cff-version"] == "1.2.0"
    pyproject = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    assert f'version = "{cff["version"]}"' in pyproject and f'license = {{ text = "{cff["license"]}" }}' in pyproject
    assert (ROOT / "LICENSE").read_text(encoding="utf-8").startswith("BSD 3-Clause License")
    for ref in cff["references"]:
        for key in CFF_REFERENCE_KEYS:
            assert ref.get(key), key
    paper = next(ref for ref in cff["references"] if ref["title"] == PAPER_TITLE)
    assert [(a["given-names"], a["family-names"]) for a in paper["authors"]] == list(PAPER_AUTHORS)
    out, _ = short_report
    for name in ("report.md", "report.html"):
        assert paper_citation() in (out / name).read_text(encoding="utf-8"), name


def test_two_runs_give_identical_metrics(short_report, tmp_path):
    """Running the paper configs again gives the same metrics, wall times excluded."""
    out, _ = short_report
    again = run_experiments(paper_configs(), tmp_path, SHORT)
    assert again
    for record in again:
        first = json.loads((out / record.name / "metrics.json").read_text())
        second = json.loads((tmp_path / record.name / "metrics.json").read_text())
        assert deterministic_metrics(first) == deterministic_metrics(second), record.name
        assert first["wall_time_s"] > 0 and second["wall_time_s"] > 0


@pytest.mark.parametrize("argv", [["--duration", "-1"], ["--duration", "nan"], ["--duration", "0"]])
def test_bad_duration_is_one_line_exit_2(argv, tmp_path, capsys):
    """A non-positive or non-finite --duration prints one line and exits 2, writing nothing."""
    out = tmp_path / "out"
    assert main(["reproduce", "--out", str(out), *argv]) == EXIT_USER_ERROR
    err = capsys.readouterr().err.strip()
    assert err.startswith("fjdsc: error:") and "--duration" in err and len(err.splitlines()) == 1
    assert not out.exists()


def test_output_path_that_is_a_file_is_one_line_exit_2(tmp_path, capsys):
    """An --out that names a file prints one line and exits 2."""
    target = tmp_path / "file.txt"
    target.write_text("x")
    assert main(["reproduce", "--out", str(target), "--duration", "0.1"]) == EXIT_USER_ERROR
    err = capsys.readouterr().err.strip()
    assert "not a folder" in err and len(err.splitlines()) == 1


def test_bad_job_count_is_one_line_exit_2(tmp_path, capsys):
    """A --jobs that is not a whole number >= 1 prints one line naming --jobs and exits 2, writing nothing."""
    for bad in ("0", "-3", "two"):
        out = tmp_path / bad
        assert main(["reproduce", "--out", str(out), "--jobs", bad]) == EXIT_USER_ERROR
        err = capsys.readouterr().err.strip()
        assert "--jobs" in err and "whole number" in err and len(err.splitlines()) == 1, err
        assert not out.exists()


# -- in worker processes or one after the other: the same report -----------------------------
def _verdicts(folder: Path) -> dict[str, str]:
    return {c["key"]: c["verdict"] for c in json.loads((folder / "claims.json").read_text())}


def test_serial_path_gives_the_verdicts_and_numbers_of_the_parallel_one(short_report, tmp_path):
    """``--jobs 1`` (everything here, one after the other) gives the verdicts, run metrics and compared rows of
    ``--jobs 2`` (worker processes), to the integrator's accuracy: only where the work runs differs."""
    out, _ = short_report
    serial = tmp_path / "serial"
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert main(["reproduce", "--out", str(serial), "--duration", str(SHORT), "--jobs", "1"]) == 0, buf.getvalue()
    assert _verdicts(serial) == _verdicts(out)
    for config in paper_configs():
        a, b = (json.loads((d / config.stem / "metrics.json").read_text()) for d in (out, serial))
        for key in ("max_abs_error", "rms_error", "max_abs_torque", "final_theta_hat"):
            np.testing.assert_allclose(b[key], a[key], rtol=1e-5, atol=1e-12, err_msg=f"{config.stem} {key}")
    rows = [json.loads((d / "compare" / "compare.json").read_text())["controllers"] for d in (out, serial)]
    assert [(r["controller"], r["status"]) for r in rows[1]] == [(r["controller"], r["status"]) for r in rows[0]]
    for a, b in zip(*rows):
        if a["status"] != "failed":
            np.testing.assert_allclose(b["max_abs_error"], a["max_abs_error"], rtol=1e-5, err_msg=a["controller"])
    assert (serial / "report.html").is_file() and sorted(p.name for p in (serial / "figures").iterdir()) == sorted(
        p.name for p in (out / "figures").iterdir())


def _alive(pid: int) -> bool:
    """Whether process ``pid`` exists and is not a zombie."""
    status = Path(f"/proc/{pid}/status")
    try:
        return "\tZ" not in next(line for line in status.read_text().splitlines() if line.startswith("State:"))
    except (OSError, StopIteration):
        return False


@pytest.mark.skipif(not Path("/proc/self/status").is_file(), reason="reads the process table from /proc")
def test_an_interrupted_parallel_reproduce_exits_130_keeps_the_old_report_and_ends_its_workers(short_report, tmp_path):
    """SIGTERM while the worker processes run: exit 130, the earlier report whole, no worker left running."""
    import shutil
    import signal
    import subprocess
    import sys

    out, _ = short_report
    target = tmp_path / "report"
    shutil.copytree(out, target, symlinks=True)
    before = {p.relative_to(target): p.read_bytes() for p in target.rglob("*") if p.is_file()}
    proc = subprocess.Popen([sys.executable, "-m", "fjdsc.cli.main", "reproduce", "--out", str(target), "--duration",
                             str(SHORT), "--jobs", "2"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert proc.stdout.readline().startswith("baseline:")  # a paper run is in: the workers are under way
        children = Path(f"/proc/{proc.pid}/task/{proc.pid}/children").read_text().split()
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=600)  # a guard against a hang, not a measurement
    finally:
        proc.kill()
    assert proc.returncode == 130, err
    assert {p.relative_to(target): p.read_bytes() for p in target.rglob("*") if p.is_file()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report"]  # no half-written folder beside it
    assert children and not [pid for pid in children if _alive(int(pid))]


# -- the torque bursts: long runs, their cause, and the projected runs ------------------------------
def test_report_has_the_burst_claims_and_section(short_report):
    """The claims table lists the 20 s, cause and projection rows beside `bounded`; the bursts section and the
    reading of eqs. 17/38 are in the report; the paper's literal initial vectors are run."""
    out, _ = short_report
    md = (out / "report.md").read_text(encoding="utf-8")
    keys = [d["key"] for d in json.loads((out / "claims.json").read_text(encoding="utf-8"))]
    at = keys.index("bounded")
    assert keys[at + 1 : at + 4] == ["bounded_20s", "bursts_cause", "bounded_projection"]
    by_key = {d["key"]: d["verdict"] for d in json.loads((out / "claims.json").read_text(encoding="utf-8"))}
    for key in ("bounded_20s", "bursts_cause", "bounded_projection"):  # 0.3 s runs cannot decide 20 s claims
        assert by_key[key] == Verdict.CANNOT_BE_CHECKED.value
    section = _section(md, "bursts")
    assert "](figures/bursts_disturbance.png)" in section and "bounded/disturbance" in section
    assert "θ̃ = θ̂ − θ" in _section(md, "parameters") and "eq. (38) is right" in _section(md, "parameters")
    assert (out / "initial_50_literal").is_dir() and (out / "initial_80_literal").is_dir()
    assert "outside the paper's own stability conditions" in _section(md, "claims")


