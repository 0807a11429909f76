"""Play a run in a meshcat viewer in the browser: ``fjdsc view RUN_DIR``.

A meshcat server process is started on 127.0.0.1 (``fjdsc.viewer.server``);
the scene of ``fjdsc.viewer.scene`` is sent to it, then the moving nodes are
updated at a fixed frame rate from the wall clock, so the run plays in real
time (times a speed factor), and starts again after a short hold, until
Ctrl-C. A browser that connects at any moment gets the current scene.
"""

from __future__ import annotations

import contextlib
import io
import queue
import subprocess
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from fjdsc._extras import require
from fjdsc.errors import ViewerError
from fjdsc.viewer.html import HOLD_S, check_playback
from fjdsc.viewer.scene import ArmScene, load_scene, scene_path
from fjdsc.viewer.server import HOST

#: Seconds to wait for the server process to report its URLs.
START_TIMEOUT_S = 30.0


class LiveViewer:
    """A meshcat server on 127.0.0.1 showing one scene.

    Use as a context manager, or call ``start`` then ``close``.

    Args:
        scene: what to show.
        port: HTTP port on 127.0.0.1, or None for the first free port from 7000.
    """

    def __init__(self, scene: ArmScene, port: int | None = None) -> None:
        if port is not None and not 0 < port < 65536:
            raise ViewerError(f"port must be in 1..65535, got {port}")
        self.scene = scene
        self.port = port
        self.url: str | None = None
        self._proc: subprocess.Popen | None = None
        self._vis: Any = None  # a meshcat.Visualizer once started (meshcat is imported then, and has no types)

    # -- server -------------------------------------------------------------
    def start(self) -> str:
        """Start the server, send the scene, and return the URL to open.

        Raises:
            ViewerError: the port is in use, or the server did not start.
        """
        cmd = [sys.executable, "-m", "fjdsc.viewer.server", "--exit-with-parent"]
        if self.port is not None:
            cmd += ["--port", str(self.port)]
        self._proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, stdin=subprocess.PIPE,
                                      text=True, start_new_session=True)
        try:
            urls = self._wait_for_urls()
            self._connect(urls)
        except BaseException:  # a failure or Ctrl-C while starting: the server must not be left behind
            self.close()
            raise
        return urls["web_url"]

    def _wait_for_urls(self) -> dict[str, str]:
        """Read the server's ``zmq_url=`` and ``web_url=`` lines (or its ``error=`` line)."""
        if self._proc is None:
            raise ViewerError("the meshcat server was not started")
        lines: queue.Queue[str | None] = queue.Queue()

        def pump(stream) -> None:
            for line in stream:
                lines.put(line.strip())
            lines.put(None)

        threading.Thread(target=pump, args=(self._proc.stdout,), daemon=True).start()
        urls: dict[str, str] = {}
        deadline = time.monotonic() + START_TIMEOUT_S
        while "web_url" not in urls:
            try:
                line = lines.get(timeout=max(deadline - time.monotonic(), 0.01))
            except queue.Empty:
                raise ViewerError(f"the meshcat server did not start within {START_TIMEOUT_S:g} s") from None
            if line is None or line.startswith("error="):
                message = line[len("error="):] if line else f"the meshcat server exited (status {self._returncode()})"
                hint = "; choose another with --port, or leave --port out to take a free one" if self.port else ""
                raise ViewerError(message + hint)
            key, _, value = line.partition("=")
            urls[key] = value
        return urls

    def _connect(self, urls: dict[str, str]) -> None:
        import meshcat
        import zmq

        self.url = urls["web_url"]
        if not self.url.startswith(f"http://{HOST}:"):  # pragma: no cover - guarded by fjdsc.viewer.server
            raise ViewerError(f"the meshcat server is not on {HOST}: {self.url}")
        with contextlib.redirect_stdout(io.StringIO()):  # meshcat prints its own banner
            self._vis = meshcat.Visualizer(zmq_url=urls["zmq_url"])
        self._vis.window.zmq_socket.setsockopt(zmq.RCVTIMEO, int(1000 * START_TIMEOUT_S))
        for command in self.scene.static_commands():
            self._send(command)

    def _send(self, command) -> None:
        import zmq

        try:
            self._vis.window.send(command)
        except zmq.Again as e:
            raise ViewerError(f"the meshcat server at {self.url} stopped answering") from e

    def _returncode(self) -> int | None:
        if self._proc is None:
            return None
        try:
            return self._proc.wait(timeout=2)
        except subprocess.TimeoutExpired:
            return None

    def close(self) -> None:
        """Stop the server process this viewer started (idempotent)."""
        proc, self._proc = self._proc, None
        if proc is not None and proc.poll() is None:
            proc.terminate()
            try:
                proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
        if proc is not None:
            for stream in (proc.stdin, proc.stdout):
                if stream is not None:
                    stream.close()
        if self._vis is not None:
            self._vis.window.zmq_socket.close(linger=0)
            self._vis = None

    def __enter__(self) -> LiveViewer:
        self.start()
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # -- playback -------------------------------------------------------------
    def show(self, time_s: float) -> None:
        """Put every moving node at its pose at one instant of the run [s]."""
        from meshcat.commands import SetTransform

        if self._vis is None:
            raise ViewerError("the viewer is not started")
        for path, pose in self.scene.poses_at(time_s):
            self._send(SetTransform(pose, scene_path(*path)))

    def play(
        self,
        speed: float = 1.0,
        fps: float = 30.0,
        stop_after: float | None = None,
        on_frame: Callable[[float], None] | None = None,
    ) -> int:
        """Play the run from the wall clock, looping, until ``stop_after`` or Ctrl-C.

        Args:
            speed: run seconds per wall-clock second (1 = real time).
            fps: updates per wall-clock second [1/s].
            stop_after: wall-clock seconds to play for, or None for ever.
            on_frame: called with the run time [s] shown at each update.

        Returns:
            The number of frames sent.
        """
        check_playback(speed, fps)
        motion = self.scene.motion
        cycle = motion.span / speed + HOLD_S  # [s, wall]
        period = 1.0 / fps
        start = time.perf_counter()
        frames = 0
        while True:
            now = time.perf_counter() - start
            if stop_after is not None and now >= stop_after:
                return frames
            run_time = float(motion.t[0]) + min((now % cycle) * speed, motion.span)
            self.show(run_time)
            frames += 1
            if on_frame is not None:
                on_frame(run_time)
            delay = period - (time.perf_counter() - start - now)
            if delay > 0:
                time.sleep(delay)


def view_run(
    run_dir: str | Path,
    *,
    speed: float = 1.0,
    port: int | None = None,
    fps: float = 30.0,
    deflection_scale: float = 1.0,
    open_browser: bool = False,
    stop_after: float | None = None,
    frame: str | None = None,
) -> None:
    """Serve a run on 127.0.0.1, print the URL, and play it in real time until Ctrl-C (or ``stop_after``).

    Ctrl-C (``KeyboardInterrupt``) stops the server and is raised on, so that ``fjdsc view`` exits 130.

    Args:
        run_dir: a folder written by ``fjdsc run``.
        speed: run seconds per wall-clock second (1 = real time).
        port: HTTP port, or None for the first free one from 7000.
        fps: updates per wall-clock second [1/s].
        deflection_scale: the motor needle shows q + scale (q_m - q); 1 draws the true deflection.
        open_browser: also open the URL in the default browser.
        stop_after: wall-clock seconds to play for, or None until Ctrl-C.
        frame: the frame whose reference path is drawn (None: the last frame of the chain).

    Raises:
        FjdscError: the folder is not a run, or its robot cannot be loaded.
        ViewerError: bad speed or fps, the port is in use, or the server does not start.
    """
    check_playback(speed, fps)
    require("viewer", "meshcat", "fjdsc view")
    scene = load_scene(run_dir, deflection_scale=deflection_scale, frame=frame)
    status = sys.stderr.isatty()
    span = scene.motion.span

    def report(run_time: float) -> None:
        sys.stderr.write(f"\rt = {run_time:7.3f} s of {span:.3f} s  (speed {speed:g}x)")
        sys.stderr.flush()

    with LiveViewer(scene, port=port) as viewer:
        print(f"meshcat viewer: {viewer.url}  (Ctrl-C to stop)", flush=True)
        if scene.diverged:
            print(f"note: the run diverged; shown up to t = {scene.motion.t[-1]:.4g} s", flush=True)
        if open_browser and viewer.url is not None:  # set once the viewer has started
            import webbrowser

            webbrowser.open(viewer.url, new=2)
        try:  # Ctrl-C ends the play; it reaches the command line, which exits 130 (the server stopped first)
            viewer.play(speed=speed, fps=fps, stop_after=stop_after, on_frame=report if status else None)
        finally:
            if status:
                sys.stderr.write("\n")
