#!/usr/bin/env bash
# One tier of the convergence-order experiment, as CI runs it:
#  1. run it into a scratch results dir,
#  2. compare its metrics with the stored baseline of that tier,
#  3. assert the paper's claims the issue sets: DIRCON order >= 2.8 in state
#     on every constrained system, backward Euler about 1.
# usage: check_tier.sh <dircon executable> <source dir> <scratch dir> <tier> <baseline.json> <system>...
set -euo pipefail
dircon=$1 src=$2 out=$3 tier=$4 baseline=$5
shift 5
rm -rf "$out"
"$dircon" run "$src/experiments/convergence_order.yaml" --tier "$tier" --out "$out"
"$dircon" check "$out/convergence_order" --baseline "$src/results/baselines/$baseline"
/usr/bin/python3 - "$out/convergence_order/metrics.json" "$@" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
bad = []
for system in sys.argv[2:]:
    key = f"{system}.dircon.order"
    if key not in m or not m[key] >= 2.8:
        bad.append(f"{key} = {m.get(key)} (want >= 2.8)")
    be = m.get(f"{system}.backward_euler.order")
    if be is None or not 0.7 <= be <= 1.3:
        bad.append(f"{system}.backward_euler.order = {be} (want 0.7..1.3)")
for b in bad:
    print("FAIL:", b)
print("order checks:", "FAILED" if bad else "passed")
sys.exit(1 if bad else 0)
PY
