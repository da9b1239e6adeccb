"""CTest python_plot_trajectory: paper_figures/plot_trajectory.py on trajectory files.

The figures plot what the C++ computed (`dircon kinematics`, the binary given
as the third argument); nothing here evaluates a model.

1. The figure inputs against the C++ output and the plan: for the stored
   DIRCON box landing plan (written by the C++, results/convergence_order/),
   the export names the file's robot and model hash, its samples at the knots
   hold the file's own stored states (the C++ sampled the plan's
   interpolation, not a re-implementation), the foot is on the ground
   (< 1e-6 m) at every stance knot, and its terrain, which the old file does
   not store, is the documented fallback; the key-frame figure's lines are the
   export's points.
2. Figures of the stored plans of planar_biped (walk), planar_climber (0.3 m
   step, the terrain from the config its provenance names, read by the C++)
   and biped3d (side and front views), and of the box landing: key frames,
   time series (PNG, PDF) and GIF exist, are real images and not trivially
   small; the GIF has the requested frames.
3. The terrain stored in a trajectory file reaches the figure (a copy of the
   box landing file with a step added).
4. The results driver paper_figures/make_figures.py on a results tree: the
   trajectory figures land in <tier>/figures/ and the climb's step comes
   from its provenance's config.
5. Bad input: a missing file, a truncated file, an edited robot (model hash),
   an unknown contact, --samples beyond the budget, an export of another plan
   and a missing dircon binary each exit 1 with a message naming the file and
   the key or argument.

Exits 77 (CTest SKIP_RETURN_CODE) if /usr/bin/python3 lacks matplotlib or python3-pil.
"""
import contextlib
import io
import json
import os
import shutil
import sys

SKIP = 77


def check(ok, what):
    """Explicit check (not assert, which python -O removes)."""
    if not ok:
        raise SystemExit("FAIL: " + what)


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


def check_box_landing(pk, pt, box_file, dircon, work):
    """1. The export of the stored box landing plan against the plan itself."""
    kin = pk.compute(box_file, dircon, log=lambda s: None)
    with open(box_file) as f:
        doc = json.load(f)
    check(kin.robot_name == doc["robot"]["name"] == "box_with_leg", f"robot {kin.robot_name}")
    check(kin.robot["model_sha256"] == doc["robot"]["model_sha256"], "model hash differs from the file's")
    nq = doc["robot"]["nq"]
    for j, mode in enumerate(doc["modes"]):
        ids = kin.samples_of(j)
        for t, x in zip(mode["state"]["times"], mode["state"]["values"]):
            i = min(ids, key=lambda i: abs(kin.t[i] - t))
            check(kin.t[i] == t, f"mode {j}: state breakpoint t = {t} is not a sample")
            err = max(abs(a - b) for a, b in zip(kin.q[i], x[:nq]))
            check(err < 1e-12, f"mode {j} t = {t}: sampled q differs from the file's by {err}")
    foot = kin.contact_points[kin.contacts.index("foot")]
    stance = [i for i in kin.samples_of(1) if kin.knot[i]]
    check(len(stance) == len(doc["modes"][1]["knot_times"]), "stance knots not marked")
    worst = max(abs(kin.p_W[i][foot][2]) for i in stance)
    check(worst < 1e-6, f"box landing: the foot is {worst} m off the ground at a stance knot")
    check(kin.terrain["kind"] == "flat" and kin.terrain["z0"] == 0.0, f"terrain {kin.terrain}")
    check("stores no terrain" in kin.terrain["source"], f"terrain source {kin.terrain['source']}")
    # The drawn lines are the export's points.
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    i = stance[-1]
    stick = pt.Stick(ax, kin, 0, 2, i)
    for a, b, line in stick.lines:
        xs, zs = line.get_data()
        check(list(xs) == [kin.p_W[i][a][0], kin.p_W[i][b][0]] and list(zs) == [kin.p_W[i][a][2], kin.p_W[i][b][2]],
              f"segment {kin.points[a]}-{kin.points[b]} is not drawn through the export's points")
    plt.close(fig)
    return doc


def check_stored_figures(pt, source_dir, dircon, work):
    """2. Figures of the stored C++ plans."""
    cases = [("planar_biped_walk", ["--fps", "10"], 6), ("planar_climb", ["--no-gif", "--no-pdf"], None),
             ("biped3d_walk", ["--frames", "4", "--fps", "10", "--no-pdf"], 4),
             ("convergence_order", ["--no-gif", "--no-pdf"], None)]
    for name, extra, frames in cases:
        d = os.path.join(source_dir, "results", name)
        path = os.path.join(d, sorted(f for f in os.listdir(d) if f.endswith(".trajectory.json"))[0])
        out = os.path.join(work, "fig_" + name)
        rc, text = run(pt, [path, out, "--dircon", dircon, "--gif-frames", str(frames or 2)] + extra)
        print(text)
        check(rc == 0, f"{name}: exit {rc}: {text}")
        stem = pt.stem(path)
        files = [os.path.join(out, stem + s) for s in (".keyframes.png", ".timeseries.png")]
        if "--no-pdf" not in extra:
            files += [f[:-4] + ".pdf" for f in files]
        if "--no-gif" not in extra:
            files.append(os.path.join(out, stem + ".gif"))
        check_outputs(files, frames)
        if name == "planar_climb":
            check("step (x >= 0.35" in text and "provenance.json" in text, f"climb terrain: {text}")


def check_climb_keyframes(pk, source_dir, dircon, work):
    """2b. The climb's Fig. 6 key frames (plot_climb_keyframes.py): one panel per
    contact event, in time order from the start to the end; a walk is refused."""
    import plot_climb_keyframes as ck
    climb = os.path.join(source_dir, "results", "planar_climb", "dircon.best.trajectory.json")
    kin = pk.compute(climb, dircon, log=lambda s: None)
    events = ck.event_samples(kin)
    times = [kin.t[i] for _, i in events]
    check(len(events) == 8 and times == sorted(times), f"climb events out of order: {times}")
    check(times[0] == kin.start_time and times[-1] == kin.end_time, f"climb events span: {times}")
    check([kin.modes[kin.mode[i]]["name"] for _, i in events][1] == "reach", "the hand's touchdown frame")
    out = os.path.join(work, "climb_keyframes.png")
    check(ck.main([climb, out, "--dircon", dircon, "--no-pdf"]) == 0 and os.path.getsize(out) > 0, "climb key frames")
    walk_dir = os.path.join(source_dir, "results", "planar_biped_walk")
    walk = os.path.join(walk_dir, sorted(f for f in os.listdir(walk_dir) if f.endswith(".trajectory.json"))[0])
    check(ck.main([walk, os.path.join(work, "walk_keyframes.png"), "--dircon", dircon]) == 1, "a walk is not a climb")


def main(source_dir, work, dircon):
    try:
        import matplotlib  # noqa: F401
        import PIL  # noqa: F401
    except ImportError as e:
        print(f"SKIP: /usr/bin/python3 lacks {e.name} (python3-matplotlib, python3-pil)")
        return SKIP
    sys.path.insert(0, os.path.join(source_dir, "paper_figures"))
    import make_figures
    import plan_kinematics as pk
    import plot_trajectory as pt
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    box_file = os.path.join(source_dir, "results", "convergence_order", "box_landing.dircon.N8.trajectory.json")
    box = check_box_landing(pk, pt, box_file, dircon, work)
    check_stored_figures(pt, source_dir, dircon, work)
    check_climb_keyframes(pk, source_dir, dircon, work)

    # 3. A stored terrain reaches the figure.
    stepped = dict(box, terrain={"kind": "step", "z0": 0.0, "step_x": 0.4, "step_height": 0.1})
    step_file = os.path.join(work, "stepped.trajectory.json")
    with open(step_file, "w") as f:
        json.dump(stepped, f)
    kin = pk.compute(step_file, dircon, log=lambda s: None)
    check(kin.terrain["kind"] == "step" and kin.terrain["step_x"] == 0.4 and kin.terrain["step_height"] == 0.1,
          f"stored terrain: {kin.terrain}")
    check(kin.terrain["source"].startswith("stored in"), kin.terrain["source"])
    check(len(kin.terrain["boxes"]) == 1 and kin.terrain["boxes"][0]["min"][0] == 0.4, "the step's box")

    # 4. The results driver on a results tree (the climb's provenance gives its step).
    tier_dir = os.path.join(work, "results", "planar_climb")
    os.makedirs(tier_dir)
    for f in ("dircon.best.trajectory.json", "provenance.json"):
        shutil.copy(os.path.join(source_dir, "results", "planar_climb", f), tier_dir)
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(buf):
        rc = make_figures.main([os.path.join(work, "results"), "--no-gif", "--no-pdf", "--dircon", dircon])
    text = buf.getvalue()
    print(text)
    check(rc == 0 and "0 failure(s)" in text, f"make_figures.py: exit {rc}")
    check("step (x >= 0.35" in text, "make_figures.py: the climb's step from its provenance's config")
    check_outputs([os.path.join(tier_dir, "figures", "dircon.best" + s) for s in (".keyframes.png", ".timeseries.png")])

    # 5. Bad input: exit 1 and a message naming the file and the key or argument.
    bad = os.path.join(work, "bad.trajectory.json")

    def refused(doc_text, args, *expected):
        if doc_text is not None:
            with open(bad, "w") as f:
                f.write(doc_text)
        rc, text = run(pt, [bad, os.path.join(work, "fig_bad"), "--no-gif", "--dircon", dircon] + args)
        check(rc == 1 and all(e in text for e in expected), f"expected a refusal naming {expected}: {text}")

    rc, text = run(pt, [os.path.join(work, "missing.trajectory.json"), os.path.join(work, "fig_bad"), "--dircon",
                        dircon])
    check(rc == 1 and "missing.trajectory.json" in text, text)
    good = json.dumps(box)
    refused(good[: len(good) // 2], [], bad, "malformed JSON")
    wrong = json.loads(good)
    wrong["robot"]["model_sha256"] = "0" * 64
    refused(json.dumps(wrong), [], bad, "robot.model_sha256")
    wrong = json.loads(good)
    wrong["modes"][1]["contacts"][0] = "left_hand"
    refused(json.dumps(wrong), [], bad, "modes[1].contacts", "left_hand")
    refused(good, ["--samples", "1"], "--samples", "[2, 2000]")
    rc, text = run(pt, [bad, os.path.join(work, "fig_bad"), "--dircon", os.path.join(work, "no_such_dircon")])
    check(rc == 1 and "--dircon" in text and "no_such_dircon" in text, text)
    # An export of another plan (another robot) is refused by the script.
    other = os.path.join(work, "other.json")
    pk.run_dircon(dircon, os.path.join(source_dir, "results", "planar_climb", "dircon.best.trajectory.json"), other)
    try:
        pk.load(other, box_file)
        check(False, "an export of another plan was accepted")
    except ValueError as e:
        check("robot.name" in str(e) and other in str(e), str(e))
    print("OK")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit("usage: test_plot_trajectory.py <source dir> <work dir> <dircon binary>")
    sys.exit(main(sys.argv[1], sys.argv[2], sys.argv[3]))
