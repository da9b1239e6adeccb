#!/usr/bin/env bash
# The main job: installs what is missing, builds in Release, runs the quick
# tier of the convergence-order experiment and of the planar walk, checks them
# against their stored baselines and draws their figures (paper_figures/make_figures.py).
#   results:  build/results-quick/convergence_order/{metrics.json,convergence.csv,provenance.json,...}
#   figures:  build/results-quick/convergence_order/convergence{,_force,_phi_colloc,_hybrid}.png,
#             build/results-quick/<experiment>/figures/<name>.{keyframes,timeseries}.png, <name>.gif
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
# Only the `dircon` CLI and the libraries it links: the tests and examples
# are built by scripts/test.sh, the benchmarks by scripts/bench.sh.
bash scripts/build.sh dircon
BUILD_DIR=${BUILD_DIR:-build}
out="$BUILD_DIR/results-quick"
"$BUILD_DIR/src/experiment/dircon" run experiments/convergence_order.yaml --tier quick --out "$out"
"$BUILD_DIR/src/experiment/dircon" check "$out/convergence_order" \
    --baseline results/baselines/convergence_order.quick.json
# The paper's planar walking step (§IV-A), quick tier: 2 seeds per method,
# checked against its baseline; its best plan is drawn below.
"$BUILD_DIR/src/experiment/dircon" run experiments/planar_biped_walk.yaml --tier quick --out "$out"
"$BUILD_DIR/src/experiment/dircon" check "$out/planar_biped_walk" \
    --baseline results/baselines/planar_biped_walk.quick.json
# Every figure of the results just made (convergence, across the impact, and
# key frames / time series / GIF of every <name>.trajectory.json found).
# The plans' figures are drawn from what `dircon kinematics` computes.
/usr/bin/python3 paper_figures/make_figures.py "$out" --dircon "$BUILD_DIR/src/experiment/dircon"
echo "main job done: $out/convergence_order"
