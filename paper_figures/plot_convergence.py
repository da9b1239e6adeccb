#!/usr/bin/python3
"""Error-vs-step-size figure of the convergence-order experiment.

Reads the table convergence.csv written by `dircon run experiments/<...>.yaml`
and its schema convergence.schema.json written beside it (the experiment
declares each column once, with its unit and meaning, in
src/experiment/convergence_order.cpp; nothing here repeats that list). It
needs the columns system, method, h and status, and draws, log-log, the chosen
error column (any other numeric column of the schema) against the knot
spacing h, labelling the axes with the schema's meaning and unit:
one panel per system, one line per method, with reference slopes h^1, h^3
and h^4 (first-order methods; the paper's claimed order; Hermite-Simpson at
the knots). Rows whose status is not "ok" are failed sub-runs and are
skipped (and counted on stderr); so are non-positive or non-finite errors,
which a log axis cannot show.

usage: /usr/bin/python3 plot_convergence.py results/<name>/convergence.csv out.png
           [--error final_state_error] [--no-pdf]
Writes out.png and, unless --no-pdf, out.pdf next to it.
"""
import argparse
import csv
import json
import math
import os
import sys
from collections import OrderedDict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import NullFormatter  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from figure_io import report_written, save_figure  # noqa: E402

# The columns this script reads by name; the error columns come from the schema.
KEY_COLUMNS = ["system", "method", "h", "status"]
NOT_ERRORS = KEY_COLUMNS + ["N", "iterations", "solve_seconds"]
REFERENCE_ORDERS = (1, 3, 4)


def schema_path(csv_path):
    """results/<name>/convergence.csv -> results/<name>/convergence.schema.json"""
    return os.path.splitext(csv_path)[0] + ".schema.json"


def read_schema(csv_path, required=KEY_COLUMNS):
    """Returns the schema's columns [{name, unit, meaning}] (ValueError naming the file if unusable)."""
    path = schema_path(csv_path)
    try:
        with open(path) as f:
            schema = json.load(f)
        columns = schema["columns"]
        for c in columns:
            c["name"], c["unit"], c["meaning"]
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise ValueError(f"{path}: cannot read the table schema ({e}); it is written beside the CSV by dircon run") from None
    names = [c["name"] for c in columns]
    missing = [c for c in required if c not in names]
    if missing:
        raise ValueError(f"{path}: the schema lacks column(s) {', '.join(missing)}")
    return columns


def error_columns(columns):
    """The columns that can be plotted against h: numeric ones (with a unit) other than the keys."""
    return [c["name"] for c in columns if c["unit"] and c["name"] not in NOT_ERRORS]


def axis_label(columns, name):
    c = next(c for c in columns if c["name"] == name)
    return f"{name.replace('_', ' ')} [{c['unit']}]"


def read_table(path, error_column, columns, h_column="h"):
    """Returns {system: {method: [(h, error), ...] sorted by h}} and the number of skipped rows
    (h from `h_column`)."""
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        names = [c["name"] for c in columns]
        if (reader.fieldnames or []) != names:
            raise ValueError(f"{path}: header {reader.fieldnames} differs from its schema {schema_path(path)}: {names}")
        data = OrderedDict()
        skipped = 0
        for line, row in enumerate(reader, start=2):
            if row.get("status", "ok") != "ok":
                skipped += 1
                continue
            try:
                h, err = float(row[h_column]), float(row[error_column])
            except ValueError as e:
                raise ValueError(f"{path}:{line}: {e}") from None
            if not (math.isfinite(h) and math.isfinite(err) and h > 0 and err > 0):
                skipped += 1
                continue
            data.setdefault(row["system"], OrderedDict()).setdefault(row["method"], []).append((h, err))
    for methods in data.values():
        for points in methods.values():
            points.sort()
    return data, skipped


def reference_slopes(ax, points):
    """Draws C h^p for p in REFERENCE_ORDERS through the geometric centre of `points`."""
    hs = [h for h, _ in points]
    errs = [e for _, e in points]
    h_lo, h_hi = min(hs), max(hs)
    if h_hi <= h_lo:
        return
    log_h0 = sum(math.log(h) for h in hs) / len(hs)
    log_e0 = sum(math.log(e) for e in errs) / len(errs)
    for p, style in zip(REFERENCE_ORDERS, (":", "--", "-.")):
        c = math.exp(log_e0 - p * log_h0)
        ax.plot([h_lo, h_hi], [c * h_lo ** p, c * h_hi ** p], style, color="0.45", linewidth=1,
                label=f"$O(h^{p})$")


def plot(data, error_column, y_label, out_png, pdf=True):
    if not data:
        raise ValueError("no successful rows to plot")
    n = len(data)
    fig, axes = plt.subplots(1, n, figsize=(4.0 * n, 3.6), squeeze=False)
    # One colour per method across all panels, in order of first appearance.
    palette = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    colours = {}
    for methods in data.values():
        for method in methods:
            colours.setdefault(method, palette[len(colours) % len(palette)])
    for ax, (system, methods) in zip(axes[0], data.items()):
        all_points = []
        for method, points in methods.items():
            ax.loglog([h for h, _ in points], [e for _, e in points], "o-", markersize=4, label=method,
                      color=colours[method])
            all_points += points
        reference_slopes(ax, all_points)
        ax.set_title(system)
        ax.xaxis.set_minor_formatter(NullFormatter())  # minor labels overlap on short ranges
        ax.set_xlabel("knot spacing $h$ [s]")
        ax.grid(True, which="both", linewidth=0.3)
        ax.legend(fontsize=7)
    axes[0][0].set_ylabel(y_label)
    fig.tight_layout()
    save_figure(fig, out_png, pdf)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("csv", help="convergence.csv from a results directory")
    ap.add_argument("out", help="output PNG path (a PDF is written next to it)")
    ap.add_argument("--error", default="final_state_error",
                    help="column to plot (an error column of the schema; default final_state_error)")
    ap.add_argument("--no-pdf", action="store_true", help="write only the PNG")
    args = ap.parse_args(argv)
    try:
        columns = read_schema(args.csv)
        if args.error not in error_columns(columns):
            raise ValueError(f"--error {args.error}: not an error column of {schema_path(args.csv)} "
                             f"(choose from {', '.join(error_columns(columns))})")
        data, skipped = read_table(args.csv, args.error, columns)
        os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
        plot(data, args.error, axis_label(columns, args.error), args.out, pdf=not args.no_pdf)
    except (OSError, ValueError) as e:
        print(f"plot_convergence.py: error: {e}", file=sys.stderr)
        return 1
    report_written("plot_convergence.py", args.out, not args.no_pdf, skipped)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
