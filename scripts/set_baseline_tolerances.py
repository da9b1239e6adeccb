#!/usr/bin/env python3
"""Applies the project's tolerance policy to a baseline file made by
`dircon baseline`, by metric-name suffix (run it after creating a baseline;
re-creating one with `dircon baseline` keeps the tolerances already there):

  *.order, *_order, *_impact   fitted log-log slopes  abs 0.05
  *_stderr               their standard errors         abs 0.02
  *.solved_runs, *fit_points    counts                 exact
  *refinement*           reference accuracy            abs 1e-7 around 0 (i.e. must stay below 1e-7)
  *.error_floor*         fit floor from that accuracy  abs 1e-8 around 0 (must stay below 1e-8)
  *.check.knot_residual_max        post-solve manifold check: must stay below 1e-8
  *.check.colloc_residual_over_bound_max   must stay below 1 (the check's own bound)
  *.check.gamma_velocity_ratio_max         must stay below 0.1 (the check's gamma_tol)
  anything else          errors, coefficients          rel 2 %

trajectory_optimization baselines ("experiment" of the file), per method m:
  m.successes, m.success_rate, m.best.seed_index   exact
  m.iterations.*         loose: rel 50 % (not a regression target)
  m.cpu_seconds.*        loose: lower_is_better, rel 1000 % (machine load)
  m.cost.*, m.best.cost, m.best.duration            rel 1e-4
  m.best.cot             rel 1e-3
  m.best.distance, m.best.average_speed             abs 1e-6 + rel 1e-3
  m.best.max_violation   must stay below 1e-6 (the success bound)
  m.open_loop.*          lower_is_better, abs 1e-8 + rel 10 %

usage: set_baseline_tolerances.py results/baselines/<name>.json
"""
import json
import sys


def policy(name):
    if name.endswith("_stderr"):
        return {"abs_tol": 0.02, "rel_tol": 0.0}
    if name.endswith(".order") or name.endswith("_order") or name.endswith("_impact"):
        return {"abs_tol": 0.05, "rel_tol": 0.0}
    if name.endswith(".solved_runs") or name.endswith("fit_points"):
        return {"abs_tol": 0.0, "rel_tol": 0.0}
    if "refinement" in name:
        return {"abs_tol": 1e-7, "rel_tol": 0.0, "value": 0.0}
    if ".error_floor" in name:
        return {"abs_tol": 1e-8, "rel_tol": 0.0, "value": 0.0}
    if name.endswith(".check.knot_residual_max"):
        return {"abs_tol": 1e-8, "rel_tol": 0.0, "value": 0.0}
    if name.endswith(".check.colloc_residual_over_bound_max"):
        return {"abs_tol": 1.0, "rel_tol": 0.0, "value": 0.0}
    if name.endswith(".check.gamma_velocity_ratio_max"):
        return {"abs_tol": 0.1, "rel_tol": 0.0, "value": 0.0}
    return {"abs_tol": 1e-12, "rel_tol": 0.02}


def trajectory_policy(name):
    if name.endswith((".successes", ".success_rate", ".best.seed_index")):
        return {"abs_tol": 0.0, "rel_tol": 0.0}
    if ".iterations." in name:
        return {"abs_tol": 0.0, "rel_tol": 0.5}
    if ".cpu_seconds." in name:
        return {"abs_tol": 0.0, "rel_tol": 10.0, "direction": "lower_is_better"}
    if ".cost." in name or name.endswith((".best.cost", ".best.duration")):
        return {"abs_tol": 0.0, "rel_tol": 1e-4}
    if name.endswith(".best.cot"):
        return {"abs_tol": 0.0, "rel_tol": 1e-3}
    if name.endswith((".best.distance", ".best.average_speed")):
        return {"abs_tol": 1e-6, "rel_tol": 1e-3}
    if name.endswith(".best.max_violation"):
        return {"abs_tol": 1e-6, "rel_tol": 0.0, "value": 0.0}
    if ".open_loop." in name:
        return {"abs_tol": 1e-8, "rel_tol": 0.1, "direction": "lower_is_better"}
    return {"abs_tol": 1e-12, "rel_tol": 0.02}


def main(path):
    with open(path) as f:
        baseline = json.load(f)
    rule = trajectory_policy if baseline.get("experiment") == "trajectory_optimization" else policy
    for name, metric in baseline["metrics"].items():
        metric.update(rule(name))
    with open(path, "w") as f:
        json.dump(baseline, f, indent=2)
        f.write("\n")
    print(f"{path}: tolerances set on {len(baseline['metrics'])} metrics")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
