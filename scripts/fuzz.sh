#!/usr/bin/env bash
# Builds the two libFuzzer harnesses of tests/fuzz (clang, ASan + UBSan) in
# build-fuzz/ and runs each for FUZZ_SECONDS (default 60) on a scratch copy
# of its committed seed corpus (tests/fuzz/corpus/<harness>; the committed
# corpus is never grown by a run). Exits non-zero on the first crash, hang
# (an input running over 10 s), out-of-memory (> 2048 MB) or sanitizer
# report; libFuzzer writes the reproducer into the run's artifact directory.
#   bash scripts/fuzz.sh                         # 60 s each
#   FUZZ_SECONDS=600 bash scripts/fuzz.sh        # the ten-minute runs of issue 9
#   FUZZERS="fuzz_model_loader" bash scripts/fuzz.sh
#   reproduce: build-fuzz/tests/fuzz/fuzz_model_loader <crash-file>
# Env: BUILD_DIR (default <repo>/build-fuzz), FUZZ_WORK (scratch corpora and
# artifacts, default BUILD_DIR/fuzz-runs), JOBS (compile jobs, default 1).
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$repo/build-fuzz}"
seconds="${FUZZ_SECONDS:-60}"
fuzzers="${FUZZERS:-fuzz_model_loader fuzz_experiment_config}"
work="${FUZZ_WORK:-$build/fuzz-runs}"

# clang and libFuzzer's runtime are only needed here, not by the main build or CI.
DIRCON_EXTRA_PACKAGES="clang libclang-rt-14-dev" bash "$repo/scripts/install_deps.sh"
command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found (apt-get install clang)" >&2; exit 2; }
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# -O1 -g without NDEBUG: Eigen's and the project's debug checks stay on.
cmake -S "$repo" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g" -DDIRCON_BUILD_FUZZERS=ON -DDIRCON_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null
# shellcheck disable=SC2086
cmake --build "$build" -j"${JOBS:-1}" --target $fuzzers

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$repo/scripts/sanitize/lsan.supp}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
for f in $fuzzers; do
  run="$work/$f"
  rm -rf "$run" && mkdir -p "$run/corpus" "$run/artifacts"
  cp "$repo/tests/fuzz/corpus/$f/"* "$run/corpus/"
  echo "fuzz.sh: $f for ${seconds} s (log: $run/log.txt)"
  if ! "$build/tests/fuzz/$f" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
       -print_final_stats=1 -artifact_prefix="$run/artifacts/" "$run/corpus" >"$run/log.txt" 2>&1; then
    tail -n 60 "$run/log.txt" >&2
    echo "fuzz.sh: $f FAILED; reproducer(s): $(ls "$run/artifacts")" >&2
    exit 1
  fi
  grep -E '^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)' "$run/log.txt" || true
  echo "fuzz.sh: $f clean after ${seconds} s"
done
