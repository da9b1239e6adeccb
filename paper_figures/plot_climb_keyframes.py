#!/usr/bin/python3
"""The climb's key frames as in the paper's Fig. 6, from the C++ kinematics.

Fig. 6 of the paper ("a sequence of states from the executed trajectory as
the robot uses its arm to help climb up onto the step in less than 3
seconds") shows the planar climber at successive instants of one motion.
This script draws one panel per contact event of a climb plan, the same
states Fig. 6 walks through: standing before the step, the hand landing on
the step top, the left foot lifting off, mid-swing, the left foot landing on
the top, mid-swing of the right foot, the right foot landing, standing on
the top at the end; each panel shows the step, the stick figure (from `dircon
kinematics`: the C++ samples the plan's interpolation and evaluates the
model; paper_figures/plan_kinematics.py) and the paths of both toes over the
whole plan (the swing height is visible at a glance), with the toes' peak
heights in the title.

usage: /usr/bin/python3 plot_climb_keyframes.py TRAJECTORY.json OUT.png [--dircon BIN]
          [--config experiments/planar_climb.yaml [--tier T]] [--robots DIR] [--samples 81] [--no-pdf]
Exit status 0 on success, 1 on a missing or malformed file or a plan that is
not a climb (its modes do not have the names below; the message says which).
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from figure_io import save_figure  # noqa: E402
import plan_kinematics as pk  # noqa: E402
from plot_trajectory import Stick, draw_ground, SIDE_COLOURS  # noqa: E402

MODES = ("stand", "reach", "swing_left", "swing_right", "stand_top")
# (label, mode, where in the mode: 0 start, 0.5 middle, 1 end)
EVENTS = (("standing before the step", "stand", 0.0), ("hand on the step top", "reach", 0.0),
          ("left foot lifts off", "swing_left", 0.0), ("left foot swings", "swing_left", 0.5),
          ("left foot lands on the top", "swing_right", 0.0), ("right foot swings", "swing_right", 0.5),
          ("right foot lands, hand off", "stand_top", 0.0), ("standing on the top", "stand_top", 1.0))


def event_samples(kin):
    """(label, sample index) of each event; ValueError if a climb mode is missing."""
    names = [m["name"] for m in kin.modes]
    missing = [m for m in MODES if m not in names]
    if missing:
        raise ValueError(f"{kin.trajectory}: modes: not the climb's (missing {', '.join(missing)}; have "
                         f"{', '.join(names)})")
    out = []
    for label, name, where in EVENTS:
        m = kin.modes[names.index(name)]
        t = m["start_time"] + where * (m["end_time"] - m["start_time"])
        ids = kin.samples_of(names.index(name))
        out.append((label, min(ids, key=lambda i: abs(kin.t[i] - t))))
    return out


def toe_paths(kin):
    """{side: ([x], [z])} of each toe contact over all samples."""
    paths = {}
    for name, point in zip(kin.contacts, kin.contact_points):
        if name.endswith("_toe"):
            paths[name.split("_")[0]] = ([p[point][0] for p in kin.p_W], [p[point][2] for p in kin.p_W])
    return paths


def plot(kin, out_png, pdf):
    events = event_samples(kin)
    paths = toe_paths(kin)
    xs = [p[0] for ps in kin.p_W for p in ps]
    zs = [p[2] for ps in kin.p_W for p in ps]
    x_lo, x_hi, z_lo, z_hi = min(xs) - 0.1, max(xs) + 0.1, min(0.0, min(zs)) - 0.05, max(zs) + 0.1
    cols = 4
    rows = (len(events) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(3.0 * cols, 3.0 * rows * (z_hi - z_lo) / (x_hi - x_lo) + 0.6),
                             squeeze=False)
    for c, (label, i) in enumerate(events):
        ax = axes[c // cols][c % cols]
        draw_ground(ax, kin, x_lo, x_hi)
        for s, (px, pz) in paths.items():
            ax.plot(px, pz, ":", color=SIDE_COLOURS[s], linewidth=0.8)
        Stick(ax, kin, 0, 2, i)
        ax.set_xlim(x_lo, x_hi)
        ax.set_ylim(z_lo, z_hi)
        ax.set_aspect("equal")
        ax.tick_params(labelsize=6)
        ax.set_title(f"{label}\nt = {kin.t[i]:.2f} s", fontsize=8)
    for c in range(len(events), rows * cols):
        axes[c // cols][c % cols].axis("off")
    peaks = ", ".join(f"{s} toe peak z = {max(pz):.2f} m" for s, (_, pz) in sorted(paths.items()))
    fig.suptitle(f"{kin.robot_name}: {os.path.basename(kin.trajectory)}; {kin.end_time - kin.start_time:.2f} s; "
                 f"{peaks} (dotted: toe paths)", fontsize=9)
    fig.tight_layout()
    save_figure(fig, out_png, pdf, dpi=130, bbox_inches="tight")


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("trajectory", help="a climb's trajectory file (<name>.trajectory.json)")
    ap.add_argument("out_png", help="the PNG to write (and a PDF beside it)")
    pk.add_source_arguments(ap)
    ap.add_argument("--samples", type=int, default=81, help="samples per mode (dircon kinematics --samples)")
    ap.add_argument("--no-pdf", action="store_true")
    args = ap.parse_args(argv)
    try:
        kin = pk.compute(args.trajectory, args.dircon, args.samples, args.config, args.tier, args.robots or ())
        plot(kin, args.out_png, not args.no_pdf)
    except (OSError, ValueError) as e:
        print(f"plot_climb_keyframes.py: error: {e}", file=sys.stderr)
        return 1
    print(f"wrote {args.out_png}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
