#!/usr/bin/env bash
# usage: check_install.sh <suite build dir> <source dir> <scratch dir> [compiler launcher [extra cmake args...]]
# See CMakeLists.txt. Every step must succeed; the last checks name what is wrong.
set -euo pipefail
build=$1 src=$2 work=$3 launcher=${4:-}
extra=("${@:5}")
rm -rf "$work" && mkdir -p "$work"
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
for f in bin/dircon lib/cmake/dircon/dirconConfig.cmake include/dircon/transcription/transcription.h \
         include/dircon/nlp/problem.h include/dircon/integration/ida_stepper.h include/dircon/multibody/model.h share/dircon/robots/pendulum/model.yaml \
         share/dircon/experiments/convergence_order.yaml; do
  [ -e "$prefix/$f" ] || { echo "FAIL: $prefix/$f was not installed"; exit 1; }
done
# The user's project lives outside the source tree: copy it.
project="$work/my_robot_project"
cp -r "$src/examples/my_robot_project" "$project"
cmake -S "$project" -B "$work/example-build" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
      ${launcher:+-DCMAKE_CXX_COMPILER_LAUNCHER="$launcher"} ${extra[@]+"${extra[@]}"} > "$work/configure.log"
cmake --build "$work/example-build" -j1
"$work/example-build/swing_up" "$project/lab_arm/model.yaml"
# The installed program finds its own robots and configs under share/dircon ...
"$prefix/bin/dircon" list > "$work/list.txt"
grep -qF "configs in $prefix/share/dircon/experiments" "$work/list.txt" || { echo "FAIL: dircon list:"; cat "$work/list.txt"; exit 1; }
# ... and runs the project's own config on the project's own robot, results in the project.
"$prefix/bin/dircon" run "$project/experiments/lab_convergence.yaml" --tier quick
results="$project/experiments/results/lab_convergence"
/usr/bin/python3 - "$results" "$project/lab_arm" <<'PY'
import json, os, sys
results, robot = sys.argv[1], sys.argv[2]
m = json.load(open(os.path.join(results, "metrics.json")))
p = json.load(open(os.path.join(results, "provenance.json")))
bad = []
if not 3.5 <= m.get("lab_arm.dircon.order", 0) <= 4.5:
    bad.append(f"lab_arm.dircon.order = {m.get('lab_arm.dircon.order')} (want about 4)")
r = p["robots"].get("../lab_arm", {})
if os.path.realpath(r.get("path", "")) != os.path.realpath(robot):
    bad.append(f"provenance robot path {r.get('path')} != {robot}")
if len(r.get("model_sha256", "")) != 64:
    bad.append("no model hash in the provenance")
if not os.path.exists(os.path.join(results, "convergence.schema.json")):
    bad.append("no schema file beside the CSV")
for b in bad:
    print("FAIL:", b)
print("installed package:", "FAILED" if bad else "ok")
sys.exit(1 if bad else 0)
PY
