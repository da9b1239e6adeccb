#!/usr/bin/env bash
# Builds the Google Benchmark programs (not in the default build, see
# bench/CMakeLists.txt) and runs each once, briefly (a smoke run; the
# measured tables of bench/README.md use longer runs with repetitions).
#   bash scripts/bench.sh                 build and smoke-run every bench_* program
#   bash scripts/bench.sh bench_qp ...    only the named ones
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DDIRCON_BUILD_BENCH=ON
names=("$@")
if [ ${#names[@]} -eq 0 ]; then
  for src in bench/bench_*.cpp; do names+=("$(basename "$src" .cpp)"); done
fi
targets=()
for n in "${names[@]}"; do targets+=(--target "$n"); done
cmake --build "$BUILD_DIR" -j "$(nproc)" "${targets[@]}"
for n in "${names[@]}"; do
  echo "== $n"
  "$BUILD_DIR/bench/$n" --benchmark_min_time=0.01
done
