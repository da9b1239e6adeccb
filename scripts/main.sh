#!/usr/bin/env bash
# The main job: installs what is missing, builds in Release, runs the quick
# tier of the convergence-order experiment, checks it against its stored
# baseline and draws its figures (paper_figures/make_figures.py).
#   results:  build/results-quick/convergence_order/{metrics.json,convergence.csv,provenance.json,...}
#   figures:  build/results-quick/convergence_order/convergence{,_force,_phi_colloc,_hybrid}.png,
#             build/results-quick/<experiment>/figures/<name>.{keyframes,timeseries}.png, <name>.gif
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh
BUILD_DIR=${BUILD_DIR:-build}
out="$BUILD_DIR/results-quick"
"$BUILD_DIR/src/experiment/dircon" run experiments/convergence_order.yaml --tier quick --out "$out"
"$BUILD_DIR/src/experiment/dircon" check "$out/convergence_order" \
    --baseline results/baselines/convergence_order.quick.json
# Every figure of the results just made (convergence, across the impact, and
# key frames / time series / GIF of every <name>.trajectory.json found).
/usr/bin/python3 paper_figures/make_figures.py "$out"
echo "main job done: $out/convergence_order"
