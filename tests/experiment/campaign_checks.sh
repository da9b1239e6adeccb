# Shared by check_campaign.sh and check_slurm.sh (sourced): comparisons of two runs.

# same_metrics <results-dir> <results-dir>: identical metrics.json, timing
# metrics aside (CPU and wall times differ between runs); lists what differs.
same_metrics() {
  /usr/bin/python3 - "$1" "$2" <<'PY'
import json, re, sys
timing = re.compile(r"(cpu_seconds|wall_seconds|solve_seconds)")
a, b = ({k: v for k, v in json.load(open(f + "/metrics.json")).items() if not timing.search(k)} for f in sys.argv[1:3])
diff = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
for k in diff[:20]: print(f"  {k}: {a.get(k)} vs {b.get(k)}")
print(f"{len(a)} metrics compared, {len(diff)} differ")
sys.exit(1 if diff or not a else 0)
PY
}

# json_field <file> <python expression of d>: e.g. json_field provenance.json 'd["campaign"]["mode"]'
json_field() { /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$1" "$2"; }
