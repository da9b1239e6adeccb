#!/usr/bin/python3
"""Every figure of a results tree: the one place where experiment results
become figures (scripts/main.sh calls it on the quick tier it just ran).

Walks each RESULTS directory (a results root such as results/ or
build/results-quick/, one experiment's directory, or a tier below it) and
draws, for every directory found:

  convergence.csv         -> convergence.png, convergence_force.png, convergence_phi_colloc.png
                             (plot_convergence.py: max_state_error, force_error, phi_colloc)
  convergence_hybrid.csv  -> convergence_hybrid.png                   (plot_convergence_hybrid.py)
  <name>.trajectory.json  -> figures/<name>.{keyframes,timeseries}.png and <name>.gif
                                                                      (plot_trajectory.py)
  speed_sweep.csv         -> cot_vs_speed.png, with the paper's COT of the run's robot
                                                                      (plot_speed_sweep.py)

Figures go next to their inputs, or with --out DIR into DIR, keeping the
directories' paths relative to RESULTS (`make_figures.py
results/convergence_order --out paper_figures/out` redraws the stored
figures of paper_figures/out). PDFs are written beside the PNGs unless --no-pdf.
Directories named baselines or figures are not searched.

A trajectory's figures are drawn from what `dircon kinematics` computes
(plot_trajectory.py, plan_kinematics.py): the binary given with --dircon,
else $DIRCON, else build/src/experiment/dircon. Its terrain is the one stored
in the file or, for a file written before it was stored, the one of the
config its provenance.json names, read by the C++ config loader.

usage: /usr/bin/python3 make_figures.py RESULTS [RESULTS ...] [--out DIR] [--dircon BIN] [--no-gif] [--no-pdf]
Exit status 1 if any figure could not be made (each failure is listed).
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_convergence  # noqa: E402
import plot_convergence_hybrid  # noqa: E402
import plot_speed_sweep  # noqa: E402
import plot_trajectory  # noqa: E402

SKIP_DIRS = {"baselines", "figures"}
TRAJECTORY_SUFFIX = ".trajectory.json"
# The paper's nominal COT per robot (§IV): (speed or None if not given, COT).
PAPER_COT = {"planar_biped": (None, 0.139), "biped3d": (1.0, 0.382)}


def run_robot(provenance_path):
    """The one robot a run used (provenance.json's robots), or None."""
    try:
        with open(provenance_path) as f:
            robots = list(json.load(f).get("robots") or {})
    except (OSError, ValueError, AttributeError):
        return None
    return robots[0] if len(robots) == 1 else None


def figures_for(directory, out_dir, files, gif, pdf, log, dircon=None):
    """Draws the figures of one results directory; returns the list of failures."""
    failures = []

    def attempt(what, fn):
        try:
            fn()
        except (OSError, ValueError) as e:
            failures.append(f"{what}: {e}")
            log(f"make_figures.py: FAILED {what}: {e}")

    def cli(module, args):
        rc = module.main(args + ([] if pdf else ["--no-pdf"]))
        if rc != 0:
            raise ValueError(f"{module.__name__}.py exited {rc}")

    if "convergence.csv" in files:
        table = os.path.join(directory, "convergence.csv")
        for error, png in (("max_state_error", "convergence.png"), ("force_error", "convergence_force.png"),
                           ("phi_colloc", "convergence_phi_colloc.png")):
            attempt(f"{table} ({error})", lambda e=error, p=png: cli(
                plot_convergence, [table, os.path.join(out_dir, p), "--error", e]))
    if "convergence_hybrid.csv" in files:
        table = os.path.join(directory, "convergence_hybrid.csv")
        attempt(table, lambda: cli(plot_convergence_hybrid, [table, os.path.join(out_dir, "convergence_hybrid.png")]))
    if "speed_sweep.csv" in files:
        table = os.path.join(directory, "speed_sweep.csv")
        paper = PAPER_COT.get(run_robot(os.path.join(directory, "provenance.json")))
        extra = [] if paper is None else ["--paper-cot", str(paper[1])] + (
            [] if paper[0] is None else ["--paper-speed", str(paper[0])])
        attempt(table, lambda: cli(plot_speed_sweep, [table, os.path.join(out_dir, "cot_vs_speed.png")] + extra))
    for name in sorted(f for f in files if f.endswith(TRAJECTORY_SUFFIX)):
        path = os.path.join(directory, name)

        def draw(path=path):
            for p in plot_trajectory.make_figures(path, os.path.join(out_dir, "figures"), dircon=dircon, gif=gif,
                                                  pdf=pdf, log=log):
                log(f"wrote {p}")
        attempt(path, draw)
    return failures


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("results", nargs="+", help="results directories to search")
    ap.add_argument("--out", help="write the figures here (paths relative to each RESULTS kept)")
    ap.add_argument("--dircon", help="the dircon binary for the plans' kinematics (default: $DIRCON, else "
                                     "build/src/experiment/dircon)")
    ap.add_argument("--no-gif", action="store_true", help="no animated GIFs")
    ap.add_argument("--no-pdf", action="store_true", help="only PNGs")
    args = ap.parse_args(argv)
    failures, seen = [], 0
    for root in args.results:
        if not os.path.isdir(root):
            failures.append(f"{root}: not a directory")
            print(f"make_figures.py: error: {root}: not a directory", file=sys.stderr)
            continue
        for directory, dirs, files in os.walk(root):
            dirs[:] = sorted(d for d in dirs if d not in SKIP_DIRS)
            if not any(f in ("convergence.csv", "convergence_hybrid.csv", "speed_sweep.csv") or f.endswith(TRAJECTORY_SUFFIX)
                       for f in files):
                continue
            seen += 1
            out_dir = os.path.normpath(os.path.join(args.out, os.path.relpath(directory, root))) if args.out else directory
            os.makedirs(out_dir, exist_ok=True)
            failures += figures_for(directory, out_dir, set(files), not args.no_gif, not args.no_pdf, print,
                                    args.dircon)
    print(f"make_figures.py: {seen} results director{'y' if seen == 1 else 'ies'}, {len(failures)} failure(s)")
    for f in failures:
        print(f"  FAILED {f}", file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
