#!/usr/bin/env bash
# Configures and builds in Release into ./build (or $BUILD_DIR).
#   bash scripts/build.sh            the default targets (libraries, CLI, tests, examples;
#                                    the benchmarks are built by scripts/bench.sh)
#   bash scripts/build.sh dircon     only the named targets and what they need
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build "$BUILD_DIR" -j "$(nproc)" "${targets[@]}"
