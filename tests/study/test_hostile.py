"""`fjdsc study` under hostile use: a folder is one plan's and one study's at a time, nothing is written through a
link, a huge plan starts at once, a bad scheduler is one line and leaves nothing, Dask leaves nothing either."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time
import tracemalloc
from itertools import product
from pathlib import Path

import pytest
import yaml

from fjdsc.cli.main import main
from fjdsc.errors import FjdscWarning, RunFolderError
from fjdsc.study.plan import plan_runs
from fjdsc.study.runner import open_executor, run_study
from fjdsc.study.spec import load_study

#: Two short runs of the paper's arm.
TWO = {"name": "two", "base": "paper/baseline", "set": {"simulation.duration": 0.05},
       "draws": {"controller.theta_hat0.fraction": {"uniform": [0.0, 1.0]}}, "repeat": 2, "seed": 3}
#: A million runs of 0.3 s: a study that is still running when the test is done with it.
MILLION = {"name": "million", "base": "paper/baseline", "set": {"simulation.duration": 0.3}, "repeat": 1_000_000}
#: Longest a subprocess may take to get as far as the test needs (a guard against hangs, not a measure).
GUARD_S = 300


def lock_path(folder: Path) -> Path:
    """Where a study's lock lies: beside its folder."""
    return folder.parent / f".{folder.name}.lock"


def write_study(folder: Path, content: dict, name: str = "study.yaml") -> Path:
    path = folder / name
    path.write_text(yaml.safe_dump(content), encoding="utf-8")
    return path


def tree(root: Path) -> dict[str, bytes]:
    """Every path under root and its bytes (links as their target), to see that nothing was written."""
    out = {}
    for p in sorted(root.rglob("*")):
        out[str(p.relative_to(root))] = (b"-> " + os.readlink(p).encode() if p.is_symlink()
                                         else p.read_bytes() if p.is_file() else b"<dir>")
    return out


def fjdsc(*args: str, cwd: Path, env: dict | None = None, **kwargs) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "fjdsc.cli.main", *args], cwd=cwd, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env={**os.environ, **(env or {})}, **kwargs)


def wait_for(predicate, what: str) -> None:
    """Poll until predicate() holds (the guard only stops a hang; nothing is timed)."""
    deadline = time.monotonic() + GUARD_S
    while not predicate():
        if time.monotonic() > deadline:
            raise AssertionError(f"gave up waiting for {what}")
        time.sleep(0.2)


def has_rows(folder: Path) -> bool:
    rows = folder / "rows.jsonl"
    return rows.is_file() and rows.stat().st_size > 0


def one_line(err: str) -> str:
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    """A finished study of two runs: (study file, its folder, a pristine copy of the folder's files)."""
    root = tmp_path_factory.mktemp("finished")
    path = write_study(root, TWO)
    assert main(["study", str(path), "--out", str(root / "out"), "--workers", "1", "-q"]) == 0
    return path, root / "out", {p.name: p.read_bytes() for p in (root / "out").iterdir() if p.is_file()}


def copy_of(finished, where: Path) -> Path:
    """A copy of the finished study's folder whose log lost its second row (so that a resume runs it again)."""
    _, _, files = finished
    out = where / "out"
    out.mkdir()
    for name, data in files.items():
        (out / name).write_bytes(data)
    first = (out / "rows.jsonl").read_text().splitlines()[0]
    (out / "rows.jsonl").write_text(first + "\n")
    return out


# -- one plan per folder ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("change", [{"seed": 4}, {"repeat": 3}, {"set": {"simulation.duration": 0.06}},
                                    {"draws": {"controller.theta_hat0.fraction": {"uniform": [0.0, 0.5]}}}])
def test_resume_under_another_plan_is_refused_naming_what_differs(finished, tmp_path, capsys, change):
    """--resume with other values than the folder's study exits 2 naming the folder and the part that differs,
    and leaves the folder as it was (no row of another run is taken for one of this plan)."""
    out = copy_of(finished, tmp_path)
    before = tree(out)
    other = write_study(tmp_path, {**TWO, **change})
    assert main(["study", str(other), "--out", str(out), "--workers", "1", "--resume"]) == 2
    line = one_line(capsys.readouterr().err)
    assert str(out) in line and "another plan" in line and next(iter(change)) in line, line
    assert tree(out) == before


def test_resume_under_the_same_plan_runs_only_what_is_missing(finished, tmp_path):
    """The same study resumed: the kept row is the folder's, the lost one runs again with the same values."""
    path, _, files = finished
    out = copy_of(finished, tmp_path)
    outcome = run_study(load_study(path), out, workers=1, resume=True)
    assert (outcome.skipped, outcome.ran) == (1, 1)
    old = [json.loads(line) for line in files["rows.jsonl"].decode().splitlines()]
    assert [r["run_id"] for r in outcome.rows] == [r["run_id"] for r in sorted(old, key=lambda r: r["index"])]


# -- one study at a time -----------------------------------------------------------------------------------------
def test_a_refused_study_leaves_the_running_studys_lock_and_a_third_is_refused_too(tmp_path):
    """Two processes into one folder: the second is refused naming the first's pid and leaves its lock as it was,
    so that a third is refused too; the first ends on Ctrl-C (exit 130) and removes its lock; no run is logged twice."""
    path = write_study(tmp_path, MILLION)
    out = tmp_path / "out"
    first = fjdsc("study", str(path), "--out", str(out), "--workers", "1", cwd=tmp_path)
    try:
        wait_for(lambda: has_rows(out), "the first study's first row")
        held = lock_path(out).read_bytes()
        assert json.loads(held)["pid"] == first.pid
        for _ in ("second", "third"):
            other = fjdsc("study", str(path), "--out", str(out), "--workers", "1", "--resume", cwd=tmp_path)
            _, err = other.communicate(timeout=GUARD_S)
            assert other.returncode == 2
            line = one_line(err)
            assert f"another fjdsc study (pid {first.pid} on {socket.gethostname()}" in line, line
            assert lock_path(out).read_bytes() == held
    finally:
        first.send_signal(signal.SIGINT)
        first.communicate(timeout=GUARD_S)
    assert first.returncode == 130
    assert not lock_path(out).exists()
    indices = [json.loads(line)["index"] for line in (out / "rows.jsonl").read_text().splitlines()]
    assert indices and len(indices) == len(set(indices))


def test_a_stale_lock_of_a_process_that_is_gone_is_taken_over_with_a_warning(tmp_path):
    """A lock left by a killed study (its pid gone, no flock) is taken over, a warning naming that pid."""
    from fjdsc.study.lock import StudyLock

    gone = subprocess.Popen([sys.executable, "-c", "pass"])
    gone.wait()
    out = tmp_path / "out"
    lock_path(out).write_text(json.dumps({"pid": gone.pid, "host": socket.gethostname(), "started": 0.0}))
    with pytest.warns(FjdscWarning, match=f"took over the lock .*pid {gone.pid} .*no longer running"):
        with StudyLock(out) as lock:
            assert lock.taken_over["pid"] == gone.pid
            assert json.loads(lock_path(out).read_text())["pid"] == os.getpid()
    assert not lock_path(out).exists()


@pytest.mark.parametrize("kind", ["symlink", "fifo"])
def test_a_lock_path_that_is_a_link_or_a_fifo_is_refused_and_kept(tmp_path, kind):
    """A symbolic link or a FIFO where the lock goes: refused naming it (nothing written where the link points,
    no blocking on the FIFO), and left in place."""
    from fjdsc.study.lock import StudyLock

    out = tmp_path / "out"
    target = tmp_path / "elsewhere"
    os.symlink(target, lock_path(out)) if kind == "symlink" else os.mkfifo(lock_path(out))
    result: list = []
    worker = threading.Thread(target=lambda: result.append(pytest.raises(RunFolderError, StudyLock(out).acquire)),
                              daemon=True)
    worker.start()
    worker.join(GUARD_S)
    assert result, "the lock blocked on a FIFO"
    assert str(lock_path(out)) in str(result[0].value)
    assert not target.exists() and (lock_path(out).is_symlink() or lock_path(out).is_fifo())


# -- no write through a link -------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", [".fjdsc-study", "rows.jsonl", "study.md", "figures", "runs"])
def test_a_link_planted_in_a_study_folder_is_refused_and_nothing_is_written_through_it(finished, tmp_path, capsys,
                                                                                         name):
    """--resume (--keep-runs) into a folder where a written path is a symbolic link: exit 2 naming the path,
    the place it points to untouched."""
    path, _, _ = finished
    out = copy_of(finished, tmp_path)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    planted = out / name
    if planted.exists():
        (elsewhere / name).write_bytes(planted.read_bytes())
        planted.unlink()
    elif name in ("figures", "runs"):
        (elsewhere / name).mkdir()
    else:
        (elsewhere / name).write_text("mine\n")
    os.symlink(elsewhere / name, planted)
    before = tree(elsewhere)
    code = main(["study", str(path), "--out", str(out), "--workers", "1", "--resume", "--keep-runs"])
    line = one_line(capsys.readouterr().err)
    assert code == 2 and str(planted) in line and "symbolic link" in line, line
    assert tree(elsewhere) == before


def test_a_fifo_in_a_study_folder_or_as_out_is_refused_without_blocking(finished, tmp_path):
    """A FIFO as rows.jsonl, or as --out itself: exit 2 in one line naming it, without opening it (no hang)."""
    path, _, _ = finished
    out = copy_of(finished, tmp_path)
    (out / "rows.jsonl").unlink()
    os.mkfifo(out / "rows.jsonl")
    os.mkfifo(tmp_path / "pipe")
    for target, flags in ((out, ["--resume"]), (tmp_path / "pipe", [])):
        proc = fjdsc("study", str(path), "--out", str(target), "--workers", "1", *flags, cwd=tmp_path)
        _, err = proc.communicate(timeout=GUARD_S)
        assert proc.returncode == 2
        line = one_line(err)
        assert "FIFO" in line and str(target) in line, line
    assert (out / "rows.jsonl").is_fifo() and (tmp_path / "pipe").is_fifo()


# -- a lazy plan -------------------------------------------------------------------------------------------------
def test_a_plan_of_a_million_runs_is_counted_and_indexed_without_being_built(tmp_path):
    """A plan of 10^6 runs (and a grid of 10^9 points) costs what a plan of 4 costs: its count is arithmetic and
    any run is made alone, the same as when the plan is walked in order."""
    small = load_study(write_study(tmp_path, {**MILLION, "repeat": 4}, "small.yaml"))
    large = load_study(write_study(tmp_path, MILLION, "large.yaml"))

    def peak(spec) -> int:
        tracemalloc.start()
        plan = plan_runs(spec)
        runs = [plan[0], *plan[1:3], plan[-1], next(iter(plan))]
        assert len(plan) == spec.run_count and runs[-1] == runs[0]
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        return peak

    assert peak(large) < 1.5 * peak(small) + 1e6
    plan = plan_runs(large)
    assert plan[999_999].index == 999_999 and plan[999_999].run_id == f"{plan[0].run_id}-1000000"
    grid = {"controller.theta_hat0.fraction": [0.0, 0.5, 1.0], "joints.stiffness": [90.0, 100.0],
            "reference.frequency": [0.5, 1.0]}
    walked = plan_runs(load_study(write_study(tmp_path, {**TWO, "grid": grid, "draws": {}}, "grid.yaml")))
    assert [tuple(r.values.values()) for r in walked][::2] == list(product(*grid.values()))


def test_a_million_run_study_writes_its_first_row_at_once_and_stops_on_ctrl_c(tmp_path):
    """`fjdsc study` of 10^6 runs logs rows as runs finish (nothing built ahead); Ctrl-C exits 130 in one line,
    the rows and the table kept, the lock removed."""
    path = write_study(tmp_path, MILLION)
    out = tmp_path / "out"
    proc = fjdsc("study", str(path), "--out", str(out), "--workers", "1", cwd=tmp_path)
    try:
        wait_for(lambda: has_rows(out), "the first row")
    finally:
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=GUARD_S)
    assert proc.returncode == 130 and one_line(err) == "fjdsc: interrupted"
    assert (out / "table.parquet").is_file() and not lock_path(out).exists()


# -- schedulers that do not answer -------------------------------------------------------------------------------
class Server:
    """A TCP server on 127.0.0.1 that accepts and then sends ``reply`` (or nothing) and keeps the connection."""

    def __init__(self, reply: bytes | None) -> None:
        self.sock = socket.create_server(("127.0.0.1", 0))
        self.port = self.sock.getsockname()[1]
        self.reply, self.conns = reply, []
        threading.Thread(target=self._serve, daemon=True).start()

    def _serve(self) -> None:
        while True:
            try:
                conn, _ = self.sock.accept()
            except OSError:
                return
            self.conns.append(conn)
            if self.reply is not None:
                conn.sendall(self.reply)

    def close(self) -> None:
        self.sock.close()
        for conn in self.conns:
            conn.close()


def closed_port() -> int:
    with socket.create_server(("127.0.0.1", 0)) as sock:
        return sock.getsockname()[1]


@pytest.mark.parametrize("kind", ["garbage", "silent", "closed"])
def test_a_scheduler_that_is_not_one_is_one_line_and_leaves_nothing(tmp_path, kind):
    """--scheduler to a server sending garbage, to one that says nothing, to a closed port: exit 2 in one line
    naming the address, in bounded time, and no folder made (not out/, not its parents)."""
    server = Server(b"\xff" * 64 + b"HTTP/1.0 200 OK\r\n\r\n") if kind == "garbage" else Server(None)
    port = server.port if kind != "closed" else closed_port()
    path = write_study(tmp_path, TWO)
    before = tree(tmp_path)
    try:
        proc = fjdsc("study", str(path), "--out", "a/b/out", "--scheduler", f"tcp://127.0.0.1:{port}", cwd=tmp_path)
        _, err = proc.communicate(timeout=GUARD_S)
    finally:
        server.close()
    assert proc.returncode == 2
    line = one_line(err)
    assert f"tcp://127.0.0.1:{port}" in line and "unexpected" not in line, line
    assert tree(tmp_path) == before


# -- Dask leaves nothing behind ----------------------------------------------------------------------------------
def test_a_dask_local_cluster_serves_no_dashboard_and_leaves_no_scratch_space(tmp_path, monkeypatch):
    """local:1 listens only on 127.0.0.1 and not on the dashboard's 8787, and leaves nothing in TMPDIR."""
    import tempfile

    import psutil

    scratch = tmp_path / "tmp"
    scratch.mkdir()
    monkeypatch.setenv("TMPDIR", str(scratch))
    monkeypatch.setattr(tempfile, "tempdir", None)
    with open_executor(scheduler="local:1") as (executor, name):
        assert executor.submit(sum, [1, 2]).result() == 3
        me = psutil.Process()
        listening = [c.laddr for p in (me, *me.children(recursive=True)) for c in p.net_connections("inet")
                     if c.status == psutil.CONN_LISTEN]
    assert listening and all(a.ip == "127.0.0.1" and a.port != 8787 for a in listening), listening
    assert list(scratch.iterdir()) == []


def test_ctrl_c_of_a_dask_study_is_one_line_and_leaves_nothing(tmp_path):
    """A terminal's Ctrl-C (SIGINT to the whole process group) during a Dask study: exit 130, one line, no worker's
    traceback, the cluster gone with its scratch space, the rows kept."""
    import psutil

    scratch = tmp_path / "tmp"
    scratch.mkdir()
    path = write_study(tmp_path, MILLION)
    out = tmp_path / "out"
    proc = fjdsc("study", str(path), "--out", str(out), "--scheduler", "local:1", cwd=tmp_path,
                 env={"TMPDIR": str(scratch)}, start_new_session=True)
    try:
        wait_for(lambda: has_rows(out), "the first row")
        children = psutil.Process(proc.pid).children(recursive=True)
    finally:
        os.killpg(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=GUARD_S)
    assert proc.returncode == 130 and one_line(err) == "fjdsc: interrupted"
    assert list(scratch.iterdir()) == [] and not lock_path(out).exists() and has_rows(out)
    # the worker processes end with the cluster (their nanny stops them as the command exits: wait for it)
    assert children
    def alive(process) -> bool:
        try:
            return process.is_running() and process.status() != psutil.STATUS_ZOMBIE
        except psutil.NoSuchProcess:
            return False

    wait_for(lambda: not [c for c in children if alive(c)], "the cluster's processes to end")


def test_keep_runs_writes_each_run_folder_and_a_resume_accepts_what_a_killed_run_left(finished, tmp_path):
    """--keep-runs writes one folder per run under runs/; the lock and the temporary sibling a killed run folder
    left there do not stop a resume, a link among them does."""
    from fjdsc.study.folder import check_contents

    path, _, _ = finished
    out = tmp_path / "out"
    assert main(["study", str(path), "--out", str(out), "--workers", "1", "--keep-runs", "-q"]) == 0
    folders = sorted(p.name for p in (out / "runs").iterdir())
    assert len(folders) == 2 and all((out / "runs" / f / "metrics.json").is_file() for f in folders)
    (out / "runs" / f".{folders[0]}.lock").write_text("")
    (out / "runs" / f".{folders[0]}.new-abcd").mkdir()
    check_contents(out)
    os.symlink(tmp_path, out / "runs" / "000009-planted")
    with pytest.raises(RunFolderError, match="000009-planted is a symbolic link"):
        check_contents(out)
