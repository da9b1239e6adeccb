"""CTest python_plot_trajectory: paper_figures/plot_trajectory.py on trajectory files.

1. Forward kinematics (paper_figures/robot_kinematics.py) against facts of
   the C++ models: the coordinate order of robots/README.md, every foot
   contact at z = 0 at the bipeds' home pose, every link pose at seeded
   random configurations against robots/generate_robots.py's own forward
   kinematics (to 1e-12), and the stored DIRCON box
   landing plan (written by the C++, results/convergence_order/) keeping its
   foot on the ground (< 1e-6 m) at every stance knot.
2. Figures of hand-made trajectories in the documented format
   (src/trajectory/README.md) for planar_biped (three modes, an impulse),
   biped3d (side and front views) and planar_climber on a 0.3 m step, and of
   the stored box landing file: the key frames, time series (PNG, PDF) and
   GIF exist, are real images and are not trivially small; the GIF has the
   requested frames.
3. The results driver paper_figures/make_figures.py on a results tree: the
   trajectory figures land in <tier>/figures/, and the terrain comes from the
   run's config (provenance.json) by example name.
4. Bad input: a missing file, a truncated file, a state of the wrong size, an
   unknown contact and an edited robot (model hash) each exit 1 with a
   message naming the file and the key.

Exits 77 (CTest SKIP_RETURN_CODE) if /usr/bin/python3 lacks matplotlib,
python3-pil or python3-yaml.
"""
import contextlib
import io
import json
import math
import os
import subprocess
import sys

SKIP = 77


def check(ok, what):
    """Explicit check (not assert, which python -O removes)."""
    if not ok:
        raise SystemExit("FAIL: " + what)


def motion(robot, t, amplitude):
    """A smooth made-up motion about the home pose: q(t), v(t), v'(t)."""
    q, v, a = [], [], []
    for i, name in enumerate(robot.coordinates):
        w = 2 * math.pi * (1 + 0.3 * i)
        amp = 0.0 if name in ("base_z", "base_y") else amplitude * (0.5 if name.startswith("base") else 1.0)
        drift = 0.4 if name == "base_x" else 0.0  # walks forward at 0.4 m/s
        q.append(robot.home[i] + drift * t + amp * math.sin(w * t))
        v.append(drift + amp * w * math.cos(w * t))
        a.append(-amp * w * w * math.sin(w * t))
    return q, v, a


def make_trajectory(rk, robot, model_file, modes, amplitude=0.1, knots=5):
    """A trajectory document: modes = [(name, contacts, t0, t1, with_impulse)]."""
    out = []
    for name, contacts, t0, t1, with_impulse in modes:
        knot_times = [t0 + (t1 - t0) * k / (knots - 1) for k in range(knots)]
        state_times = sorted(set(knot_times + [(a + b) / 2 for a, b in zip(knot_times, knot_times[1:])]))
        values, slopes = [], []
        for t in state_times:
            q, v, a = motion(robot, t, amplitude)
            values.append(q + v)
            slopes.append(v + a)
        _, d = robot.contact_rows(contacts)
        weight = 9.81 * 100.0 / max(len(contacts), 1)
        force = [([0.1 * weight, weight] if robot.planar else [0.1 * weight, 0.05 * weight, weight]) * len(contacts)
                 for _ in state_times]
        out.append({
            "name": name, "contacts": contacts, "start_time": t0, "end_time": t1, "knot_times": knot_times,
            "state": {"times": state_times, "values": values, "slopes": slopes},
            "input": {"times": knot_times,
                      "values": [[10 * math.sin(3 * t + k) for k in range(len(robot.actuated))] for t in knot_times]},
            "force": {"times": state_times, "values": force},
            "impulse": [0.5 * (r + 1) for r in range(d)] if with_impulse else [],
        })
    return {"format": "dircon_trajectory", "version": 1,
            "robot": {"name": robot.name, "model_sha256": rk.model_sha256(model_file), "nq": robot.nq,
                      "nu": len(robot.actuated)},
            "modes": out}


def run(pt, args):
    """plot_trajectory.main in-process; returns (exit code, stdout + stderr)."""
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(buf):
        rc = pt.main(args)
    return rc, buf.getvalue()


def check_outputs(paths, gif_frames=None):
    from PIL import Image
    for p in paths:
        check(os.path.isfile(p), f"{p} not written")
        with open(p, "rb") as f:
            head = f.read(8)
        size = os.path.getsize(p)
        kind = os.path.splitext(p)[1]
        magic = {".png": b"\x89PNG\r\n\x1a\n", ".pdf": b"%PDF-", ".gif": b"GIF8"}[kind]
        check(head.startswith(magic), f"{p} is not a {kind} file")
        check(size > 5000, f"{p} suspiciously small ({size} bytes)")
        if kind == ".gif" and gif_frames:
            n = Image.open(p).n_frames
            check(n == gif_frames, f"{p}: {n} frames, expected {gif_frames}")


def main(source_dir, work):
    try:
        import matplotlib  # noqa: F401
        import PIL  # noqa: F401
        import yaml  # noqa: F401
    except ImportError as e:
        print(f"SKIP: /usr/bin/python3 lacks {e.name} (python3-matplotlib, python3-pil, python3-yaml)")
        return SKIP
    sys.path.insert(0, os.path.join(source_dir, "paper_figures"))
    import plot_trajectory as pt
    import robot_kinematics as rk
    import trajectory_io as ti
    robots = os.path.join(source_dir, "robots")
    os.makedirs(work, exist_ok=True)

    # 1. Forward kinematics against the C++ models' documented facts.
    biped = rk.Robot(os.path.join(robots, "planar_biped", "model.yaml"))
    check(biped.coordinates == ["base_x", "base_z", "base_pitch", "back", "left_hip", "left_knee", "left_ankle",
                                "right_hip", "right_knee", "right_ankle"], f"planar_biped order {biped.coordinates}")
    climber = rk.Robot(os.path.join(robots, "planar_climber", "model.yaml"))
    check(climber.coordinates[-2:] == ["shoulder", "elbow"], f"planar_climber order {climber.coordinates}")
    b3d = rk.Robot(os.path.join(robots, "biped3d", "model.yaml"))
    check(b3d.coordinates[6:12] == ["left_hip_yaw", "left_hip_roll", "left_hip_pitch", "left_knee",
                                    "left_ankle_pitch", "left_ankle_roll"], f"biped3d order {b3d.coordinates}")
    for r in (biped, climber, b3d):
        for name, p in r.contact_positions(r.home).items():
            if name != "hand":
                check(abs(p[2]) < 1e-9, f"{r.name}: {name} at home is at z = {p[2]}, expected 0")
    # Every link pose at random configurations against the robot generator's own
    # forward kinematics (robots/generate_robots.py, built from its tables, not
    # from the URDF: the base conventions, joint origins, axes and order).
    import random
    import generate_robots
    seed = 6
    print(f"random configurations: seed {seed}")
    rng = random.Random(seed)
    for name in ("planar_biped", "planar_climber", "biped3d", "box_with_leg"):
        r = rk.Robot(os.path.join(robots, name, "model.yaml"))
        generated = getattr(generate_robots, name)()
        for _ in range(5):
            q = [rng.uniform(-1.0, 1.0) for _ in range(r.nq)]
            ours, theirs = r.link_poses(q), generate_robots.forward_kinematics(generated, dict(zip(r.coordinates, q)))
            check(set(ours) == set(theirs), f"{name}: links {sorted(ours)} vs the generator's {sorted(theirs)}")
            for link, (R, p) in theirs.items():
                err = max([abs(a - b) for a, b in zip(p, ours[link][1])] +
                          [abs(R[i][j] - ours[link][0][i][j]) for i in range(3) for j in range(3)])
                check(err < 1e-12, f"{name}: link {link} pose differs from the generator's by {err} at q = {q}")
    box_file = os.path.join(source_dir, "results", "convergence_order", "box_landing.dircon.N8.trajectory.json")
    box = rk.Robot(os.path.join(robots, "box_with_leg", "model.yaml"))
    plan = ti.load(box_file, lambda c: box.contact_rows(c)[1])
    stance = plan.modes[1]
    check(stance.contacts == ["foot"], f"box landing stance contacts {stance.contacts}")
    worst = max(abs(box.contact_positions(stance.state(t)[:box.nq])["foot"][2]) for t in stance.knot_times)
    check(worst < 1e-6, f"box landing: the foot is {worst} m off the ground at a stance knot (python FK vs C++ plan)")

    # 2. Figures.
    cases = []
    biped_doc = make_trajectory(rk, biped, biped.model_file, [
        ("double_support", ["left_toe", "left_heel", "right_toe", "right_heel"], 0.0, 0.1, False),
        ("left_single", ["left_toe", "left_heel"], 0.1, 0.4, False),
        ("double_support_2", ["left_toe", "left_heel", "right_toe", "right_heel"], 0.4, 0.5, True)])
    cases.append(("planar_biped_walk", biped_doc, ["--fps", "10"], 6))
    b3d_doc = make_trajectory(rk, b3d, b3d.model_file, [
        ("double", [c[0] for c in b3d.contacts], 0.0, 0.2, False),
        ("left", [c[0] for c in b3d.contacts[:4]], 0.2, 0.5, False)], amplitude=0.05)
    cases.append(("biped3d_walk", b3d_doc, ["--frames", "4", "--fps", "10", "--no-pdf"], 6))
    climb_doc = make_trajectory(rk, climber, climber.model_file, [
        ("feet", ["left_toe", "left_heel", "right_toe", "right_heel"], 0.0, 0.3, False),
        ("hand_and_feet", ["left_toe", "left_heel", "right_toe", "right_heel", "hand"], 0.3, 0.6, True)])
    cases.append(("planar_climb", climb_doc, ["--terrain", "step:0.4:0.3", "--no-gif", "--no-pdf"], None))
    for name, doc, extra, frames in cases:
        path = os.path.join(work, name + ".trajectory.json")
        with open(path, "w") as f:
            json.dump(doc, f)
        out = os.path.join(work, "fig_" + name)
        rc, text = run(pt, [path, out, "--gif-frames", str(frames or 2)] + extra)
        print(text)
        check(rc == 0, f"{name}: exit {rc}: {text}")
        files = [os.path.join(out, name + s) for s in (".keyframes.png", ".timeseries.png")]
        if "--no-pdf" not in extra:
            files += [f[:-4] + ".pdf" for f in files]
        if "--no-gif" not in extra:
            files.append(os.path.join(out, name + ".gif"))
        check_outputs(files, frames)
        check(("--terrain" in extra) or "terrain inferred" in text, f"{name}: the inferred terrain is not reported")
    # The stored C++-written plan, through the command line.
    out = os.path.join(work, "fig_box")
    r = subprocess.run([sys.executable, os.path.join(source_dir, "paper_figures", "plot_trajectory.py"), box_file,
                        out, "--no-gif", "--no-pdf"], capture_output=True, text=True)
    print(r.stdout, r.stderr)
    check(r.returncode == 0, f"box landing: exit {r.returncode}: {r.stderr}")
    check_outputs([os.path.join(out, "box_landing.dircon.N8" + s) for s in (".keyframes.png", ".timeseries.png")])

    # 3. The results driver (paper_figures/make_figures.py) on a results tree:
    # a tier directory with a provenance.json whose config gives the climb's
    # step, and the climb's trajectory file.
    import make_figures
    tier_dir = os.path.join(work, "results", "planar_climb", "quick")
    os.makedirs(tier_dir, exist_ok=True)
    with open(os.path.join(tier_dir, "planar_climb.seed0.trajectory.json"), "w") as f:
        json.dump(climb_doc, f)
    config = ("experiment: trajectory_optimization\nparams:\n  examples:\n"
              "    - {name: planar_climb, terrain: {kind: step, step_x: 0.45, step_height: 0.3}}\n"
              "    - {name: planar_biped_walk, terrain: {kind: flat}}\n"
              "tiers:\n  quick: {}\n  full: {}\n")
    with open(os.path.join(tier_dir, "provenance.json"), "w") as f:
        json.dump({"tier": "quick", "config_text": config}, f)
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(buf):
        rc = make_figures.main([os.path.join(work, "results"), "--no-gif", "--no-pdf"])
    text = buf.getvalue()
    print(text)
    check(rc == 0 and "0 failure(s)" in text, f"make_figures.py: exit {rc}")
    check("terrain inferred" not in text, "make_figures.py must take the climb's terrain from the config")
    check_outputs([os.path.join(tier_dir, "figures", "planar_climb.seed0" + s)
                   for s in (".keyframes.png", ".timeseries.png")])
    terrains = make_figures.find_terrains(make_figures.merged_config(os.path.join(tier_dir, "provenance.json")))
    t = make_figures.terrain_for("planar_climb.seed0", terrains)
    check(t is not None and t.kind == "step" and t.step_x == 0.45 and t.step_height == 0.3,
          f"climb terrain from the config: {t and t.describe()}")
    t = make_figures.terrain_for("planar_biped_walk.seed1", terrains)
    check(t is not None and t.kind == "flat", f"walk terrain from the config: {t and t.describe()}")

    # 4. Bad input: exit 1 and a message naming the file and the key.
    bad = os.path.join(work, "bad.trajectory.json")

    def refused(doc_text, *expected):
        with open(bad, "w") as f:
            f.write(doc_text)
        rc, text = run(pt, [bad, os.path.join(work, "fig_bad"), "--no-gif"])
        check(rc == 1 and all(e in text for e in (bad,) + expected), f"expected a refusal naming {expected}: {text}")

    rc, text = run(pt, [os.path.join(work, "missing.trajectory.json"), os.path.join(work, "fig_bad")])
    check(rc == 1 and "missing.trajectory.json" in text and "cannot read" in text, text)
    good = json.dumps(biped_doc)
    refused(good[: len(good) // 2], "not a valid JSON")
    wrong = json.loads(good)
    wrong["modes"][0]["state"]["values"][1].pop()
    refused(json.dumps(wrong), "modes[0].state.values[1]", "expected 2 nq = 20")
    wrong = json.loads(good)
    wrong["modes"][1]["contacts"][0] = "left_hand"
    refused(json.dumps(wrong), "modes[1].contacts", "left_hand")
    wrong = json.loads(good)
    wrong["robot"]["model_sha256"] = "0" * 64
    refused(json.dumps(wrong), "robot.model_sha256", "edited robot")
    wrong = json.loads(good)
    del wrong["modes"][0]["knot_times"]
    refused(json.dumps(wrong), "modes[0]", "knot_times")
    print("OK")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: test_plot_trajectory.py <source dir> <work dir>")
    sys.exit(main(sys.argv[1], sys.argv[2]))
