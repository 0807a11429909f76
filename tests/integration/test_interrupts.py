"""Interrupting ``fjdsc run`` (SIGINT, SIGTERM) during the simulation, the write and the swap, and two runs
into one folder: real processes, and a run folder that is always complete, old or new, never neither.

Interrupts inside CasADi (a CVODES call, which reports them as a failed right-hand side), in ``fjdsc compare`` and
while ``fjdsc min-rate``'s compiler runs exit 130 and leave no process and nothing in a private TMPDIR; the
engine's ``FJDSC_TEST_MARK_INTEGRATING`` hook says when a CVODES call has begun.

The write and swap windows are hit on purpose with the test hooks of ``fjdsc.files.folder``
(``FJDSC_TEST_PAUSE_BEFORE_SWAP``, ``FJDSC_TEST_PAUSE_IN_SWAP``: seconds to sleep there).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from fjdsc.cli.main import main
from fjdsc.files.folder import MARKER, read_marker
from fjdsc.runs.files import read_run

ROOT = Path(__file__).resolve().parents[2]
EARLIER_S = 0.05  # [s] simulated by the earlier run
NEW_S = 0.3  # [s] simulated by the run that is interrupted
SIGNALS = [signal.SIGINT, signal.SIGTERM]


def start(out: Path, duration: float, **pauses: float) -> subprocess.Popen:
    """``python -m fjdsc.cli.main run paper/baseline --out out`` in a process of its own."""
    env = dict(os.environ, PYTHONPATH=str(ROOT), **{f"FJDSC_TEST_PAUSE_{k.upper()}": str(v) for k, v in pauses.items()})
    return subprocess.Popen(
        [sys.executable, "-m", "fjdsc.cli.main", "run", "paper/baseline", "--out", str(out),
         "--duration", str(duration), "--no-plots", "-q",  # -q: stderr holds only what goes wrong
         "--set", "simulation.engine=scipy"],  # the Python engine: slow enough to be caught simulating
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env, cwd=out.parent,
    )


def wait_for(condition, proc: subprocess.Popen, timeout: float = 120.0) -> None:
    """Poll until condition() holds; fail if the process ends first or it takes too long."""
    end = time.monotonic() + timeout
    while not condition():
        assert proc.poll() is None, f"the run ended first: {proc.communicate()}"
        assert time.monotonic() < end, "timed out"
        time.sleep(0.02)


def siblings(out: Path, kind: str) -> list[Path]:
    """The temporary siblings of a run folder (``new``, ``old``) or its lock (``lock``)."""
    pattern = f".{out.name}.lock" if kind == "lock" else f".{out.name}.{kind}-*"
    return sorted(out.parent.glob(pattern))


def files(folder: Path) -> dict[str, bytes]:
    """Every file of a folder with its bytes."""
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


@pytest.fixture
def earlier(tmp_path) -> tuple[Path, dict[str, bytes]]:
    """An earlier complete run in tmp/out and its bytes."""
    out = tmp_path / "out"
    assert main(["run", "paper/baseline", "--out", str(out), "--duration", str(EARLIER_S), "--no-plots", "-q"]) == 0
    return out, files(out)


def finish(proc: subprocess.Popen, sig: int) -> str:
    """Send sig, wait for the process, check it failed with one line and no traceback; its stderr."""
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode != 0
    assert err == "fjdsc: interrupted\n", err
    return err


def assert_clean(out: Path) -> None:
    """Nothing beside the run folder: no temporary sibling, no lock."""
    assert [p.name for p in out.parent.iterdir()] == [out.name]


@pytest.mark.parametrize("sig", SIGNALS, ids=lambda s: s.name)
def test_interrupt_during_simulation_keeps_the_earlier_run(sig, earlier):
    """An interrupt while simulating leaves the earlier run byte-identical and nothing beside it."""
    out, before = earlier
    proc = start(out, 60.0)  # long enough to be still simulating
    wait_for(lambda: siblings(out, "lock"), proc)
    time.sleep(3.0)  # past building: the run is simulating
    assert not siblings(out, "new"), "the write had already begun"
    finish(proc, sig)
    assert files(out) == before
    assert_clean(out)


@pytest.mark.parametrize("sig", SIGNALS, ids=lambda s: s.name)
def test_interrupt_while_writing_keeps_the_earlier_run(sig, earlier):
    """An interrupt when the new run is written beside the old, not swapped in yet, keeps the old one."""
    out, before = earlier
    proc = start(out, NEW_S, before_swap=60)
    wait_for(lambda: any(MARKER in [f.name for f in p.iterdir()] and read_marker(p)["files"]
                         for p in siblings(out, "new")), proc)
    finish(proc, sig)
    assert files(out) == before
    assert_clean(out)


@pytest.mark.parametrize("sig", SIGNALS, ids=lambda s: s.name)
def test_interrupt_inside_the_swap_completes_the_new_run(sig, earlier):
    """An interrupt between the two renames is held back until the new run is in place."""
    out, before = earlier
    proc = start(out, NEW_S, in_swap=5)
    # the window: the old run renamed aside (its folder is made by mkdtemp just before), the new not yet in
    wait_for(lambda: siblings(out, "old") and not out.exists(), proc)
    finish(proc, sig)
    run = read_run(out)
    assert run.metrics.sim_time_s == pytest.approx(NEW_S)
    assert files(out) != before
    assert set(read_marker(out)["files"]) == {p.name for p in out.iterdir()} - {MARKER}
    assert_clean(out)


@pytest.mark.parametrize("sig", SIGNALS, ids=lambda s: s.name)
def test_interrupt_of_a_first_run_leaves_nothing(sig, tmp_path):
    """Interrupting a first run while writing leaves no folder, no temporary folder and no lock."""
    out = tmp_path / "out"
    proc = start(out, NEW_S, before_swap=60)
    wait_for(lambda: siblings(out, "new") and (siblings(out, "new")[0] / "metrics.json").exists(), proc)
    finish(proc, sig)
    assert list(tmp_path.iterdir()) == []


def test_second_run_into_a_busy_folder_is_refused(earlier, capsys):
    """A second run into a folder another process is writing exits 2 at once; the first completes."""
    out, before = earlier
    first = start(out, NEW_S, before_swap=8)
    wait_for(lambda: siblings(out, "lock"), first)
    assert main(["run", "paper/baseline", "--out", str(out), "--duration", str(EARLIER_S), "--no-plots"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "being written by another fjdsc run" in err, err
    assert first.poll() is None, "the refusal should come at once, not after the first run"
    assert files(out) == before
    out_text, err_first = first.communicate(timeout=120)
    assert first.returncode == 0, err_first
    assert f"replaced the earlier run in {out}" in out_text
    assert json.loads((out / "metrics.json").read_text())["sim_time_s"] == pytest.approx(NEW_S)
    assert_clean(out)


# -- interrupts inside CasADi (CVODES, the compiled sampled loop), compare and min-rate: real processes ---------------

def tagged(tag: str) -> list[tuple[int, str]]:
    """(pid, name) of every live process whose environment carries FJDSC_TEST_TAG=tag (fjdsc and its children)."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            environ = (entry / "environ").read_bytes().split(b"\0")
            name = (entry / "comm").read_text().strip()
        except OSError:
            continue
        if f"FJDSC_TEST_TAG={tag}".encode() in environ:
            found.append((int(entry.name), name))
    return found


def start_command(argv: list[str], tmp: Path, **env: str) -> tuple[subprocess.Popen, str]:
    """``python -m fjdsc.cli.main ARGV`` with a private TMPDIR (tmp/tmpdir), a private build cache and a tag;
    (process, tag)."""
    (tmp / "tmpdir").mkdir(exist_ok=True)
    tag = f"{os.getpid()}-{time.monotonic_ns()}"
    environ = dict(os.environ, PYTHONPATH=str(ROOT), TMPDIR=str(tmp / "tmpdir"), FJDSC_CACHE=str(tmp / "cache"),
                   FJDSC_TEST_TAG=tag, FJDSC_TEST_MARK_INTEGRATING=str(tmp / "integrating"), **env)
    proc = subprocess.Popen([sys.executable, "-m", "fjdsc.cli.main", *argv], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=environ, cwd=tmp)
    return proc, tag


def interrupted(proc: subprocess.Popen, sig: int, tag: str, tmp: Path) -> str:
    """Send sig; check exit 130, the one line, no 'rhs failed', no process of the tag alive, an empty TMPDIR."""
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "rhs failed" not in err and err.endswith("fjdsc: interrupted\n"), err
    assert tagged(tag) == [], "a child process outlived fjdsc"
    assert list((tmp / "tmpdir").iterdir()) == [], "left behind in TMPDIR"
    return err


@pytest.mark.parametrize("sig", SIGNALS, ids=lambda s: s.name)
def test_interrupt_while_cvodes_integrates_keeps_the_earlier_run(sig, earlier):
    """An interrupt inside a CVODES call ends the run with 130 and the earlier run intact (CasADi reports it as a
    failed right-hand side: it must not be retraced and finished with other numbers)."""
    out, before = earlier
    proc, tag = start_command(["run", "paper/baseline", "--out", str(out), "--duration", "200", "--no-plots", "-q"],
                              out.parent)
    wait_for(lambda: (out.parent / "integrating").exists(), proc)  # the first CVODES call has begun
    err = interrupted(proc, sig, tag, out.parent)
    assert err == "fjdsc: interrupted\n", err
    assert files(out) == before
    assert sorted(p.name for p in out.parent.iterdir()) == ["integrating", "out", "tmpdir"]


@pytest.mark.parametrize("sig", SIGNALS, ids=lambda s: s.name)
def test_interrupted_compare_writes_no_rows(sig, tmp_path):
    """`fjdsc compare` interrupted while a controller's run integrates exits 130 and writes no folder."""
    out = tmp_path / "cmp"
    proc, tag = start_command(["compare", "paper/baseline", "--out", str(out), "--duration", "60", "--no-plots", "-q"],
                              tmp_path)
    wait_for(lambda: (tmp_path / "integrating").exists(), proc)
    interrupted(proc, sig, tag, tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["integrating", "tmpdir"]


def test_min_rate_interrupted_while_compiling_leaves_nothing(tmp_path):
    """SIGINT while min-rate's compiler runs: exit 130 at once, the compiler ended with it, TMPDIR and cache clean."""
    proc, tag = start_command(["min-rate", "paper/baseline", "--duration", "0.2", "--low", "10000", "--high", "80000",
                               "-q"], tmp_path)
    wait_for(lambda: any(name in ("cc1", "cc", "gcc", "as") for _, name in tagged(tag)), proc, timeout=300)
    t0 = time.monotonic()
    interrupted(proc, signal.SIGINT, tag, tmp_path)
    assert time.monotonic() - t0 < 30, "min-rate went on after the interrupt"
    assert not list((tmp_path / "cache").glob("*.tmp"))
    assert sorted(p.name for p in tmp_path.iterdir()) in (["cache", "integrating", "tmpdir"], ["cache", "tmpdir"])


def test_a_compile_over_its_time_falls_back_with_a_warning(tmp_path):
    """A build over FJDSC_CC_TIMEOUT is stopped: the sampled run goes on in CasADi's virtual machine with one warning
    line, no compiler is left running and TMPDIR is clean (a timeout of 1 us no build can meet: no clock in the
    test)."""
    out = tmp_path / "out"
    proc, tag = start_command(["run", "sampled/paper_arm_1khz", "--out", str(out), "--duration", "0.05", "--no-plots"],
                              tmp_path, FJDSC_CC_TIMEOUT="1e-6")
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err
    warned = [line for line in err.splitlines() if "virtual machine" in line]
    assert len(warned) == 1 and warned[0].startswith("fjdsc: warning: ") and "FJDSC_CC_TIMEOUT" in warned[0], err
    assert tagged(tag) == []
    assert list((tmp_path / "tmpdir").iterdir()) == []
    assert read_run(out).metrics.sim_time_s == pytest.approx(0.05)


def test_generated_c_over_the_bound_is_refused(monkeypatch, tmp_path):
    """Generated C longer than native.MAX_SOURCE_BYTES is not compiled: NativeError (the callers fall back), and
    nothing is written to the cache or TMPDIR."""
    import casadi as ca

    import fjdsc.native as native

    if native.compiler() is None:
        pytest.skip("no C compiler")
    monkeypatch.setenv("FJDSC_CACHE", str(tmp_path / "cache"))
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    monkeypatch.setattr(native.tempfile, "tempdir", None)  # TMPDIR read again
    x = ca.SX.sym("x", 3)
    f = ca.Function("fjdsc_test_bound", [x], [ca.sin(x) * 2])
    monkeypatch.setattr(native, "MAX_SOURCE_BYTES", 100)
    with pytest.raises(native.NativeError, match="generated C"):
        native.native(f)
    assert list(tmp_path.iterdir()) == []
    monkeypatch.setattr(native, "MAX_SOURCE_BYTES", 10**6)
    fn = native.native(f)
    fn.inputs[0][:] = [0.1, 0.2, 0.3]
    assert fn() == 0 and np.allclose(fn.outputs[0], 2 * np.sin([0.1, 0.2, 0.3]))
    assert [p.name for p in tmp_path.iterdir()] == ["cache"]  # the build's folder removed from TMPDIR


class _SignalsItself:
    """A CasADi callback that raises SIGINT on itself while CasADi evaluates it (an interrupt inside a CasADi call)."""

    def __init__(self):
        import casadi as ca

        class Callback(ca.Callback):
            def __init__(self):
                ca.Callback.__init__(self)
                self.construct("fjdsc_test_signal", {})

            def eval(self, arg):
                signal.raise_signal(signal.SIGINT)
                return [arg[0]]

        self.callback = Callback()
        x = ca.MX.sym("x")
        self.function = ca.Function("fjdsc_test_outer", [x], [2 * self.callback(x)])


def test_an_interrupt_casadi_turns_into_its_error_stays_an_interrupt(capsys):
    """Inside ``interrupts.kept`` a SIGINT that CasADi reports as a RuntimeError ends the block with
    KeyboardInterrupt and CasADi's report is not printed; outside it, the interrupt is lost in CasADi's error."""
    from fjdsc.simulation import interrupts

    signals = _SignalsItself()
    with pytest.raises(RuntimeError):  # what CasADi does with it: the interrupt is gone
        signals.function(1.0)
    capsys.readouterr()
    with pytest.raises(KeyboardInterrupt):
        with interrupts.kept():
            try:
                signals.function(1.0)
            except RuntimeError:
                # an engine reading it as a failure and going on: the block still ends interrupted
                assert interrupts.pending()
    assert "KeyboardInterrupt" not in capsys.readouterr().err
    assert not interrupts.pending() and signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_a_killed_fjdsc_takes_its_compiler_with_it(tmp_path):
    """SIGKILL (no clean-up possible in fjdsc) while min-rate's compiler runs: the watchdog ends the compiler's group
    and removes the build's folder from TMPDIR (the compiler once ran on for 27 minutes as an orphan)."""
    proc, tag = start_command(["min-rate", "paper/baseline", "--duration", "0.2", "--low", "10000", "--high", "80000",
                               "-q"], tmp_path)
    wait_for(lambda: any(name == "cc1" for _, name in tagged(tag)), proc, timeout=300)
    proc.kill()
    proc.communicate(timeout=60)
    end = time.monotonic() + 60
    while (tagged(tag) or list((tmp_path / "tmpdir").iterdir())) and time.monotonic() < end:
        time.sleep(0.05)
    assert tagged(tag) == [], "the compiler outlived a killed fjdsc"
    assert list((tmp_path / "tmpdir").iterdir()) == []
