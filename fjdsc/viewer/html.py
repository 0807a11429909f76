"""One self-contained HTML file that plays a run: ``fjdsc export-html RUN_DIR``.

The file holds meshcat's viewer script and the scene as msgpack commands
(base64), so it opens offline from disk and fetches nothing. It is written
without a meshcat server: the commands are the ones ``meshcat.Visualizer``
would send, lowered and packed here. The page keeps meshcat's global
``viewer`` (``viewer.animator``, ``viewer.scene_tree``), and the scene lives
under ``/meshcat/fjdsc`` (see ``fjdsc.viewer.scene``).
"""

from __future__ import annotations

import base64
import html as html_text
import json
from pathlib import Path

import numpy as np
import pinocchio as pin

from fjdsc._extras import require
from fjdsc.errors import RunFolderError, ViewerError
from fjdsc.files.folder import record_files, write_file_atomic
from fjdsc.viewer.scene import ROOT, ArmScene, load_scene

#: Seconds [s, wall time] the last frame is held before the animation starts again.
HOLD_S = 0.5
#: Largest frame rate accepted [1/s].
MAX_FPS = 240.0


def check_playback(speed: float, fps: float) -> None:
    """Check a speed factor (sim seconds per wall second) and a frame rate [1/s].

    Raises:
        ViewerError: either is not a positive finite number, or fps exceeds MAX_FPS.
    """
    if not (np.isfinite(speed) and 1e-3 <= speed <= 1e3):
        raise ViewerError(f"speed must be a factor in [0.001, 1000] (1 = real time), got {speed}")
    if not (np.isfinite(fps) and 0.1 <= fps <= MAX_FPS):
        raise ViewerError(f"fps must be in [0.1, {MAX_FPS:g}] frames per second, got {fps}")


def frame_times(scene: ArmScene, speed: float, fps: float) -> tuple[np.ndarray, np.ndarray]:
    """Key times of the animation [frames] and the run time shown at each [s].

    Frames are 1/fps apart in wall time, i.e. speed/fps apart in run time; the
    last sample of the run is always a key, and it is held for HOLD_S.
    """
    span = scene.motion.span
    end = span / speed * fps  # [frames]
    keys = np.arange(0.0, end, 1.0)
    keys = np.append(keys, end) if keys.size == 0 or end - keys[-1] > 1e-9 else keys
    times = scene.motion.t[0] + np.minimum(keys * speed / fps, span)
    keys = np.append(keys, keys[-1] + HOLD_S * fps)
    times = np.append(times, times[-1])
    return keys, times


def build_animation(scene: ArmScene, speed: float = 1.0, fps: float = 30.0):
    """A meshcat ``Animation`` of every moving node of the scene, looping forever.

    Args:
        scene: the run's scene.
        speed: run seconds per wall-clock second (2 plays twice as fast).
        fps: key frames per wall-clock second [1/s].

    Returns:
        The ``meshcat.commands.SetAnimation`` command.
    """
    from meshcat.animation import Animation, AnimationClip, AnimationTrack
    from meshcat.commands import SetAnimation
    from meshcat.path import Path as MeshcatPath

    check_playback(speed, fps)
    keys, times = frame_times(scene, speed, fps)
    tracks: dict[tuple[str, ...], tuple[list, list]] = {}
    for time in times:
        for path, pose in scene.poses_at(float(time)):
            positions, quaternions = tracks.setdefault(path, ([], []))
            quat = pin.Quaternion(pose[:3, :3]).coeffs()  # x, y, z, w
            if quaternions and np.dot(quaternions[-1], quat) < 0:
                quat = -quat  # keep the sign continuous for interpolation
            positions.append([float(v) for v in pose[:3, 3]])
            quaternions.append([float(v) for v in quat])
    frames = [float(k) for k in keys]
    clips = {}
    for path, (positions, quaternions) in tracks.items():
        clip = AnimationClip(fps=fps)
        clip.tracks["position"] = AnimationTrack("position", "vector3", list(frames), positions)
        clip.tracks["quaternion"] = AnimationTrack("quaternion", "quaternion", list(frames), quaternions)
        clips[MeshcatPath(ROOT + path)] = clip
    return SetAnimation(Animation(clips=clips, default_framerate=fps), play=True, repetitions=float("inf"))


def pack(command) -> bytes:
    """A meshcat command as the msgpack bytes the viewer's ``handle_command_bytearray`` reads."""
    import umsgpack

    return umsgpack.packb(command.lower())


def viewer_script() -> str:
    """meshcat's viewer script (three.js included), read from the installed meshcat package."""
    import meshcat

    path = Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js"
    if not path.is_file():
        raise ViewerError(f"meshcat's viewer script is missing ({path}); reinstall meshcat")
    script = path.read_text(encoding="utf-8")
    if "</script" in script.lower():  # pragma: no cover - would end the inline script early
        raise ViewerError(f"{path} contains '</script' and cannot be inlined")
    return script


_PAGE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{title}</title>
<style>
body {{ margin: 0; }}
#meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}
#fjdsc-legend {{ position: absolute; left: 10px; bottom: 10px; padding: 6px 9px; border-radius: 4px;
  background: rgba(255, 255, 255, 0.85); font: 13px/1.45 sans-serif; color: #222; pointer-events: none; }}
.fjdsc-swatch {{ display: inline-block; width: 11px; height: 11px; margin-right: 4px; vertical-align: -1px; }}
</style>
</head>
<body>
<div id="meshcat-pane"></div>
<div id="fjdsc-legend"><b>{name}</b> &nbsp;<span id="fjdsc-time"></span>{note}<br>
<span class="fjdsc-swatch" style="background:#888"></span>arm at q(t) &nbsp;
<span class="fjdsc-swatch" style="background:{desired}"></span>ghost at q<sub>d</sub>(t): tracking error &nbsp;
<span class="fjdsc-swatch" style="background:{motor}"></span>motor q<sub>m</sub> vs
<span class="fjdsc-swatch" style="background:{link}"></span>link q needles: joint deflection{scale} &nbsp;
<span class="fjdsc-swatch" style="background:{path}; height:3px; vertical-align:3px"></span>path of {frame} along
q<sub>d</sub>
</div>
<script>
{script}
</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
var fjdsc = {info};
(function () {{
  function handle(b64) {{
    var s = atob(b64), bytes = new Uint8Array(s.length);
    for (var i = 0; i < s.length; i++) bytes[i] = s.charCodeAt(i);
    viewer.handle_command_bytearray(bytes);
  }}
  [
{commands}
  ].forEach(handle);
  var label = document.getElementById("fjdsc-time");
  (function tick() {{
    var t = fjdsc.t0 + Math.min(viewer.animator.time * fjdsc.speed, fjdsc.span);
    label.textContent = "t = " + t.toFixed(2) + " s";
    requestAnimationFrame(tick);
  }})();
}})();
</script>
</body>
</html>
"""


def _css(rgb) -> str:
    return "#" + "".join(f"{round(255 * c):02x}" for c in rgb[:3])


def html_document(scene: ArmScene, commands: list[bytes], speed: float) -> str:
    """The page: meshcat's script inlined, then the commands, decoded and handled in order."""
    from fjdsc.viewer.scene import DESIRED_RGBA, LINK_NEEDLE_RGB, MOTOR_NEEDLE_RGB
    from fjdsc.viewer.trace import PATH_RGB

    lines = ",\n".join(f'    "{base64.b64encode(c).decode("ascii")}"' for c in commands)
    note = ""
    if scene.diverged:
        note = f" (the run diverged; shown up to t = {scene.motion.t[-1]:.4g} s)"
    scale = f" (&times;{scene.deflection_scale:g})" if scene.deflection_scale != 1 else ""
    info = {"name": scene.name, "t0": float(scene.motion.t[0]), "span": scene.motion.span, "speed": speed}
    return _PAGE.format(
        title=html_text.escape(f"fjdsc: {scene.name}"), name=html_text.escape(scene.name), note=html_text.escape(note),
        desired=_css(DESIRED_RGBA), motor=_css(MOTOR_NEEDLE_RGB), link=_css(LINK_NEEDLE_RGB), scale=scale,
        path=_css(PATH_RGB), frame=html_text.escape(scene.model.frames[scene.frame_id].name),
        script=viewer_script(), info=json.dumps(info).replace("</", "<\\/"), commands=lines,
    )


#: The last line of every page export_html writes: an existing file that ends with it may be replaced.
PAGE_SIGNATURE = "\n<!-- written by fjdsc export-html -->\n"


def check_replaceable_page(out: Path) -> None:
    """Refuse to write over a file fjdsc did not write (a user's file, or a run's own data).

    Raises:
        RunFolderError: ``out`` exists and is not a page of export-html.
    """
    if not out.exists():
        return
    if not out.is_file():  # a FIFO, a socket or a device: opening it could block, writing it would not be a page
        raise RunFolderError(f"{out} exists and is not a regular file; give another --out", path=str(out))
    try:
        with out.open("rb") as f:
            f.seek(max(0, out.stat().st_size - 200))
            tail = f.read().decode("utf-8", "replace")
    except OSError as e:
        raise RunFolderError(f"{out}: cannot read the file in the way: {e.strerror or e}", path=str(out)) from e
    if not tail.endswith(PAGE_SIGNATURE):
        raise RunFolderError(f"{out} exists and is not an animation fjdsc wrote; give another --out or move it away",
                             path=str(out))


def export_html(
    run_dir: str | Path,
    output: str | Path | None = None,
    *,
    speed: float = 1.0,
    fps: float = 30.0,
    deflection_scale: float = 1.0,
    frame: str | None = None,
) -> Path:
    """Write a run as one self-contained HTML animation (opens offline, loops forever).

    Args:
        run_dir: a folder written by ``fjdsc run``.
        output: the HTML file to write (default ``<run_dir>/animation.html``).
        speed: run seconds per wall-clock second (1 = real time).
        fps: key frames per wall-clock second [1/s].
        deflection_scale: the motor needle shows q + scale (q_m - q); 1 draws the true deflection.
        frame: the frame whose reference path is drawn (None: the last frame of the chain).

    Returns:
        The path of the file written.

    Raises:
        FjdscError: the folder is not a run or its robot cannot be loaded.
        ViewerError: bad speed or fps, missing columns, undrawable geometry, or the file cannot be written.
    """
    check_playback(speed, fps)
    require("viewer", "meshcat", "the HTML animation")
    out = Path(output) if output is not None else Path(run_dir) / "animation.html"
    if out.is_dir():
        raise ViewerError(f"{out} is a folder; give a file name such as {out / 'animation.html'}")
    check_replaceable_page(out)
    scene = load_scene(run_dir, deflection_scale=deflection_scale, frame=frame)
    commands = [pack(c) for c in scene.static_commands()]
    commands.append(pack(build_animation(scene, speed=speed, fps=fps)))
    page = html_document(scene, commands, speed) + PAGE_SIGNATURE
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        write_file_atomic(out, page)
        if out.parent.resolve() == Path(run_dir).resolve():
            record_files(out.parent, [out.name])  # the run folder's marker: fjdsc wrote this file too
    except OSError as e:
        raise ViewerError(f"cannot write {out}: {e.strerror or e}") from e
    return out
