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

The terrain of a trajectory (not stored in its file) comes from the run's
provenance.json: its config_text (the experiment file) is read with the
run's tier merged over params, and a key `terrain` anywhere in it is used,
either a string (flat[:z0], step:X:HEIGHT[:z0]) or a mapping {kind: flat |
step, z0, step_x, step_height}; if several differ, the one under a key that
the trajectory's name starts with. Otherwise plot_trajectory.py infers it
from the contacts (and says so).

usage: /usr/bin/python3 make_figures.py RESULTS [RESULTS ...] [--out DIR] [--no-gif] [--no-pdf]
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


def merged_config(provenance_path):
    """The run's experiment config with its tier merged over params, or None."""
    try:
        import yaml
        with open(provenance_path) as f:
            prov = json.load(f)
        config = yaml.safe_load(prov.get("config_text") or "") or {}
    except (OSError, ValueError, ImportError, yaml.YAMLError):
        return None
    if not isinstance(config, dict):
        return None

    def merge(a, b):
        if isinstance(a, dict) and isinstance(b, dict):
            out = dict(a)
            for k, v in b.items():
                out[k] = merge(a.get(k), v) if k in a else v
            return out
        return b

    tier = (config.get("tiers") or {}).get(prov.get("tier")) or {}
    out = {k: v for k, v in config.items() if k != "tiers"}
    out["params"] = merge(config.get("params") or {}, tier)  # a tier overrides params (experiments/README.md)
    return out


def terrain_spec(value):
    """A config's terrain entry as plot_trajectory.Terrain, or None if it is not one."""
    if isinstance(value, str):
        try:
            return plot_trajectory.Terrain.parse(value)
        except ValueError:
            return None
    if isinstance(value, dict) and value.get("kind") in ("flat", "step"):
        try:
            return plot_trajectory.Terrain(value["kind"], float(value.get("z0", 0.0)),
                                           float(value.get("step_x", value.get("x", 0.0))),
                                           float(value.get("step_height", value.get("height", 0.0))))
        except (TypeError, ValueError):
            return None
    return None


def find_terrains(node, path=()):
    """[(key path, Terrain)] of every `terrain` entry in a config."""
    found = []
    if isinstance(node, dict):
        for k, v in node.items():
            t = terrain_spec(v) if k == "terrain" else None
            if t is not None:
                found.append((path, t))
            found += find_terrains(v, path + (str(k),))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            # A list entry with a name (e.g. examples: [{name: planar_climb, terrain: ...}]) is keyed by it.
            name = v.get("name") if isinstance(v, dict) else None
            found += find_terrains(v, path + (str(name) if name else str(i),))
    return found


def terrain_for(trajectory_name, terrains):
    """The terrain under a key the trajectory's name starts with, else a global one
    (params.terrain or a top-level terrain), else None; None too if ambiguous."""
    named = {t.describe(): t for p, t in terrains
             if any(k and k not in ("params",) and not k.isdigit() and trajectory_name.startswith(k) for k in p)}
    if named:
        return next(iter(named.values())) if len(named) == 1 else None
    glob = {t.describe(): t for p, t in terrains if p in ((), ("params",))}
    return next(iter(glob.values())) if len(glob) == 1 else None


def figures_for(directory, out_dir, files, gif, pdf, log):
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
        config = merged_config(os.path.join(directory, "provenance.json")) or {}
        robot = config.get("params", {}).get("robot") if isinstance(config.get("params"), dict) else None
        paper = PAPER_COT.get(robot)
        extra = [] if paper is None else ["--paper-cot", str(paper[1])] + (
            [] if paper[0] is None else ["--paper-speed", str(paper[0])])
        attempt(table, lambda: cli(plot_speed_sweep, [table, os.path.join(out_dir, "cot_vs_speed.png")] + extra))
    trajectories = sorted(f for f in files if f.endswith(TRAJECTORY_SUFFIX))
    terrains = None
    for name in trajectories:
        if terrains is None:
            config = merged_config(os.path.join(directory, "provenance.json"))
            terrains = find_terrains(config) if config else []
        path = os.path.join(directory, name)
        stem = name[: -len(TRAJECTORY_SUFFIX)]

        def draw(path=path, stem=stem):
            for p in plot_trajectory.make_figures(path, os.path.join(out_dir, "figures"),
                                                  terrain=terrain_for(stem, terrains), gif=gif, pdf=pdf, log=log):
                log(f"wrote {p}")
        attempt(path, draw)
    return failures


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("results", nargs="+", help="results directories to search")
    ap.add_argument("--out", help="write the figures here (paths relative to each RESULTS kept)")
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
            failures += figures_for(directory, out_dir, set(files), not args.no_gif, not args.no_pdf, print)
    print(f"make_figures.py: {seen} results director{'y' if seen == 1 else 'ies'}, {len(failures)} failure(s)")
    for f in failures:
        print(f"  FAILED {f}", file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
