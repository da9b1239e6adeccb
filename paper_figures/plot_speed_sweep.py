#!/usr/bin/python3
"""Cost of transport, step length and cadence against the speed bound, from
a speed sweep's speed_sweep.csv (experiment/speed_sweep.h): one line per
method, the best plan at each speed; speeds without a successful plan are
left out (and counted on stderr). The paper's COT is drawn for reference:
a horizontal line if the paper gives no speed (planar biped, 0.139), a point
at its speed otherwise (biped3d, 0.382 at > 1 m/s).

usage: /usr/bin/python3 plot_speed_sweep.py speed_sweep.csv out.png
           [--paper-cot C] [--paper-speed V] [--no-pdf]
"""
import argparse
import csv
import math
import sys

from figure_io import plt, report_written, save_figure


def read_rows(path):
    """{method: [(speed, cot, step_length, cadence)]} of the rows with a plan; and how many had none."""
    series, skipped = {}, 0
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            try:
                values = tuple(float(row[k]) for k in ("speed_bound", "cot", "step_length", "cadence"))
            except (KeyError, ValueError):
                raise ValueError(f"{path}: not a speed_sweep table (columns speed_bound, cot, step_length, cadence)")
            if not all(math.isfinite(v) for v in values):
                skipped += 1
                continue
            series.setdefault(row["method"], []).append(values)
    return series, skipped


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("table")
    ap.add_argument("out_png")
    ap.add_argument("--paper-cot", type=float)
    ap.add_argument("--paper-speed", type=float)
    ap.add_argument("--no-pdf", action="store_true")
    args = ap.parse_args(argv)
    series, skipped = read_rows(args.table)
    if not series:
        print(f"plot_speed_sweep.py: {args.table}: no speed has a plan", file=sys.stderr)
        return 1
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.6))
    labels = ("cost of transport", "step length [m]", "cadence [steps/min]")
    for method, rows in sorted(series.items()):
        rows.sort()
        speeds = [r[0] for r in rows]
        for i, ax in enumerate(axes):
            ax.plot(speeds, [r[i + 1] for r in rows], "o-", label=method)
    if args.paper_cot is not None:
        if args.paper_speed is None:
            axes[0].axhline(args.paper_cot, ls="--", color="k", label=f"paper {args.paper_cot} (speed not given)")
        else:
            axes[0].plot([args.paper_speed], [args.paper_cot], "k*", ms=12,
                         label=f"paper {args.paper_cot} at {args.paper_speed} m/s")
    for ax, label in zip(axes, labels):
        ax.set_xlabel("speed bound [m/s]")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, args.out_png, pdf=not args.no_pdf)
    report_written("plot_speed_sweep.py", args.out_png, not args.no_pdf, skipped)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
