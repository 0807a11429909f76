"""The loop-effects section of ``docs/real_loop.md``: each typical effect alone, and all together, per config.

Every row is one compiled sampled run (``simulation.engine: cvodes``, the config's own rate and duration)
of a ``configs/real_loop/*_{1,4}khz.yaml`` config with the sections of ``typical_effects`` merged in.
"""

from __future__ import annotations

from fjdsc.analysis.typical_effects import (
    ALL,
    ALL_MEASURED,
    ALL_TEXT,
    FRICTION_FRACTION,
    GEAR_RATIO,
    ONE_COUNT_17,
    PAPER_ARM_DRIVE,
    PAYLOADS,
)


def steady_text(r: dict) -> str:
    """The steady-error cell: the ratio, or when the run diverged."""
    return f"diverged at {r['t_end']:.3g} s" if r["diverged"] else f"{r['steady_error']:.3g}"


def peak_text(r: dict) -> str:
    """The peak-torque cell: per joint [N.m], or a dash for a diverged run (its peak is the divergence's)."""
    return "-" if r["diverged"] else ", ".join(f"{v:.4g}" for v in r["peak"])


def _arm(config: str) -> str:
    return config.rsplit("_", 1)[0]


def _outcome(r: dict, ideal: dict) -> str:
    """How a run ended: diverged, lost (bounded, final error past the amplitude) or its error and peak."""
    if r["diverged"]:
        return f"diverge at {r['t_end']:.3g} s"
    peak = f"peak |u| {max(r['peak']):.4g} N.m ({max(r['peak']) / max(ideal['peak']):.3g}x the ideal's)"
    if r["steady_error"] > 1.0:
        return f"lose the arm without diverging (final error {r['steady_error']:.3g}x the amplitude, {peak})"
    return f"{r['steady_error']:.3g}, {peak}"


def effects_summary(rows: list[dict]) -> str:
    """Per arm, what the effects do at 1 kHz against 4 kHz: the ideal error, the effects that lose the loop,
    the one that costs the most accuracy, and all together; every number from the rows."""
    out = []
    for arm in dict.fromkeys(_arm(r["config"]) for r in rows):
        parts = []
        for config in dict.fromkeys(r["config"] for r in rows if _arm(r["config"]) == arm):
            mine = [r for r in rows if r["config"] == config]
            ideal = next(r for r in mine if r["effect"] == "ideal")
            alone = [r for r in mine if r["effect"] not in ("ideal", ALL, ALL_MEASURED)]
            lost = [r for r in alone if r["diverged"]]
            kept = [r for r in alone if not r["diverged"]]
            worst = max(kept, key=lambda r: r["steady_error"]) if kept else None
            text = f"at {ideal['rate'] / 1000:g} kHz the ideal loop's steady error is {ideal['steady_error']:.3g}"
            text += "; " + ("no effect alone loses the loop" if not lost else
                            "alone, " + ", ".join(f"{r['effect']} loses it (at {r['t_end']:.3g} s)" for r in lost))
            if worst is not None:
                text += (f"; of the others {worst['effect']} costs the most ({worst['steady_error']:.3g}, "
                         f"{worst['steady_error'] / ideal['steady_error']:.3g}x the ideal)")
            for name in (ALL, ALL_MEASURED):
                every = next(r for r in mine if r["effect"] == name)
                text += f"; {'all together' if name == ALL else 'all but the encoders'} " + _outcome(every, ideal)
            parts.append(text)
        out.append(f"- **{arm}**: " + "; ".join(parts) + ".")
    return "\n".join(out) + "\n"


def effects_section(data: dict, table) -> str:
    """The loop effects' section: values and sources, the table (rendered by ``table``) and the summary."""
    rows = data.get("effects")
    if not rows:
        return "_Not yet measured: run `python benchmarks/real_loop.py --effects-only`._\n"
    body = table("effects", ["config", "effect", "steady error / amplitude", "peak abs u per joint [N.m]"], [
        [r["config"], r["effect"], steady_text(r), peak_text(r)] for r in rows])
    return f"""Each row is one compiled sampled run (the cvodes engine's generated C, the config's own rate and
duration: 5 s for the paper arm, 4 s for UR5 and Panda) of a `configs/real_loop/*_{{1,4}}khz.yaml` config (gains
suggested for its rate) with one effect of `fjdsc.analysis.typical_effects` merged in, or all of them ("all":
{ALL_TEXT}), or all of them but the encoders (the noise kept, velocities measured). A limited torque at its
limit shows as the limit in the peak column. The sections of every row are in `benchmarks/results/real_loop.json` \
(key `effects`); rerun one with
`fjdsc run CONFIG` after adding them to a copy of the config.

Values and their sources (orders of magnitude; `fjdsc/analysis/typical_effects.py` and `docs/loop_effects.md`):

- torque limit: the URDF's effort limits (UR5 150/28 N.m, Panda 87/12 N.m); for the paper arm, whose URDF states a
  placeholder 10000 N.m, the drive stated above ({'/'.join(f'{v:g}' for v in PAPER_ARM_DRIVE)} N.m);
- noise: σ one count of a 17-bit encoder on q (1/{GEAR_RATIO} of it on q_m, behind a {GEAR_RATIO}:1 gear), 1e-3 rad/s on
  q̇ and q̇_m (seed 1);
- encoders: 17 and 20 bits per revolution on the link (single-turn absolute encoders of 17-20 bits), the motor
  side of the same resolution behind a {GEAR_RATIO}:1 harmonic drive (catalogue ratios 50-160); velocities by backward
  difference, or a 200 Hz first-order filter;
- delay: 1 and 2 samples (the torque computed at sample k written on the next bus cycle; a drive that latches the
  set point on its own cycle adds another);
- friction: Coulomb {FRICTION_FRACTION * 100:g} % of the torque limit on the motor [N.m] and the same number as \
viscous [N.m.s/rad]
  (harmonic drives: a few percent of the rated torque; Tuttle & Seering 1996, Kircanski & Goldenberg 1997), the
  Coulomb term smoothed over 0.01 rad/s;
- payload: {', '.join(f'{m:g} kg at `{f}`' for f, m in PAYLOADS)} (UR5, Panda, paper arm; unknown to the
  controller; its estimates start from the nominal arm);
- K −20 %, J +20 % (the true plant's stiffness and motor inertia; the gains and estimates from the nominal ones).

{body}
What they do, 1 kHz against 4 kHz (steady error: the worst joint's final-second max |e| over its amplitude):

{effects_summary(rows)}
One count of the 17-bit link encoder is {ONE_COUNT_17:.3g} rad, so a backward difference moves in steps of
{ONE_COUNT_17 * 1000:.3g} rad/s at 1 kHz and {ONE_COUNT_17 * 4000:.3g} rad/s at 4 kHz (one count over one sample \
period): the
faster loop's velocity estimate is the coarser, and its higher-bandwidth gains pass more of it to the torque.
"""
