#!/usr/bin/python3
"""Figures of one planned motion from its trajectory file.

Reads a trajectory file (src/trajectory/README.md; written by `dircon run`
beside the metrics as <name>.trajectory.json) and the robot's model file and
URDF (robots/<robot.name>/model.yaml unless --model is given; the file's
robot.name and robot.model_sha256 must match them), and writes into OUT_DIR:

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

The terrain is not stored in a trajectory file: --terrain flat[:z0] or
step:X:H[:z0] (riser at x = X, rising H, as multibody::Terrain); without it
the terrain is inferred from the heights of the active contacts at the knots
(one level: flat; two: a step between them) and printed.

usage: /usr/bin/python3 plot_trajectory.py TRAJECTORY.json OUT_DIR [--model robots/<r>/model.yaml]
          [--terrain step:0.4:0.3] [--frames 6] [--gif-frames 60] [--no-gif] [--no-pdf]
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
import robot_kinematics as rk  # noqa: E402
from figure_io import save_figure  # noqa: E402
import trajectory_io as ti  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SIDE_COLOURS = {"left": "tab:blue", "right": "tab:red", "arm": "tab:purple"}
SAMPLES_PER_MODE = 60
MIN_GIF_SECONDS = 3.0
TANGENTIAL_STYLES = ("--", ":")  # contact force rows x, y; the normal (z) row is solid


class Terrain:
    """flat: z = z0; step: z = z0 + height for x >= x_step (multibody/terrain.h)."""

    def __init__(self, kind="flat", z0=0.0, step_x=0.0, step_height=0.0):
        self.kind, self.z0, self.step_x, self.step_height = kind, z0, step_x, step_height

    @staticmethod
    def parse(spec):
        parts = spec.split(":")
        try:
            nums = [float(p) for p in parts[1:]]
        except ValueError:
            nums = None
        if parts[0] == "flat" and nums is not None and len(nums) <= 1:
            return Terrain("flat", *nums)
        if parts[0] == "step" and nums is not None and len(nums) in (2, 3):
            return Terrain("step", nums[2] if len(nums) == 3 else 0.0, nums[0], nums[1])
        raise ValueError(f"--terrain {spec}: expected flat[:z0] or step:X:HEIGHT[:z0]")

    def describe(self):
        if self.kind == "flat":
            return f"flat (z0 = {self.z0:g} m)"
        return f"step (x >= {self.step_x:g} m rises {self.step_height:g} m above z0 = {self.z0:g} m)"

    def profile(self, x_lo, x_hi):
        """The ground's outline in the x-z plane between x_lo and x_hi."""
        if self.kind == "step" and x_lo < self.step_x < x_hi:
            top = self.z0 + self.step_height
            return [x_lo, self.step_x, self.step_x, x_hi], [self.z0, self.z0, top, top]
        z = self.z0 + (self.step_height if self.kind == "step" and x_lo >= self.step_x else 0.0)
        return [x_lo, x_hi], [z, z]


def infer_terrain(traj, robot):
    """Terrain from the heights of the active contacts at the knots (see the module doc);
    None for a robot without contacts (nothing is drawn)."""
    if not robot.contacts:
        return None
    pts = []
    for m in traj.modes:
        for t in m.knot_times:
            c = robot.contact_positions(m.state(t)[:robot.nq])
            pts += [c[name] for name in m.contacts if name in c]
    if not pts:
        return Terrain("flat", 0.0)
    zs = sorted(p[2] for p in pts)
    levels = [[zs[0]]]  # heights grouped where consecutive ones are > 2 cm apart
    for z in zs[1:]:
        if z - levels[-1][-1] > 0.02:
            levels.append([])
        levels[-1].append(z)
    if len(levels) == 2 and all(lv[-1] - lv[0] < 0.01 for lv in levels):
        lo, hi = levels[0][len(levels[0]) // 2], levels[1][len(levels[1]) // 2]
        low_x = [p[0] for p in pts if p[2] < (lo + hi) / 2]
        high_x = [p[0] for p in pts if p[2] >= (lo + hi) / 2]
        x = (max(low_x) + min(high_x)) / 2 if max(low_x) < min(high_x) else sum(high_x) / len(high_x)
        return Terrain("step", round(lo, 6) + 0.0, round(x, 4), round(hi - lo, 6))
    # One level, or heights that are not one or two levels (then the lowest
    # contact's height, so that nothing is drawn below the ground).
    return Terrain("flat", round(zs[len(zs) // 2] if len(levels) == 1 else zs[0], 6) + 0.0)


def find_model(traj, model, robots_dirs):
    if model:
        return model
    for d in robots_dirs:
        p = os.path.join(d, traj.robot_name, "model.yaml")
        if os.path.isfile(p):
            return p
    raise ValueError(f"{traj.path}: robot.name: no model file {traj.robot_name}/model.yaml in "
                     f"{', '.join(robots_dirs)}; pass --model or --robots")


def side(link):
    """'left', 'right', 'arm' (a link named ...arm or hand) or None, by the link's name."""
    for s in ("left", "right"):
        if link.startswith(s):
            return s
    return "arm" if ("arm" in link or "hand" in link) else None


def key_frame_times(traj, n):
    """n > 0: n evenly spaced times; else every mode's start, middle and the end."""
    t0, t1 = traj.start_time, traj.end_time
    if n and n > 0:
        return [t0 + (t1 - t0) * i / max(n - 1, 1) for i in range(n)]
    times = []
    for m in traj.modes:
        times += [m.start_time, (m.start_time + m.end_time) / 2]
    times.append(t1)
    if len(times) > 9:
        times = [times[round(i * (len(times) - 1) / 8)] for i in range(9)]
    return times


class Stick:
    """The artists of one stick figure in one projection (axes ix, iz of the world)."""

    def __init__(self, ax, robot, ix, iz, q, active):
        self.robot, self.ix, self.iz = robot, ix, iz
        self.lines = []
        for link, _ in self.segments(q):
            s = side(link)
            (line,) = ax.plot([], [], "-", color=SIDE_COLOURS.get(s, "black"), linewidth=2.2 if s is None else 1.8,
                              alpha=0.55 if s == "right" and robot.planar else 1.0, solid_capstyle="round")
            self.lines.append((link, line))
        self.dots = ax.scatter([], [], s=18, zorder=5)
        self.update(q, active)

    def segments(self, q):
        """The robot's segments, far (right) side first so the near side is drawn over it."""
        return sorted(self.robot.segments(q), key=lambda s: {"right": 0, None: 1, "left": 2, "arm": 3}[side(s[0])])

    def update(self, q, active):
        for (_, line), (_, (a, b)) in zip(self.lines, self.segments(q)):
            line.set_data([a[self.ix], b[self.ix]], [a[self.iz], b[self.iz]])
        c = self.robot.contact_positions(q)
        names = [n for n, _, _ in self.robot.contacts]
        self.dots.set_offsets([[c[n][self.ix], c[n][self.iz]] for n in names] or [[math.nan, math.nan]])
        self.dots.set_facecolors(["tab:green" if n in active else "white" for n in names] or ["white"])
        self.dots.set_edgecolors(["tab:green" if n in active else "0.5" for n in names] or ["white"])
        return [line for _, line in self.lines] + [self.dots]


def bounds(robot, qs, ix, iz):
    xs, zs = [], []
    for q in qs:
        for _, (a, b) in robot.segments(q):
            xs += [a[ix], b[ix]]
            zs += [a[iz], b[iz]]
        for p in robot.contact_positions(q).values():
            xs.append(p[ix])
            zs.append(p[iz])
    return min(xs), max(xs), min(zs), max(zs)


def draw_ground(ax, terrain, x_lo, x_hi, front=False):
    if terrain is None:
        return
    if front:  # y-z view: the ground level (and the step's top, dashed)
        ax.plot([x_lo, x_hi], [terrain.z0] * 2, color="0.3", linewidth=1)
        if terrain.kind == "step":
            ax.plot([x_lo, x_hi], [terrain.z0 + terrain.step_height] * 2, "--", color="0.5", linewidth=0.8)
        ax.fill_between([x_lo, x_hi], [terrain.z0] * 2, terrain.z0 - 0.05, color="0.85", zorder=0)
        return
    xs, zs = terrain.profile(x_lo, x_hi)
    ax.fill_between(xs, zs, min(zs) - 0.05, color="0.85", zorder=0, step=None)
    ax.plot(xs, zs, color="0.3", linewidth=1)


def views(robot):
    """(name, ix, iz) of the projections drawn: x-z always, y-z for 3D robots."""
    return [("side (x-z)", 0, 2)] + ([] if robot.planar else [("front (y-z)", 1, 2)])


def q_at(traj, robot, t):
    return traj.state(t)[:robot.nq]


def plot_keyframes(traj, robot, terrain, times, out_png, pdf):
    vs = views(robot)
    qs = [q_at(traj, robot, t) for t in times]
    n = len(times)
    # One width for every panel (the widest frame), centred on each frame.
    spans = {v: [bounds(robot, [q], v[1], v[2]) for q in qs] for v in vs}
    z_lo = min(min(b[2] for b in spans[v]) for v in vs) - 0.08
    z_hi = max(max(b[3] for b in spans[v]) for v in vs) + 0.08
    width = max(max(b[1] - b[0] for b in spans[v]) for v in vs) + 0.3
    height = z_hi - z_lo
    fig, axes = plt.subplots(len(vs), n, figsize=(max(1.6, 2.6 * width / height) * n, 2.6 * len(vs)),
                             squeeze=False)
    for r, v in enumerate(vs):
        for c, (t, q) in enumerate(zip(times, qs)):
            ax = axes[r][c]
            b = spans[v][c]
            mid = (b[0] + b[1]) / 2
            x_lo, x_hi = mid - width / 2, mid + width / 2
            draw_ground(ax, terrain, x_lo, x_hi, front=v[1] == 1)
            Stick(ax, robot, v[1], v[2], q, set(traj.mode_at(t).contacts))
            ax.set_xlim(x_lo, x_hi)
            ax.set_ylim(z_lo, z_hi)
            ax.set_aspect("equal")
            ax.tick_params(labelsize=6)
            if r == 0:
                ax.set_title(f"t = {t:.3f} s\n{traj.mode_at(t).name}", fontsize=8)
            if c == 0:
                ax.set_ylabel(f"{v[0]}\nz [m]", fontsize=7)
            ax.set_xlabel("x [m]" if v[1] == 0 else "y [m]", fontsize=7)
    fig.suptitle(f"{traj.robot_name}: {os.path.basename(traj.path)}" + (f" ({terrain.describe()})" if terrain else ""),
                 fontsize=9)
    fig.tight_layout()
    save_figure(fig, out_png, pdf, dpi=130, bbox_inches="tight")


def mode_samples(m):
    ts = sorted(set([m.start_time + (m.end_time - m.start_time) * i / SAMPLES_PER_MODE
                     for i in range(SAMPLES_PER_MODE + 1)] + list(m.state_times)))
    return ts


def mark_modes(axes, traj):
    for j, m in enumerate(traj.modes):
        for ax in axes:
            if j % 2:
                ax.axvspan(m.start_time, m.end_time, color="0.93", zorder=0)
            if j:
                ax.axvline(m.start_time, color="0.4", linestyle="--", linewidth=0.8)
        axes[0].text((m.start_time + m.end_time) / 2, 1.02, m.name, transform=axes[0].get_xaxis_transform(),
                     ha="center", va="bottom", fontsize=7)


def plot_timeseries(traj, robot, out_png, pdf):
    nb = len(rk.BASE_COORDINATES[robot.base])
    names = robot.coordinates
    lin = [i for i in range(nb) if names[i] in ("base_x", "base_y", "base_z")]
    ang = [i for i in range(robot.nq) if i not in lin]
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

    for j, m in enumerate(traj.modes):
        ts = mode_samples(m)
        xs = [m.state(t) for t in ts]
        a = 0
        if has_base:
            for k, i in enumerate(lin):
                c, s = colour(k)
                axes[0].plot(ts, [x[i] for x in xs], s, color=c, label=names[i] if j == 0 else None)
            a = 1
        for k, i in enumerate(ang):
            c, s = colour(k)
            axes[a].plot(ts, [x[i] for x in xs], s, color=c, linewidth=1.1, label=names[i] if j == 0 else None)
        for k in range(traj.nu):
            c, s = colour(k)
            axes[a + 1].plot(m.input_times, [u[k] for u in m.input_values], s, color=c, marker=".", markersize=3,
                             linewidth=1.1, label=(robot.actuated[k] if k < len(robot.actuated) else f"u{k}")
                             if j == 0 else None)
        rows, _ = robot.contact_rows(m.contacts)
        for name in m.contacts:
            ci = robot.contact_index.get(name, 0)
            c, _ = colour(ci)
            r0 = rows[name]
            normal = robot.point_dim - 1  # z is the last row of a point (terrain normal +z)
            axes[a + 2].plot(m.force_times, [f[r0 + normal] for f in m.force_values], "-", color=c,
                             label=name if name not in seen else None)
            for tr in range(robot.point_dim - 1):
                axes[a + 2].plot(m.force_times, [f[r0 + tr] for f in m.force_values], TANGENTIAL_STYLES[tr],
                                 color=c, linewidth=1)
            seen.add(name)
            if m.impulse:
                imp = m.impulse[r0:r0 + robot.point_dim]
                axes[a + 2].annotate(f"Λ {name} ({', '.join('xyz'[k] for k in robot.axes)}) = ("
                                     + ", ".join(f"{v:.3g}" for v in imp) + ") N s",
                                     (m.start_time, 0), xytext=(4, 4 + 10 * m.contacts.index(name)),
                                     textcoords="offset points", fontsize=6, color=c)
    for tr in range(robot.point_dim - 1 if seen else 0):  # the line styles' key, once
        axes[-1].plot([], [], TANGENTIAL_STYLES[tr], color="0.4", linewidth=1, label=f"(tangential {'xy'[tr]})")
    mark_modes(axes, traj)
    for ax, label in zip(axes, panels):
        ax.set_ylabel(label, fontsize=8)
        ax.grid(True, linewidth=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=6, ncol=2 if len(ax.get_legend_handles_labels()[0]) > 6 else 1,
                      loc="center left", bbox_to_anchor=(1.01, 0.5))
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(f"{traj.robot_name}: {os.path.basename(traj.path)}", fontsize=9, y=1.0)
    fig.tight_layout()
    save_figure(fig, out_png, pdf, dpi=130, bbox_inches="tight")



def write_gif(traj, robot, terrain, out_gif, max_frames, fps):
    duration = traj.end_time - traj.start_time
    n = max(2, min(max_frames, int(round(duration * fps)) + 1))
    times = [traj.start_time + duration * i / (n - 1) for i in range(n)]
    qs = [q_at(traj, robot, t) for t in times]
    play_seconds = max(duration, MIN_GIF_SECONDS)  # a short motion is slowed down to be seen
    speed = duration / play_seconds
    vs = views(robot)
    boxes = [bounds(robot, qs, v[1], v[2]) for v in vs]
    fig, axes = plt.subplots(1, len(vs), figsize=(4.5 * len(vs), 4.0), squeeze=False)
    sticks = []
    for ax, v, b in zip(axes[0], vs, boxes):
        x_lo, x_hi = b[0] - 0.15, b[1] + 0.15
        z_lo, z_hi = min(b[2], terrain.z0 if terrain else b[2]) - 0.1, b[3] + 0.1
        draw_ground(ax, terrain, x_lo, x_hi, front=v[1] == 1)
        ax.set_xlim(x_lo, x_hi)
        ax.set_ylim(z_lo, z_hi)
        ax.set_aspect("equal")
        ax.set_title(v[0], fontsize=8)
        ax.tick_params(labelsize=6)
        sticks.append(Stick(ax, robot, v[1], v[2], qs[0], set(traj.mode_at(times[0]).contacts)))
    label = axes[0][0].text(0.02, 0.97, "", transform=axes[0][0].transAxes, va="top", fontsize=8)
    fig.suptitle(f"{traj.robot_name}: {os.path.basename(traj.path)}", fontsize=9)
    fig.tight_layout()

    def frame(i):
        m = traj.mode_at(times[i])
        label.set_text(f"t = {times[i]:.3f} s   {m.name}" + (f"   (x{speed:.2g} speed)" if speed < 0.99 else ""))
        artists = [label]
        for s in sticks:
            artists += s.update(qs[i], set(m.contacts))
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


def make_figures(traj_path, out_dir, model=None, robots_dirs=None, terrain=None, frames=0, gif=True,
                 gif_frames=60, fps=20, pdf=True, allow_model_mismatch=False, log=print):
    """Writes the figures of one trajectory file; returns the paths written.

    Raises ValueError (TrajectoryError, RobotError) naming the file and key."""
    robots_dirs = robots_dirs or [os.path.join(REPO, "robots")]
    # First pass without the robot to learn its name, then again with the force sizes checked.
    traj = ti.load(traj_path)
    model_file = find_model(traj, model, robots_dirs)
    robot = rk.Robot(model_file)
    if robot.name != traj.robot_name:
        raise ValueError(f"{traj_path}: robot.name: '{traj.robot_name}', but {model_file} is robot '{robot.name}'")
    digest = rk.model_sha256(model_file)
    if digest != traj.model_sha256:
        msg = (f"{traj_path}: robot.model_sha256: {traj.model_sha256[:12]}... differs from {model_file} and its URDF "
               f"({digest[:12]}...): the plan is for an edited robot")
        if not allow_model_mismatch:
            raise ValueError(msg + " (--allow-model-mismatch draws it anyway)")
        log("warning: " + msg)
    if traj.nq != robot.nq or traj.nu != len(robot.actuated):
        raise ValueError(f"{traj_path}: robot.nq, robot.nu = {traj.nq}, {traj.nu}; {model_file} has "
                         f"{robot.nq}, {len(robot.actuated)}")
    for j, m in enumerate(traj.modes):
        for c in m.contacts:
            if c not in robot.contact_index:
                raise ValueError(f"{traj_path}: modes[{j}].contacts: '{c}' is not a contact of {model_file}")
    traj = ti.load(traj_path, lambda contacts: robot.contact_rows(contacts)[1])
    if terrain is None:
        terrain = infer_terrain(traj, robot)
        if terrain:
            log(f"terrain inferred from the active contacts: {terrain.describe()} (set it with --terrain)")
    os.makedirs(out_dir, exist_ok=True)
    base = os.path.join(out_dir, stem(traj_path))
    written = [base + ".keyframes.png", base + ".timeseries.png"]
    plot_keyframes(traj, robot, terrain, key_frame_times(traj, frames), written[0], pdf)
    plot_timeseries(traj, robot, written[1], pdf)
    if pdf:
        written += [os.path.splitext(p)[0] + ".pdf" for p in written[:2]]
    if gif:
        written.append(base + ".gif")
        write_gif(traj, robot, terrain, written[-1], gif_frames, fps)
    return written


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("trajectory", help="a trajectory file (<name>.trajectory.json)")
    ap.add_argument("out_dir", help="directory for the figures (created if missing)")
    ap.add_argument("--model", help="the robot's model file (default: robots/<robot.name>/model.yaml)")
    ap.add_argument("--robots", action="append", help="directory holding <robot>/model.yaml (repeatable)")
    ap.add_argument("--terrain", help="flat[:z0] or step:X:HEIGHT[:z0] (default: inferred from the contacts)")
    ap.add_argument("--frames", type=int, default=0, help="key frames, evenly spaced (default: each mode's start, "
                                                          "middle, and the end)")
    ap.add_argument("--gif-frames", type=int, default=60, help="at most this many GIF frames (default 60)")
    ap.add_argument("--fps", type=float, default=20, help="GIF frames per second of motion (default 20)")
    ap.add_argument("--no-gif", action="store_true")
    ap.add_argument("--no-pdf", action="store_true")
    ap.add_argument("--allow-model-mismatch", action="store_true",
                    help="draw a plan whose robot.model_sha256 differs from the model files (warns)")
    args = ap.parse_args(argv)
    try:
        if args.gif_frames < 2 or args.fps <= 0:
            raise ValueError("--gif-frames must be >= 2 and --fps > 0")
        terrain = Terrain.parse(args.terrain) if args.terrain else None
        written = make_figures(args.trajectory, args.out_dir, args.model, args.robots, terrain, args.frames,
                               not args.no_gif, args.gif_frames, args.fps, not args.no_pdf,
                               args.allow_model_mismatch)
    except (OSError, ValueError) as e:
        print(f"plot_trajectory.py: error: {e}", file=sys.stderr)
        return 1
    for p in written:
        print(f"wrote {p}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
