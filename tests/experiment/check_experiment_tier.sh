#!/usr/bin/env bash
# One tier of an experiment, as CI runs it:
#  1. run it into a scratch results dir <out>/<config name> (give the tier in <out>),
#  2. compare its metrics with the stored baseline (dircon check),
#  3. assert claims on its metrics, each "metric<op>number" (op: >=, <=, >, <)
#     or "metricA<op>factor*metricB", e.g. "dircon.success_rate>=0.9".
# usage: check_experiment_tier.sh <dircon> <source dir> <scratch dir> <config name> <tier> <baseline.json> [claim...]
set -euo pipefail
dircon=$1 src=$2 out=$3 name=$4 tier=$5 baseline=$6
shift 6
rm -rf "$out"
"$dircon" run "$src/experiments/$name.yaml" --tier "$tier" --out "$out"
"$dircon" check "$out/$name" --baseline "$src/results/baselines/$baseline"
/usr/bin/python3 - "$out/$name/metrics.json" "$@" <<'PY'
import json, operator, re, sys
m = json.load(open(sys.argv[1]))
ops = {">=": operator.ge, "<=": operator.le, ">": operator.gt, "<": operator.lt}
bad = []
for claim in sys.argv[2:]:
    lhs, op, rhs = re.match(r"^([^<>=]+)(>=|<=|>|<)(.+)$", claim).groups()
    if "*" in rhs:
        factor, other = rhs.split("*", 1)
        want = float(factor) * m[other] if other in m else None
    else:
        want = float(rhs)
    got = m.get(lhs)
    ok = got is not None and want is not None and ops[op](got, want)
    print(("ok  " if ok else "FAIL"), claim, f"(got {got}, bound {want})")
    bad += [] if ok else [claim]
print("claims:", "FAILED" if bad else "passed")
sys.exit(1 if bad else 0)
PY
