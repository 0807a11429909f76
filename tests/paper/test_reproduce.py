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

from fjdsc.cli.main import EXIT_USER_ERROR, main
from fjdsc.config import load_experiment
from fjdsc.experiment.build import build, run
from fjdsc.paper import criteria as c
from fjdsc.paper.claims import CLAIMS, evaluate_claim
from fjdsc.paper.content import PAPER_AUTHORS, PAPER_FIGURES, PAPER_TITLE, SECTION_KEYS, paper_citation
from fjdsc.paper.criteria import Evidence, Verdict
from fjdsc.report.document import BulletList, Document, Paragraph, Section, Table
from fjdsc.paper.parameters import agrees_with_print, parameter_table
from fjdsc.report.provenance import PACKAGE_DIR, deterministic_metrics, shown_path
from fjdsc.paper.records import RunRecord, count_law_calls
from fjdsc.report.render import render_html, render_markdown
from fjdsc.paper.reproduce import paper_configs, run_experiments
from fjdsc._resources import configs_dir
from fjdsc.runs.metrics import compute_metrics
from fjdsc.simulation.result import Result, SolverStats

SHORT = 0.3  # [s] simulated per run
SIGNAL_FIGURES = ("torque_baseline", "torque_start", "theta_hat_baseline", "theta_error", "lyapunov")
ROOT = Path(__file__).resolve().parents[2]
REPORT_DIR = ROOT / "fjdsc" / "report"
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


def test_shown_path_is_relative_or_names_its_root(tmp_path):
    """Paths in the report folder are relative; the package's, site-packages' and others' are never absolute."""
    import sysconfig

    assert shown_path(tmp_path / "baseline" / "config.yaml", tmp_path) == "baseline/config.yaml"
    assert shown_path(tmp_path, tmp_path) == "<report folder>"
    assert shown_path(PACKAGE_DIR / "bundled" / "x.urdf", tmp_path) == "fjdsc/bundled/x.urdf"
    site = Path(sysconfig.get_paths()["purelib"])
    if not PACKAGE_DIR.is_relative_to(site):
        assert shown_path(site / "cmeel.prefix" / "a.urdf", tmp_path) == "<site-packages>/cmeel.prefix/a.urdf"
    assert shown_path("/nowhere/robots/arm.urdf", tmp_path) == "<elsewhere>/arm.urdf"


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


def test_a_diverged_law_is_run_once_in_the_cost_timing(monkeypatch, tmp_path):
    """compare times a law's run on a second run, except a law that diverged: its only run is its cost."""
    import fjdsc.compare.run as compare_module

    real_run, runs, first = compare_module.run, [], {}

    def run(setup, *args, **kwargs):
        result, metrics = real_run(setup, *args, **kwargs)
        runs.append(setup.experiment.name)
        first.setdefault(setup.experiment.name, result)
        if setup.experiment.name.endswith("pd_gravity"):  # as if it had left its bounds
            result.diverged, result.message = True, "state left |x| <= 10000 at t=0.2 s"
        return result, metrics

    monkeypatch.setattr(compare_module, "run", run)
    exp = load_experiment("paper/baseline", {"simulation": {"duration": 0.2}})
    got = compare_module.compare(exp, ["pd_gravity", "singular_perturbation"], tmp_path / "out", plots=False)
    assert runs.count("baseline_pd_gravity") == 1
    assert runs.count("baseline_singular_perturbation") == 2  # a run that finishes is timed on a second one
    diverged = got.rows[0]
    assert diverged.status == "diverged"
    assert diverged.run_cpu_s == first["baseline_pd_gravity"].stats.cpu_time_s


# -- verdicts on synthetic runs: the code follows the criteria ------------------------------
@pytest.fixture(scope="module")
def baseline_setup():
    """The baseline's objects (no run)."""
    return build(load_experiment("paper/baseline"))


def _record(setup, name: str, error_of_t, duration: float = 3.0) -> RunRecord:
    """A run record whose tracking error is error_of_t(t) [rad], shape (N, n); every other signal 0."""
    t = np.arange(round(duration * 1000) + 1) / 1000.0
    n, p = setup.rigid.n, setup.base.count
    q_d = np.sin(2 * np.pi * t)[:, None] * np.ones(n)
    zeros = np.zeros((len(t), n))
    e = error_of_t(t)
    result = Result(
        joint_names=setup.rigid.joint_names,
        t=t,
        q_d=q_d,
        dq_d=zeros,
        q=q_d + e,
        dq=zeros,
        q_m=q_d + e,
        dq_m=zeros,
        u=zeros,
        spring_torque=zeros,
        tau_ext=zeros,
        controller_state=np.zeros((len(t), 2 * n + p + 3 * n)),
        theta_hat=np.zeros((len(t), p + 3 * n)),
        peak_abs_torque=np.zeros(n),
        stats=SolverStats("BDF"),
        estimate_blocks=setup.controller.estimate_blocks(),
        diagnostic_names=setup.controller.diagnostic_names,
        diagnostics=np.ones((len(t), 3)),
    )
    metrics = compute_metrics(result, np.ones(n))
    return RunRecord(name, Path("synthetic.yaml"), setup, result, metrics)


def _pulse(peak: float, steady: float):
    """An error with |e| = peak at t = 0.03 s, decaying to a steady sinusoid of amplitude ``steady``."""
    return lambda t: (peak * np.exp(-(((t - 0.03) / 0.01) ** 2)) + steady * np.sin(2 * np.pi * t))[:, None] * np.ones(2)


def _claim(key: str):
    return next(cl for cl in CLAIMS if cl.key == key)


@pytest.mark.parametrize(("peak", "expected"), [(0.14, Verdict.HOLDS), (0.16, Verdict.DOES_NOT_HOLD)])
def test_beginning_phase_verdict_follows_15_percent(baseline_setup, peak, expected):
    """The beginning-phase claim holds below 15 % of the amplitude and fails above it."""
    ev = Evidence({"baseline": _record(baseline_setup, "baseline", _pulse(peak, 0.01))})
    assert evaluate_claim(_claim("beginning_15"), ev).verdict is expected


@pytest.mark.parametrize(
    ("steady", "small", "level"),
    [
        (0.01, Verdict.HOLDS, Verdict.BETTER),
        (0.05, Verdict.HOLDS, Verdict.HOLDS),
        (0.09, Verdict.DOES_NOT_HOLD, Verdict.DOES_NOT_HOLD),
    ],
)
def test_about_5_percent_verdicts_follow_their_bands(baseline_setup, steady, small, level):
    """'Small' means ≤ 7.5 % of A; 'about 5 %' as a level: 2.5-7.5 % of A holds, above fails, below is better."""
    ev = Evidence({"baseline": _record(baseline_setup, "baseline", _pulse(0.1, steady))})
    assert evaluate_claim(_claim("fig2_small"), ev).verdict is small
    assert evaluate_claim(_claim("fig2_level"), ev).verdict is level


def test_errors_smaller_than_the_papers_are_said_so_and_not_coloured_as_failures(baseline_setup):
    """Steady errors below the paper's level read 'smaller than the paper's', with no 'likely cause' of a failure,
    and get their own table colour, not the red of 'does not hold'."""
    ev = Evidence({"baseline": _record(baseline_setup, "baseline", _pulse(0.1, 0.01))})
    res = evaluate_claim(_claim("fig2_level"), ev)
    assert res.outcome.measured.startswith("smaller than the paper's") and "link 1, 2" in res.outcome.measured
    assert "Likely cause" not in res.remarks
    from fjdsc.report.render import _CSS, css_class

    cls = css_class(res.verdict.value)
    assert cls != css_class(Verdict.DOES_NOT_HOLD.value) and f"td.{cls}" in _CSS


def test_weak_within_01s_uses_the_last_excursion(baseline_setup):
    """The 0.1 s claim fails when |e| exceeds 7.5 % of A after 0.1 s, and holds when it does not."""
    late = _record(baseline_setup, "disturbance", lambda t: np.where(t > 0.5, 0.08, 0.0)[:, None] * np.ones(2))
    early = _record(baseline_setup, "disturbance", _pulse(0.2, 0.02))
    assert evaluate_claim(_claim("fig5_weak"), Evidence({"disturbance": late})).verdict is Verdict.DOES_NOT_HOLD
    assert evaluate_claim(_claim("fig5_weak"), Evidence({"disturbance": early})).verdict is Verdict.HOLDS


def test_missing_run_or_short_run_cannot_be_checked(baseline_setup):
    """A claim whose run is absent, or too short for its window, is 'cannot be checked' with the reason."""
    base = _record(baseline_setup, "baseline", _pulse(0.1, 0.01))
    res = evaluate_claim(_claim("fig4_small"), Evidence({"baseline": base}))
    assert res.verdict is Verdict.CANNOT_BE_CHECKED and "varying_gains" in res.outcome.measured
    short = _record(baseline_setup, "baseline", _pulse(0.1, 0.01), duration=1.5)
    res = evaluate_claim(_claim("fig2_small"), Evidence({"baseline": short}))
    assert res.verdict is Verdict.CANNOT_BE_CHECKED and "too short" in res.outcome.measured


def test_decreasing_errors_need_strict_order(baseline_setup):
    """Figure 3's claim holds only when RMS error falls strictly from 0 % to 50 % to 80 % on every link."""
    runs = {name: _record(baseline_setup, name, _pulse(0.1, s)) for name, s in zip(c.INITIAL_RUNS, (0.03, 0.02, 0.01))}
    assert evaluate_claim(_claim("fig3_decrease"), Evidence(runs)).verdict is Verdict.HOLDS
    runs["initial_80"] = _record(baseline_setup, "initial_80", _pulse(0.1, 0.04))
    assert evaluate_claim(_claim("fig3_decrease"), Evidence(runs)).verdict is Verdict.DOES_NOT_HOLD


@pytest.mark.parametrize(("nfev", "within"), [((1000, 1100, 950), "yes"), ((1000, 2000, 1000), "no")])
def test_equal_computing_times_cannot_be_checked_on_fjdscs_own_integrator(baseline_setup, nfev, within):
    """'Equal almost' is 'cannot be checked' (the paper's solver is unknown) whatever fjdsc's counts; the counts,
    whether each is within ±20 % of the mean, and the reason are shown."""
    runs = {}
    for name, count in zip(c.INITIAL_RUNS, nfev):
        record = _record(baseline_setup, name, _pulse(0.1, 0.01))
        record.metrics.solver.nfev = count
        runs[name] = record
    res = evaluate_claim(_claim("fig3_times"), Evidence(runs))
    assert res.verdict is Verdict.CANNOT_BE_CHECKED
    measured = res.outcome.measured
    assert f"{nfev[1]} RHS evaluations" in measured and f"RHS evaluations {within}" in measured
    assert "does not state its Simulink solver" in measured


def test_paper_theta_agreement_is_to_printed_digits(baseline_setup):
    """A value agrees with the paper when it rounds to the printed digits; 2.754 does not round to 2.84."""
    assert agrees_with_print(0.76596527, "0.766") and agrees_with_print(0.93312, "0.9331")
    assert not agrees_with_print(2.75383, "2.84")
    assert agrees_with_print(0.0, "0") and not agrees_with_print(1e-6, "0")
    table, notes = parameter_table([_record(baseline_setup, "baseline", _pulse(0.1, 0.01))])
    first = table.rows[0]
    assert first[3] == "2.84" and first[5].startswith("no") and notes


def test_law_uses_the_model_only_through_one_regressor_call():
    """One evaluation of the control law makes one regressor evaluation and no call of D, C, G or dynamics."""
    setup = build(load_experiment("paper/baseline", {"simulation": {"duration": 0.02}}))
    result, _ = run(setup)
    assert count_law_calls(setup, result) == (1, 0)
    assert setup.controller.rigid is not None and type(setup.controller.rigid).__name__ == "RigidModel"


def test_html_escapes_text():
    """Report text is escaped in HTML; only the inline `code` and **bold** markup become tags."""
    doc = Document("t", [Section("s", "S", [Paragraph("<script>x</script> `a<b` **c**")])])
    page = render_html(doc)
    assert "<script>" not in page and "&lt;script&gt;" in page
    assert "<code>a&lt;b</code>" in page and "<strong>c</strong>" in page


def test_report_modules_stay_small():
    """Every module of fjdsc/report has fewer than 400 lines."""
    for path in REPORT_DIR.glob("*.py"):
        assert len(path.read_text(encoding="utf-8").splitlines()) < 400, path.name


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


def _burst_run(name: str, onsets: list[float], growth_of_t, diverged: bool = False):
    """A 20 s burst-analysis run whose linearised growth is growth_of_t(t) [1/s]."""
    from fjdsc.analysis.linearised import ModeTrack
    from fjdsc.paper.bursts import BurstRun

    t = np.arange(0, 20.0 + 1e-9, 0.01)
    names = ["q_1", "q_2", "dq_1", "dq_2"]
    part = np.tile([0.1, 0.5, 0.1, 0.3], (len(t), 1))
    track = ModeTrack(t, np.zeros((len(t), 4), complex), growth_of_t(t), np.full(len(t), 120.0), part, names,
                      (30.0, 300.0))
    starts = np.arange(0, 20.0, 0.1)
    ones = np.ones((len(t), 2))
    return BurstRun(name, t, starts, np.full(len(starts), 80.0), onsets, diverged, 20.0, "", ones, ones, track)


@pytest.mark.parametrize(("before", "expected"), [(150.0, Verdict.HOLDS), (50.0, Verdict.DOES_NOT_HOLD)])
def test_bursts_cause_compares_the_growth_before_a_burst_with_the_calm_runs(before, expected):
    """The cause holds when the growth just before each burst exceeds every burst-free run's largest growth."""
    from fjdsc.paper.bursts import BurstEvidence

    calm = lambda t: 60.0 * np.sin(2 * np.pi * t)  # noqa: E731 - positive half of every period, peak 60 1/s
    burst = lambda t: np.where((t > 7.2) & (t < 7.4), before, calm(t))  # noqa: E731
    ev = BurstEvidence(20.0, {"disturbance": _burst_run("disturbance", [7.4], burst, diverged=True),
                              "bounded/disturbance": _burst_run("bounded/disturbance", [], calm)})
    outcome = evaluate_claim(_claim("bursts_cause"), Evidence({}, bursts=ev))
    assert outcome.verdict is expected
    assert "q_2 50 %" in outcome.outcome.measured
    bounded = evaluate_claim(_claim("bounded_projection"), Evidence({}, bursts=ev))
    assert bounded.verdict is Verdict.HOLDS
    assert evaluate_claim(_claim("bounded_20s"), Evidence({}, bursts=ev)).verdict is Verdict.DOES_NOT_HOLD


@pytest.mark.parametrize(("before", "rise", "expected"), [
    (66.0, 0.0, Verdict.CANNOT_BE_CHECKED),  # +10 %: a margin a longer run or another integrator may erase
    (150.0, 1.0, Verdict.CANNOT_BE_CHECKED),  # +150 % over a burst-free growth that still rises at the end
    (150.0, 0.0, Verdict.HOLDS),
    (59.0, 1.0, Verdict.DOES_NOT_HOLD),
])
def test_bursts_cause_needs_a_clear_margin_over_a_settled_ceiling(before, rise, expected):
    """The cause is not decided on a thin margin or against a burst-free growth still rising; the margin is stated."""
    from fjdsc.paper.bursts import BurstEvidence

    calm = lambda t: 60.0 * np.where(t < 15.0, 1.0, 1.0 + rise * (t - 15.0) / 5.0) * np.sin(2 * np.pi * t)  # noqa: E731
    burst = lambda t: np.where((t > 7.2) & (t < 7.4), before, 0.5 * calm(t))  # noqa: E731
    ev = BurstEvidence(20.0, {"disturbance": _burst_run("disturbance", [7.4], burst, diverged=True),
                              "bounded/disturbance": _burst_run("bounded/disturbance", [], calm)})
    outcome = evaluate_claim(_claim("bursts_cause"), Evidence({}, bursts=ev))
    assert outcome.verdict is expected
    calm_max = calm(np.arange(0, 20.0 + 1e-9, 0.01)).max()
    assert f"({before / calm_max - 1:+.0%} over the burst-free runs)" in outcome.outcome.measured
    assert ("still rising" in outcome.outcome.measured) is bool(rise)


def test_estimates_resting_on_their_projection_bounds_are_named_with_the_time_they_reach_them():
    """resting_on_bounds names the estimate, joint, bound (as a fraction of the true value) and the time from which
    it stays there; the bounded_projection row says it; an estimate that leaves its bound is not named."""
    from fjdsc.paper.bursts import BurstEvidence, resting_on_bounds

    setup = build(load_experiment("paper/bounded/baseline"))
    ctl, n = setup.controller, setup.rigid.n
    t = np.arange(0, 20.0 + 1e-9, 0.01)
    middle = np.where(np.isfinite(ctl.projection.upper), 0.5 * (ctl.projection.lower + ctl.projection.upper), 1.0)
    x = np.hstack([np.zeros((len(t), 2 * n)), np.tile(middle, (len(t), 1))])
    th2, th4 = ctl.block(x, "theta_hat2"), ctl.block(x, "theta_hat4")  # views into x
    th2[t >= 12.0, 0] = 1.5 / setup.plant.stiffness[0] * (1 + 1e-7)  # K̂⁻¹1 a hair past 1.5 K⁻¹ from 12 s
    th4[t >= 15.0, 1] = 2.0 * setup.plant.motor_inertia[1]  # Ĵ2 on 2 J from 15 s
    th4[(t >= 3.0) & (t < 5.0), 0] = 0.75 * setup.plant.motor_inertia[0]  # Ĵ1 touches 0.75 J, then leaves
    rest = resting_on_bounds(setup, t, x)
    assert [r.describe() for r in rest] == ["K̂⁻¹1 on its upper bound 1.5 K⁻¹ from t = 12.0 s",
                                            "Ĵ2 on its upper bound 2 J from t = 15.0 s"]
    run = _burst_run("bounded/baseline", [], lambda t: 0.0 * t)
    run.resting = rest
    ev = BurstEvidence(20.0, {"bounded/baseline": run})
    measured = evaluate_claim(_claim("bounded_projection"), Evidence({}, bursts=ev)).outcome.measured
    assert "resting on the projection: K̂⁻¹1 on its upper bound 1.5 K⁻¹ from t = 12.0 s; Ĵ2" in measured
