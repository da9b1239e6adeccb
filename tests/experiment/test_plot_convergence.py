"""CTest python_plot_convergence: runs paper_figures/plot_convergence.py on a
synthetic convergence.csv (two systems, two methods with errors ~ h and ~ h^3,
one failed row) and checks that the PNG and PDF exist, are non-trivial and
are real images. Fails (does not skip) without matplotlib: it is a declared
dependency (python3-matplotlib)."""
import csv
import json
import math
import os
import subprocess
import sys


def check(ok, what):
    """Explicit check (not assert, which python -O removes)."""
    if not ok:
        raise SystemExit("FAIL: " + what)


def main(script, work):
    import matplotlib  # noqa: F401  (ImportError = failure, by design)
    os.makedirs(work, exist_ok=True)
    table = os.path.join(work, "convergence.csv")
    cols = ["system", "method", "N", "h", "final_state_error", "max_state_error", "force_error",
            "phi_knot", "phi_colloc", "psi_knot", "psi_colloc", "status"]
    units = {"system": "", "method": "", "status": "", "N": "1", "h": "s"}
    schema = {"table": "convergence", "meaning": "synthetic",
              "columns": [{"name": c, "unit": units.get(c, "m"), "meaning": c} for c in cols]}
    with open(os.path.join(work, "convergence.schema.json"), "w") as f:
        json.dump(schema, f)
    with open(table, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for system in ("four_bar", "planar_biped"):
            for method, order in (("dircon", 3), ("constrained_hs", 1)):
                for N in (5, 10, 20, 40):
                    h = 1.0 / N
                    e = 0.5 * h ** order
                    w.writerow([system, method, N, h] + [e] * 7 + ["ok"])
        w.writerow(["four_bar", "dircon", 80, 1 / 80] + ["nan"] * 7 + ["Ipopt: Maximum_Iterations_Exceeded"])
    out = os.path.join(work, "fig", "convergence.png")
    for p in (out, out[:-4] + ".pdf"):
        if os.path.exists(p):
            os.remove(p)
    r = subprocess.run([sys.executable, script, table, out], capture_output=True, text=True)
    print(r.stdout, r.stderr)
    check(r.returncode == 0, f"plot script exited {r.returncode}")
    check("skipped 1" in r.stderr, "the failed row must be skipped and reported")
    with open(out, "rb") as f:
        png = f.read()
    check(png[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG")
    check(len(png) > 10000, f"PNG suspiciously small ({len(png)} bytes)")
    with open(out[:-4] + ".pdf", "rb") as f:
        check(f.read(5) == b"%PDF-", "not a PDF")
    # A table without its schema is an error naming the schema file.
    bad = os.path.join(work, "bad.csv")
    with open(bad, "w") as f:
        f.write("system,method,N,h\nx,y,1,1\n")
    r = subprocess.run([sys.executable, script, bad, os.path.join(work, "bad.png")], capture_output=True, text=True)
    check(r.returncode != 0 and "bad.schema.json" in r.stderr, r.stderr)
    # A header that differs from the schema is an error; so is an error column the schema lacks.
    with open(os.path.join(work, "bad.schema.json"), "w") as f:
        json.dump(schema, f)
    r = subprocess.run([sys.executable, script, bad, os.path.join(work, "bad.png")], capture_output=True, text=True)
    check(r.returncode != 0 and "differs from its schema" in r.stderr, r.stderr)
    r = subprocess.run([sys.executable, script, table, out, "--error", "h"], capture_output=True, text=True)
    check(r.returncode != 0 and "not an error column" in r.stderr, r.stderr)
    print(f"OK: {out} ({len(png)} bytes)")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: test_plot_convergence.py <plot_convergence.py> <work dir>")
    sys.exit(main(sys.argv[1], sys.argv[2]))
