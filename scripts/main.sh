#!/usr/bin/env bash
# The main job: installs what is missing, builds in Release, runs the quick
# tier of the convergence-order experiment, checks it against its stored
# baseline and draws its figure.
#   results:  build/results-quick/convergence_order/{metrics.json,convergence.csv,provenance.json,...}
#   figure:   build/results-quick/convergence_order/convergence.png
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh
BUILD_DIR=${BUILD_DIR:-build}
out="$BUILD_DIR/results-quick"
"$BUILD_DIR/src/experiment/dircon" run experiments/convergence_order.yaml --tier quick --out "$out"
"$BUILD_DIR/src/experiment/dircon" check "$out/convergence_order" \
    --baseline results/baselines/convergence_order.quick.json
/usr/bin/python3 paper_figures/plot_convergence.py "$out/convergence_order/convergence.csv" \
    "$out/convergence_order/convergence.png" --error max_state_error
echo "main job done: $out/convergence_order"
