"""CTest python_plot_convergence_hybrid: paper_figures/plot_convergence_hybrid.py on a
synthetic convergence_hybrid.csv (errors ~ h^4 and ~ h, one failed method,
its schema and metrics.json) and on the stored full tier
(results/convergence_order/): the PNG and PDF exist and are real images, the
failed rows are counted; a missing metrics.json or a schema without the
columns the figure needs is an error naming the file. Exits 77 (CTest
SKIP_RETURN_CODE) without matplotlib."""
import csv
import json
import os
import subprocess
import sys

SKIP = 77


def check(ok, what):
    """Explicit check (not assert, which python -O removes)."""
    if not ok:
        raise SystemExit("FAIL: " + what)


def run(script, *args):
    r = subprocess.run([sys.executable, script] + list(args), capture_output=True, text=True)
    print(r.stdout, r.stderr)
    return r


def check_images(png):
    with open(png, "rb") as f:
        data = f.read()
    check(data[:8] == b"\x89PNG\r\n\x1a\n", f"{png} is not a PNG")
    check(len(data) > 20000, f"{png} suspiciously small ({len(data)} bytes)")
    with open(png[:-4] + ".pdf", "rb") as f:
        check(f.read(5) == b"%PDF-", f"{png[:-4]}.pdf is not a PDF")


def main(source_dir, work):
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        print("SKIP: /usr/bin/python3 lacks matplotlib (python3-matplotlib)")
        return SKIP
    script = os.path.join(source_dir, "paper_figures", "plot_convergence_hybrid.py")
    os.makedirs(work, exist_ok=True)
    cols = ["system", "method", "N", "h_flight", "h_stance", "status", "state_error_before", "state_error_after",
            "final_state_error", "impulse_error", "iterations"]
    units = {"system": "", "method": "", "status": "", "N": "1", "h_flight": "s", "h_stance": "s"}
    schema = {"table": "convergence_hybrid", "meaning": "synthetic",
              "columns": [{"name": c, "unit": units.get(c, "m"), "meaning": c} for c in cols]}
    with open(os.path.join(work, "convergence_hybrid.schema.json"), "w") as f:
        json.dump(schema, f)
    table = os.path.join(work, "convergence_hybrid.csv")
    metrics = {"box_landing.reference.error_floor_before": 1e-9, "box_landing.reference.error_floor_after": 1e-9}
    with open(table, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for method, order in (("dircon", 4), ("backward_euler", 1)):
            for N in (8, 16, 32, 64):
                h = 0.3 / N
                w.writerow(["box_landing", method, N, h, h, "ok", h ** order, 6 * h ** order, 6 * h ** order,
                            2 * h ** order, 3])
            for name in ("order_before_impact", "order_after_impact", "impulse_order"):
                metrics[f"box_landing.{method}.{name}"] = float(order)
                metrics[f"box_landing.{method}.{name}_stderr"] = 1e-3
            metrics[f"box_landing.{method}.solved_runs"] = 4.0
        for N in (8, 16):
            w.writerow(["box_landing", "naive_hs", N, 0.3 / N, 0.3 / N, "Ipopt: Not_Enough_Degrees_Of_Freedom"] +
                       ["nan"] * 4 + [0])
        metrics["box_landing.naive_hs.solved_runs"] = 0.0
    with open(os.path.join(work, "metrics.json"), "w") as f:
        json.dump(metrics, f)
    out = os.path.join(work, "fig", "convergence_hybrid.png")
    r = run(script, table, out)
    check(r.returncode == 0, f"exit {r.returncode}")
    check("skipped 2" in r.stderr, "the two failed rows must be skipped and reported")
    check_images(out)
    # The stored full tier.
    stored = os.path.join(source_dir, "results", "convergence_order", "convergence_hybrid.csv")
    out2 = os.path.join(work, "fig", "stored.png")
    r = run(script, stored, out2)
    check(r.returncode == 0, f"stored results: exit {r.returncode}")
    check_images(out2)
    # Bad input.
    r = run(script, table, out, "--metrics", os.path.join(work, "none.json"))
    check(r.returncode == 1 and "none.json" in r.stderr, "a missing metrics file must be named")
    schema["columns"] = [c for c in schema["columns"] if c["name"] != "state_error_after"]
    with open(os.path.join(work, "convergence_hybrid.schema.json"), "w") as f:
        json.dump(schema, f)
    r = run(script, table, out)
    check(r.returncode == 1 and "state_error_after" in r.stderr and "schema" in r.stderr,
          "a schema without state_error_after must be refused, naming it")
    print("OK")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: test_plot_convergence_hybrid.py <source dir> <work dir>")
    sys.exit(main(sys.argv[1], sys.argv[2]))
