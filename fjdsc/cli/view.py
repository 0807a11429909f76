"""The ``view`` and ``export-html`` subcommands (registered by ``fjdsc.cli.main``).

Nothing heavy is imported here: meshcat loads only when a command runs.
"""

from __future__ import annotations

import argparse

from fjdsc.cli.arguments import port, positive_float


def cmd_view(args: argparse.Namespace) -> int:
    """Serve a run on 127.0.0.1 and play it until Ctrl-C."""
    from fjdsc.viewer.live import view_run

    view_run(args.run_dir, speed=args.speed, port=args.port, fps=args.fps,
             deflection_scale=args.deflection_scale, open_browser=args.open, frame=args.frame)
    return 0


def cmd_export_html(args: argparse.Namespace) -> int:
    """Write a run as one offline HTML animation."""
    from fjdsc.viewer.html import export_html

    out = export_html(args.run_dir, args.output, speed=args.speed, fps=args.fps,
                      deflection_scale=args.deflection_scale, frame=args.frame)
    print(f"animation: {out} ({out.stat().st_size / 1e6:.2f} MB)")
    return 0


def _playback_options(p: argparse.ArgumentParser, fps: float) -> None:
    p.add_argument("--speed", type=positive_float, default=1.0,
                   help="run seconds per wall-clock second (default 1: real time; 0.25 is slow motion)")
    p.add_argument("--fps", type=positive_float, default=fps, help=f"frames per wall-clock second (default {fps:g})")
    p.add_argument("--deflection-scale", type=positive_float, default=1.0, metavar="S",
                   help="draw the motor needle at q + S (q_m - q) to make small joint deflections visible (default 1)")
    p.add_argument("--frame", metavar="NAME", help="the URDF frame whose reference path is drawn as a line "
                   "(default: the last frame of the chain, e.g. tool0)")


def register(subparsers) -> None:
    """Add ``view`` and ``export-html`` to the ``fjdsc`` command."""
    p = subparsers.add_parser(
        "view", help="play a run in a meshcat viewer in the browser (127.0.0.1), looping until Ctrl-C",
        description="Shows the arm at q(t), a green ghost at the reference q_d(t) with the path of its tool "
                    "frame as a line, and per joint a red motor needle (q_m) against a dark link needle (q): "
                    "their angle is the joint deflection.")
    p.add_argument("run_dir", help="a run folder written by 'fjdsc run'")
    p.add_argument("--port", type=port, help="HTTP port on 127.0.0.1 (default: first free from 7000)")
    p.add_argument("--open", action="store_true", help="also open the URL in the default browser")
    _playback_options(p, fps=30.0)
    p.set_defaults(func=cmd_view)

    p = subparsers.add_parser(
        "export-html", help="write a run as one self-contained HTML animation that opens offline",
        description="Writes <RUN_DIR>/animation.html (or --out FILE): the arm, the reference ghost and its "
                    "tool frame's path, the deflection needles, looping; nothing is fetched from the network.")
    p.add_argument("run_dir", help="a run folder written by 'fjdsc run'")
    p.add_argument(
        "-o", "--out", "--output", dest="output", help="the HTML file to write (default: RUN_DIR/animation.html)"
    )
    _playback_options(p, fps=30.0)
    p.set_defaults(func=cmd_export_html)
