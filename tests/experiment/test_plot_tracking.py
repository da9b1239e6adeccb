"""CTest python_plot_tracking: runs paper_figures/plot_tracking.py on a
synthetic executed.csv (two controllers, two coordinates, a planned impact in
impacts.csv) and checks that the PNG and PDF exist and are real images; a
controller with no rows and a table without the q column are refused with
exit status 2 and a message naming the file. Fails (does not skip) without
matplotlib: it is a declared dependency (python3-matplotlib)."""
import csv
import math
import os
import subprocess
import sys


def check(ok, what):
    """Explicit check (not assert, which python -O removes)."""
    if not ok:
        raise SystemExit("FAIL: " + what)


def write_executed(path, columns):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for controller in ("qp", "open_loop"):
            for k in range(200):
                t = 0.005 * k
                for name in ("base_pitch", "left_knee"):
                    nominal = math.sin(3 * t) if name == "left_knee" else 0.1 * t
                    row = {"controller": controller, "t": t, "step": int(t // 0.5), "status": "ok",
                           "coordinate": name, "q": nominal + 0.01 * math.sin(20 * t), "q_nominal": nominal,
                           "v": 0.0, "v_nominal": 0.0}
                    w.writerow([row[c] for c in columns])


def main(script, work):
    import matplotlib  # noqa: F401  (ImportError = failure, by design)
    os.makedirs(work, exist_ok=True)
    columns = ["controller", "t", "step", "status", "coordinate", "q", "q_nominal", "v", "v_nominal"]
    table = os.path.join(work, "executed.csv")
    write_executed(table, columns)
    with open(os.path.join(work, "impacts.csv"), "w", newline="") as f:
        f.write("controller,step,t_planned\nqp,0,0.45\nopen_loop,0,0.45\n")
    out = os.path.join(work, "fig5.png")
    for ext in (".png", ".pdf"):
        if os.path.exists(os.path.splitext(out)[0] + ext):
            os.remove(os.path.splitext(out)[0] + ext)
    r = subprocess.run([sys.executable, script, table, out], capture_output=True, text=True)
    check(r.returncode == 0, f"plot_tracking.py exit {r.returncode}: {r.stderr}")
    with open(out, "rb") as f:
        check(f.read(8) == b"\x89PNG\r\n\x1a\n", "the PNG is not a PNG")
    with open(os.path.splitext(out)[0] + ".pdf", "rb") as f:
        check(f.read(5) == b"%PDF-", "the PDF is not a PDF")
    check(os.path.getsize(out) > 10000, "the PNG is suspiciously small")
    r = subprocess.run([sys.executable, script, table, out, "--controller", "tvlqr", "--no-pdf"],
                       capture_output=True, text=True)
    check(r.returncode == 2 and "no rows of controller 'tvlqr'" in r.stderr and table in r.stderr,
          f"a controller without rows: exit {r.returncode}, {r.stderr!r}")
    bad = os.path.join(work, "bad.csv")
    write_executed(bad, [c for c in columns if c != "q"])
    r = subprocess.run([sys.executable, script, bad, out, "--no-pdf"], capture_output=True, text=True)
    check(r.returncode == 2 and "missing column(s) q" in r.stderr and bad in r.stderr,
          f"a table without q: exit {r.returncode}, {r.stderr!r}")
    print("ok: plot_tracking.py wrote", out)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
