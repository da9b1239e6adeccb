#!/usr/bin/python3
"""Error-vs-step-size figure of the convergence experiment across an impact.

Reads convergence_hybrid.csv (one hybrid forward prediction per system,
method and N: flight of T0, an impact at the known time T0, stance of T1;
src/experiment/convergence_hybrid.h), its schema convergence_hybrid.schema.json
and the metrics.json written beside it by `dircon run`, and draws per system
three log-log panels: the max state error over the knots before the impact
(flight, x- at T0 included) against h_flight, after it (stance, x+ at T0
included) against h_stance, and the impulse error against h_stance. One line
per method, labelled with the order the experiment fitted
(<system>.<method>.order_before_impact, order_after_impact, impulse_order ±
their standard errors, metrics.json; nothing is re-fitted here); the
reference's error floor (<system>.reference.error_floor_before/after) is
drawn dotted, and points below it, which the fit leaves out, are open.
Reference slopes h^1, h^3, h^4 as in plot_convergence.py. Rows whose status
is not "ok" are skipped and counted on stderr; a method with no solved run
is named in the panel.

usage: /usr/bin/python3 plot_convergence_hybrid.py results/<name>/convergence_hybrid.csv out.png
           [--metrics results/<name>/metrics.json] [--no-pdf]
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import NullFormatter  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from figure_io import report_written, save_figure  # noqa: E402
from plot_convergence import read_schema, read_table, reference_slopes  # noqa: E402

REQUIRED = ["system", "method", "h_flight", "h_stance", "status", "state_error_before", "state_error_after",
            "impulse_error"]
# (error column, h column, metric of the fitted order, metric of the error floor or None, title)
PANELS = [
    ("state_error_before", "h_flight", "order_before_impact", "error_floor_before",
     "before the impact (flight knots)"),
    ("state_error_after", "h_stance", "order_after_impact", "error_floor_after",
     "after the impact (stance knots)"),
    ("impulse_error", "h_stance", "impulse_order", None, "impulse Λ of the impact"),
]


def read_metrics(path):
    try:
        with open(path) as f:
            metrics = json.load(f)
    except (OSError, ValueError) as e:
        raise ValueError(f"{path}: cannot read the metrics ({e}); dircon run writes it beside the CSV") from None
    if not isinstance(metrics, dict):
        raise ValueError(f"{path}: expected a mapping of metric names to numbers")
    return metrics


def order_label(metrics, system, method, name):
    key = f"{system}.{method}.{name}"
    if key not in metrics:
        return f"{method} (order not fitted)"
    err = metrics.get(key + "_stderr")
    pts = metrics.get(key + "_fit_points")
    return (f"{method}: order {metrics[key]:.2f}" + (f" ± {err:.2g}" if err is not None else "")
            + (f" ({pts:.0f} pts)" if pts is not None else ""))


def plot(tables, metrics, out_png, pdf=True):
    systems = list(dict.fromkeys(s for t in tables for s in t))
    if not systems:
        raise ValueError("no successful rows to plot")
    fig, axes = plt.subplots(len(systems), len(PANELS), figsize=(4.2 * len(PANELS), 4.8 * len(systems)),
                             squeeze=False)
    palette = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    # Every method of the run, solved or not (metrics <system>.<method>.solved_runs), in table order.
    methods = list(dict.fromkeys([m for t in tables for s in t.values() for m in s] +
                                 [k.split(".")[1] for k in metrics if k.endswith(".solved_runs")]))
    colours = {m: palette[i % len(palette)] for i, m in enumerate(methods)}
    # Methods that coincide (Baumgarte HS = DIRCON in flight) stay visible: earlier ones wider, markers differ.
    widths = {m: 3.2 - 0.7 * min(i, 3) for i, m in enumerate(methods)}
    markers = {m: "osD^v<>"[i % 7] for i, m in enumerate(methods)}
    for r, system in enumerate(systems):
        for c, ((column, h_column, order, floor_key, title), table) in enumerate(zip(PANELS, tables)):
            ax = axes[r][c]
            floor = metrics.get(f"{system}.reference.{floor_key}") if floor_key else None
            all_points = []
            for method, points in table.get(system, {}).items():
                hs, es = [h for h, _ in points], [e for _, e in points]
                ax.loglog(hs, es, "-", color=colours[method], linewidth=widths[method], alpha=0.8,
                          label=order_label(metrics, system, method, order))
                fitted = [(h, e) for h, e in points if floor is None or e >= floor]
                below = [(h, e) for h, e in points if floor is not None and e < floor]
                ax.loglog([h for h, _ in fitted], [e for _, e in fitted], markers[method], markersize=4,
                          color=colours[method])
                ax.loglog([h for h, _ in below], [e for _, e in below], markers[method], markersize=4,
                          markerfacecolor="white", color=colours[method])
                all_points += points
            unsolved = [m for m in methods if m not in table.get(system, {})
                        and metrics.get(f"{system}.{m}.solved_runs", 0) == 0]
            if unsolved:
                ax.text(0.98, 0.02, "no solved run: " + ", ".join(unsolved), transform=ax.transAxes,
                        ha="right", va="bottom", fontsize=6, color="0.3")
            if all_points:
                reference_slopes(ax, all_points)
                if floor is not None:
                    hs = [h for h, _ in all_points]
                    ax.plot([min(hs), max(hs)], [floor, floor], ":", color="black", linewidth=1,
                            label=f"reference floor {floor:.1e}")
            ax.set_title(f"{system}: {title}", fontsize=9)
            ax.xaxis.set_minor_formatter(NullFormatter())
            ax.set_xlabel("knot spacing $h$ [s]")
            ax.grid(True, which="both", linewidth=0.3)
            ax.legend(fontsize=6, loc="upper center", bbox_to_anchor=(0.5, -0.18), ncol=2)
        axes[r][0].set_ylabel("max error over the knots")
    fig.tight_layout()
    save_figure(fig, out_png, pdf)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("csv", help="convergence_hybrid.csv from a results directory")
    ap.add_argument("out", help="output PNG path (a PDF is written next to it)")
    ap.add_argument("--metrics", help="metrics.json (default: beside the CSV)")
    ap.add_argument("--no-pdf", action="store_true", help="write only the PNG")
    args = ap.parse_args(argv)
    metrics_path = args.metrics or os.path.join(os.path.dirname(os.path.abspath(args.csv)), "metrics.json")
    try:
        columns = read_schema(args.csv, REQUIRED)
        metrics = read_metrics(metrics_path)
        tables, skipped = [], 0
        for column, h_column, _, _, _ in PANELS:
            table, n = read_table(args.csv, column, columns, h_column)
            tables.append(table)
            skipped = max(skipped, n)
        os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
        plot(tables, metrics, args.out, pdf=not args.no_pdf)
    except (OSError, ValueError) as e:
        print(f"plot_convergence_hybrid.py: error: {e}", file=sys.stderr)
        return 1
    report_written("plot_convergence_hybrid.py", args.out, not args.no_pdf, skipped)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
