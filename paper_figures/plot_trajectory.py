#!/usr/bin/python3
"""Figures of one planned motion from its trajectory file.

Reads a trajectory file (src/trajectory/README.md; written by `dircon run`
beside the metrics as <name>.trajectory.json) through `dircon kinematics`
(the C++ samples the plan's own interpolation and evaluates the model: the
stick figure's points and segments, the contact forces and impulses in world,
the terrain as geometry; paper_figures/plan_kinematics.py), and writes into
OUT_DIR:

  <name>.keyframes.png/.pdf   key-frame stick figures (the paper's Figs. 6, 7)
                              with the terrain: planar robots in the x-z
                              plane; 3D robots side (x-z) above front (y-z)
  <name>.timeseries.png/.pdf  base coordinates, joint angles, input torques
                              and contact forces (normal solid, tangential
                              x dashed, y dotted) vs time, the mode boundaries marked and
                              the modes named, impulses annotated
  <name>.gif                  the motion, animated (matplotlib + python3-pil), in
                              real time, or slowed down to last 3 s (the
                              speed is printed on it)

Left links are blue, right ones red, arms purple, the rest black; a contact point is a
filled green dot while its mode holds it, an open grey one otherwise.

The terrain is the one the C++ reports: stored in the trajectory file, or, for
a file written before it was stored, that of --config or of the config its
provenance.json names (read by the C++ config loader); the source is printed.

usage: /usr/bin/python3 plot_trajectory.py TRAJECTORY.json OUT_DIR [--dircon build/src/experiment/dircon]
          [--config experiments/x.yaml [--tier T]] [--robots DIR] [--samples 61] [--frames 6]
          [--gif-frames 60] [--no-gif] [--no-pdf]
Exit status 0 on success, 1 on a missing or malformed file (the message names it).
"""
import argparse
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import animation  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from figure_io import save_figure  # noqa: E402
import plan_kinematics as pk  # noqa: E402

SIDE_COLOURS = {"left": "tab:blue", "right": "tab:red", "arm": "tab:purple"}
MIN_GIF_SECONDS = 3.0
TANGENTIAL_STYLES = ("--", ":")  # contact force rows x, y; the normal (z) row is solid


def side(link):
    """'left', 'right', 'arm' (a link named ...arm or hand) or None, by the link's name."""
    for s in ("left", "right"):
        if link.startswith(s):
            return s
    return "arm" if ("arm" in link or "hand" in link) else None


def key_frames(kin, n):
    """Sample indices of the key frames: n > 0: the samples nearest n evenly spaced
    times; else every mode's first and middle sample and the last one (at most 9)."""
    t0, t1 = kin.start_time, kin.end_time
    if n and n > 0:
        return [kin.nearest(t0 + (t1 - t0) * i / max(n - 1, 1)) for i in range(n)]
    frames = []
    for j, m in enumerate(kin.modes):
        ids = kin.samples_of(j)
        mid = (m["start_time"] + m["end_time"]) / 2
        frames += [ids[0], min(ids, key=lambda i: abs(kin.t[i] - mid))]
    frames.append(len(kin.t) - 1)
    if len(frames) > 9:
        frames = [frames[round(i * (len(frames) - 1) / 8)] for i in range(9)]
    return frames


def segment_order(kin):
    """The segments, far (right) side first so the near side is drawn over it."""
    rank = {"right": 0, None: 1, "left": 2, "arm": 3}
    return sorted(kin.segments, key=lambda s: rank[side(s[0])])


class Stick:
    """The artists of one stick figure in one projection (world axes ix, iz)."""

    def __init__(self, ax, kin, ix, iz, i):
        self.kin, self.ix, self.iz = kin, ix, iz
        self.lines = []
        for link, a, b in segment_order(kin):
            s = side(link)
            (line,) = ax.plot([], [], "-", color=SIDE_COLOURS.get(s, "black"), linewidth=2.2 if s is None else 1.8,
                              alpha=0.55 if s == "right" and kin.planar else 1.0, solid_capstyle="round")
            self.lines.append((a, b, line))
        self.dots = ax.scatter([], [], s=18, zorder=5)
        self.update(i)

    def update(self, i):
        """Draws sample i: the C++'s world positions of the points, its mode's active contacts."""
        p = self.kin.p_W[i]
        for a, b, line in self.lines:
            line.set_data([p[a][self.ix], p[b][self.ix]], [p[a][self.iz], p[b][self.iz]])
        active = self.kin.active(i)
        names, pts = self.kin.contacts, self.kin.contact_points
        self.dots.set_offsets([[p[k][self.ix], p[k][self.iz]] for k in pts] or [[math.nan, math.nan]])
        self.dots.set_facecolors(["tab:green" if n in active else "white" for n in names] or ["white"])
        self.dots.set_edgecolors(["tab:green" if n in active else "0.5" for n in names] or ["white"])
        return [line for _, _, line in self.lines] + [self.dots]


def bounds(kin, samples, ix, iz):
    xs = [p[ix] for i in samples for p in kin.p_W[i]]
    zs = [p[iz] for i in samples for p in kin.p_W[i]]
    return min(xs), max(xs), min(zs), max(zs)


def draw_ground(ax, kin, x_lo, x_hi, front=False):
    """The C++'s terrain geometry: in x-z its profile, filled below; in y-z its levels
    (the lowest solid, the others dashed). Nothing for a robot without contacts."""
    terrain = kin.terrain
    if not kin.contacts:
        return
    if front:
        levels = sorted({s["z"] for s in terrain["surfaces"]})
        for k, z in enumerate(levels):
            ax.plot([x_lo, x_hi], [z] * 2, "-" if k == 0 else "--", color="0.3" if k == 0 else "0.5",
                    linewidth=1 if k == 0 else 0.8)
        ax.fill_between([x_lo, x_hi], [levels[0]] * 2, levels[0] - 0.05, color="0.85", zorder=0)
        return
    xs = [p[0] for p in terrain["profile_xz"]]
    zs = [p[1] for p in terrain["profile_xz"]]
    ax.fill_between(xs, zs, min(zs) - 0.05, color="0.85", zorder=0)
    ax.plot(xs, zs, color="0.3", linewidth=1)


def views(kin):
    """(name, ix, iz) of the projections drawn: x-z always, y-z for 3D robots."""
    return [("side (x-z)", 0, 2)] + ([] if kin.planar else [("front (y-z)", 1, 2)])


def describe_terrain(terrain):
    if terrain["kind"] == "flat":
        return f"flat (z0 = {terrain['z0']:g} m)"
    return (f"step (x >= {terrain['step_x']:g} m rises {terrain['step_height']:g} m above "
            f"z0 = {terrain['z0']:g} m)")


def title(kin):
    return f"{kin.robot_name}: {os.path.basename(kin.trajectory)}"


def plot_keyframes(kin, frames, out_png, pdf):
    vs = views(kin)
    n = len(frames)
    # One width for every panel (the widest frame), centred on each frame.
    spans = {v: [bounds(kin, [i], v[1], v[2]) for i in frames] for v in vs}
    z_lo = min(min(b[2] for b in spans[v]) for v in vs) - 0.08
    z_hi = max(max(b[3] for b in spans[v]) for v in vs) + 0.08
    width = max(max(b[1] - b[0] for b in spans[v]) for v in vs) + 0.3
    height = z_hi - z_lo
    fig, axes = plt.subplots(len(vs), n, figsize=(max(1.6, 2.6 * width / height) * n, 2.6 * len(vs)),
                             squeeze=False)
    for r, v in enumerate(vs):
        for c, i in enumerate(frames):
            ax = axes[r][c]
            b = spans[v][c]
            mid = (b[0] + b[1]) / 2
            x_lo, x_hi = mid - width / 2, mid + width / 2
            draw_ground(ax, kin, x_lo, x_hi, front=v[1] == 1)
            Stick(ax, kin, v[1], v[2], i)
            ax.set_xlim(x_lo, x_hi)
            ax.set_ylim(z_lo, z_hi)
            ax.set_aspect("equal")
            ax.tick_params(labelsize=6)
            if r == 0:
                ax.set_title(f"t = {kin.t[i]:.3f} s\n{kin.modes[kin.mode[i]]['name']}", fontsize=8)
            if c == 0:
                ax.set_ylabel(f"{v[0]}\nz [m]", fontsize=7)
            ax.set_xlabel("x [m]" if v[1] == 0 else "y [m]", fontsize=7)
    fig.suptitle(title(kin) + (f" ({describe_terrain(kin.terrain)})" if kin.contacts else ""), fontsize=9)
    fig.tight_layout()
    save_figure(fig, out_png, pdf, dpi=130, bbox_inches="tight")


def mark_modes(axes, kin):
    for j, m in enumerate(kin.modes):
        for ax in axes:
            if j % 2:
                ax.axvspan(m["start_time"], m["end_time"], color="0.93", zorder=0)
            if j:
                ax.axvline(m["start_time"], color="0.4", linestyle="--", linewidth=0.8)
        axes[0].text((m["start_time"] + m["end_time"]) / 2, 1.02, m["name"], transform=axes[0].get_xaxis_transform(),
                     ha="center", va="bottom", fontsize=7)


def plot_forces(ax, kin, j, ids, colour, seen):
    """Contact forces of mode j (normal = world z solid, tangential x, y dashed, dotted) and its impulses."""
    m = kin.modes[j]
    ts = [kin.t[i] for i in ids]
    tangential = (0,) if kin.planar else (0, 1)
    for name in m["contacts"]:
        k = kin.contacts.index(name)
        c, _ = colour(k)
        f = [kin.force_W[i][k] for i in ids]
        ax.plot(ts, [v[2] for v in f], "-", color=c, label=name if name not in seen else None)
        for a in tangential:
            ax.plot(ts, [v[a] for v in f], TANGENTIAL_STYLES[a], color=c, linewidth=1)
        seen.add(name)
    for n, name in enumerate(c for c in m["contacts"] if c in m["impulse_W"]):
        imp = m["impulse_W"][name]
        axes_shown = (0, 2) if kin.planar else (0, 1, 2)
        ax.annotate(f"Λ {name} ({', '.join('xyz'[a] for a in axes_shown)}) = ("
                    + ", ".join(f"{imp[a]:.3g}" for a in axes_shown) + ") N s",
                    (m["start_time"], 0), xytext=(4, 4 + 10 * n), textcoords="offset points", fontsize=6,
                    color=colour(kin.contacts.index(name))[0])


def plot_timeseries(kin, out_png, pdf):
    names = kin.coordinates
    lin = [i for i in range(kin.base_coordinates) if names[i] in ("base_x", "base_y", "base_z")]
    ang = [i for i in range(len(names)) if i not in lin]
    panels = ["base position [m]", "angles [rad]", "input torque [N m | N]", "contact force [N]"]
    has_base = bool(lin)
    if not has_base:
        panels = panels[1:]
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 2.2 * len(panels)), sharex=True)
    palette = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    styles = ["-", "--", ":", "-."]
    seen = set()  # contacts already in the legend

    def colour(i):
        return palette[i % len(palette)], styles[(i // len(palette)) % len(styles)]

    a = 1 if has_base else 0
    for j in range(len(kin.modes)):
        ids = kin.samples_of(j)
        ts = [kin.t[i] for i in ids]
        for k, c_i in enumerate(lin):
            c, s = colour(k)
            axes[0].plot(ts, [kin.q[i][c_i] for i in ids], s, color=c, label=names[c_i] if j == 0 else None)
        for k, c_i in enumerate(ang):
            c, s = colour(k)
            axes[a].plot(ts, [kin.q[i][c_i] for i in ids], s, color=c, linewidth=1.1,
                         label=names[c_i] if j == 0 else None)
        knots = [i for i in ids if kin.knot[i]]
        for k, name in enumerate(kin.actuated):
            c, s = colour(k)
            axes[a + 1].plot(ts, [kin.u[i][k] for i in ids], s, color=c, linewidth=1.1,
                             label=name if j == 0 else None)
            axes[a + 1].plot([kin.t[i] for i in knots], [kin.u[i][k] for i in knots], ".", color=c, markersize=3)
        plot_forces(axes[a + 2], kin, j, ids, colour, seen)
    for tr in ((0,) if kin.planar else (0, 1)) if seen else ():  # the line styles' key, once
        axes[-1].plot([], [], TANGENTIAL_STYLES[tr], color="0.4", linewidth=1, label=f"(tangential {'xy'[tr]})")
    mark_modes(axes, kin)
    for ax, label in zip(axes, panels):
        ax.set_ylabel(label, fontsize=8)
        ax.grid(True, linewidth=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=6, ncol=2 if len(ax.get_legend_handles_labels()[0]) > 6 else 1,
                      loc="center left", bbox_to_anchor=(1.01, 0.5))
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(title(kin), fontsize=9, y=1.0)
    fig.tight_layout()
    save_figure(fig, out_png, pdf, dpi=130, bbox_inches="tight")


def write_gif(kin, out_gif, max_frames, fps):
    duration = kin.end_time - kin.start_time
    n = max(2, min(max_frames, int(round(duration * fps)) + 1))
    frames = [kin.nearest(kin.start_time + duration * i / (n - 1)) for i in range(n)]
    play_seconds = max(duration, MIN_GIF_SECONDS)  # a short motion is slowed down to be seen
    speed = duration / play_seconds
    vs = views(kin)
    boxes = [bounds(kin, frames, v[1], v[2]) for v in vs]
    ground = min(s["z"] for s in kin.terrain["surfaces"]) if kin.contacts else math.inf
    fig, axes = plt.subplots(1, len(vs), figsize=(4.5 * len(vs), 4.0), squeeze=False)
    sticks = []
    for ax, v, b in zip(axes[0], vs, boxes):
        x_lo, x_hi = b[0] - 0.15, b[1] + 0.15
        z_lo, z_hi = min(b[2], ground) - 0.1, b[3] + 0.1
        draw_ground(ax, kin, x_lo, x_hi, front=v[1] == 1)
        ax.set_xlim(x_lo, x_hi)
        ax.set_ylim(z_lo, z_hi)
        ax.set_aspect("equal")
        ax.set_title(v[0], fontsize=8)
        ax.tick_params(labelsize=6)
        sticks.append(Stick(ax, kin, v[1], v[2], frames[0]))
    label = axes[0][0].text(0.02, 0.97, "", transform=axes[0][0].transAxes, va="top", fontsize=8)
    fig.suptitle(title(kin), fontsize=9)
    fig.tight_layout()

    def frame(k):
        i = frames[k]
        label.set_text(f"t = {kin.t[i]:.3f} s   {kin.modes[kin.mode[i]]['name']}"
                       + (f"   (x{speed:.2g} speed)" if speed < 0.99 else ""))
        artists = [label]
        for s in sticks:
            artists += s.update(i)
        return artists

    anim = animation.FuncAnimation(fig, frame, frames=n, blit=False)
    anim.save(out_gif, writer=animation.PillowWriter(fps=(n - 1) / play_seconds), dpi=100)
    plt.close(fig)


def stem(path):
    base = os.path.basename(path)
    for suffix in (".trajectory.json", ".json"):
        if base.endswith(suffix):
            return base[: -len(suffix)]
    return base


def make_figures(traj_path, out_dir, dircon=None, config=None, tier=None, robots=(), samples=None, frames=0,
                 gif=True, gif_frames=60, fps=20, pdf=True, log=print):
    """Writes the figures of one trajectory file; returns the paths written.

    Raises ValueError naming the file and key (or the dircon command's message)."""
    kin = pk.compute(traj_path, dircon, samples, config, tier, robots, log=log)
    os.makedirs(out_dir, exist_ok=True)
    base = os.path.join(out_dir, stem(traj_path))
    written = [base + ".keyframes.png", base + ".timeseries.png"]
    plot_keyframes(kin, key_frames(kin, frames), written[0], pdf)
    plot_timeseries(kin, written[1], pdf)
    if pdf:
        written += [os.path.splitext(p)[0] + ".pdf" for p in written[:2]]
    if gif:
        written.append(base + ".gif")
        write_gif(kin, written[-1], gif_frames, fps)
    return written


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("trajectory", help="a trajectory file (<name>.trajectory.json)")
    ap.add_argument("out_dir", help="directory for the figures (created if missing)")
    pk.add_source_arguments(ap)
    ap.add_argument("--samples", type=int, help="samples per mode (dircon kinematics --samples; default 61)")
    ap.add_argument("--frames", type=int, default=0, help="key frames, evenly spaced (default: each mode's start, "
                                                          "middle, and the end)")
    ap.add_argument("--gif-frames", type=int, default=60, help="at most this many GIF frames (default 60)")
    ap.add_argument("--fps", type=float, default=20, help="GIF frames per second of motion (default 20)")
    ap.add_argument("--no-gif", action="store_true")
    ap.add_argument("--no-pdf", action="store_true")
    args = ap.parse_args(argv)
    try:
        if args.gif_frames < 2 or args.fps <= 0:
            raise ValueError("--gif-frames must be >= 2 and --fps > 0")
        written = make_figures(args.trajectory, args.out_dir, args.dircon, args.config, args.tier, args.robots,
                               args.samples, args.frames, not args.no_gif, args.gif_frames, args.fps,
                               not args.no_pdf)
    except (OSError, ValueError) as e:
        print(f"plot_trajectory.py: error: {e}", file=sys.stderr)
        return 1
    for p in written:
        print(f"wrote {p}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
