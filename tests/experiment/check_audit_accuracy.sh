#!/usr/bin/env bash
# `dircon audit` prints a stored plan's per-segment accuracy (issue 18): on
# the stored 3D halt with its config, one estimate and one IDA replay line
# per mode (swing, stop), the estimate within 5 % of the replay in both
# parts, and the stop's first segment the worst (replay velocity 2.90 m/s|rad/s,
# src/transcription/README.md). The audit's own verdict is not checked here.
# usage: check_audit_accuracy.sh <dircon> <source dir>
set -uo pipefail
dircon=$1 src=$2
text=$("$dircon" audit "$src/results/biped3d_halt/dircon.best.trajectory.json" \
       --config "$src/experiments/biped3d_halt.yaml" --tier full 2>&1)
status=$?
if [ "$status" -gt 1 ]; then echo "FAIL: dircon audit exited $status"; echo "$text"; exit 1; fi
/usr/bin/python3 - <<PY
import re, sys
text = """$text"""
rows = {}
for m in re.finditer(r"^  (estimate|IDA replay): mode (\w+): worst segment (\d+) \(t [^)]*\): position \S+, velocity \S+; "
                     r"max position (\S+), velocity (\S+)$", text, re.M):
    rows[(m.group(1), m.group(2))] = (int(m.group(3)), float(m.group(4)), float(m.group(5)))
bad = []
for mode in ("swing", "stop"):
    e, r = rows.get(("estimate", mode)), rows.get(("IDA replay", mode))
    if not e or not r:
        bad.append(f"no estimate and replay lines for mode {mode}"); continue
    if e[0] != r[0]: bad.append(f"{mode}: worst segment {e[0]} (estimate) vs {r[0]} (replay)")
    for i, part in ((1, "position"), (2, "velocity")):
        if not abs(e[i] - r[i]) <= 0.05 * r[i]: bad.append(f"{mode}: {part} estimate {e[i]} vs replay {r[i]}")
stop = rows.get(("IDA replay", "stop"))
if stop and (stop[0] != 0 or not 2.7 < stop[2] < 3.1): bad.append(f"stop: worst {stop[0]}, velocity {stop[2]} (expected segment 0, 2.90)")
print("\n".join(bad) if bad else "per-segment accuracy lines: ok")
sys.exit(1 if bad else 0)
PY
rc=$?
[ $rc -eq 0 ] || echo "$text"
exit $rc
