#!/usr/bin/python3
"""Tracking figure of the tracking experiment (paper Fig. 5): body pitch and
joint angles along the gait, nominal dashed and executed solid, one panel per
tracked coordinate, for one controller.

Reads executed.csv written by `dircon run experiments/<...>_track.yaml`
(src/experiment/tracking_experiment.cpp declares its columns; this script
only plots them: controller, t, step, coordinate, q, q_nominal). Planned
impacts (impacts.csv beside it, if present) are marked by vertical lines.

usage: /usr/bin/python3 plot_tracking.py results/<name>/executed.csv out.png
           [--controller qp] [--no-pdf]
"""
import argparse
import csv
import os
import sys
from collections import OrderedDict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from figure_io import report_written, save_figure  # noqa: E402

COLUMNS = ["controller", "t", "coordinate", "q", "q_nominal"]


def read_rows(path, controller):
    """{coordinate: (t[], q[], q_nominal[])} of one controller (ValueError naming the file if unusable)."""
    series = OrderedDict()
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            raise ValueError(f"{path}: missing column(s) {', '.join(missing)}")
        for row in reader:
            if row["controller"] != controller:
                continue
            t, q, qn = series.setdefault(row["coordinate"], ([], [], []))
            t.append(float(row["t"]))
            q.append(float(row["q"]))
            qn.append(float(row["q_nominal"]))
    if not series:
        raise ValueError(f"{path}: no rows of controller '{controller}'")
    return series


def planned_impacts(csv_path, controller):
    path = os.path.join(os.path.dirname(csv_path), "impacts.csv")
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return [float(r["t_planned"]) for r in csv.DictReader(f) if r["controller"] == controller]


def plot(series, impacts, title):
    n = len(series)
    cols = 2
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(10, 2.0 * rows), sharex=True, squeeze=False)
    for ax, (name, (t, q, qn)) in zip(axes.flat, series.items()):
        ax.plot(t, qn, "--", color="0.4", lw=1.2, label="nominal")
        ax.plot(t, q, "-", color="C0", lw=1.2, label="executed")
        for ti in impacts:
            ax.axvline(ti, color="C3", lw=0.6, alpha=0.6)
        ax.set_ylabel(f"{name} [rad]", fontsize=8)
        ax.tick_params(labelsize=7)
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    axes.flat[0].legend(fontsize=7, loc="best")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    return fig


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("csv")
    ap.add_argument("out_png")
    ap.add_argument("--controller", default="qp")
    ap.add_argument("--no-pdf", action="store_true")
    a = ap.parse_args(argv)
    try:
        series = read_rows(a.csv, a.controller)
    except (OSError, ValueError) as e:
        print(f"plot_tracking.py: {e}", file=sys.stderr)
        return 2
    impacts = planned_impacts(a.csv, a.controller)
    fig = plot(series, impacts, f"{a.controller}: executed (solid) vs nominal (dashed); red: planned impacts")
    save_figure(fig, a.out_png, pdf=not a.no_pdf)
    report_written("plot_tracking.py", a.out_png, not a.no_pdf, 0)
    return 0


if __name__ == "__main__":
    sys.exit(main())
