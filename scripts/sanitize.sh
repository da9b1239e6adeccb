#!/usr/bin/env bash
# The whole test suite built with AddressSanitizer + UndefinedBehaviorSanitizer
# into ./build-asan (or $ASAN_BUILD_DIR) and run with ctest, leak check on.
# Third-party leaks (urdfdom) are suppressed by name in
# scripts/sanitize/lsan.supp; every other report fails the test it occurs in.
# -g1 (line tables only) is enough for file:line in the reports; full -g
# debug info made the assembler a large part of each Eigen-heavy object.
# A second command beside scripts/test.sh, not part of .ci/run (it costs a
# full extra build at -O1 plus a slower test run; see README.md).
#
#   bash scripts/sanitize.sh                 # build everything, then every test
#   bash scripts/sanitize.sh -R BadInput     # extra arguments go to ctest
#   TARGETS="test_multibody_bad_input" bash scripts/sanitize.sh -R BadInput
#                                            # build only these targets
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
bash scripts/install_deps.sh
BUILD_DIR=${ASAN_BUILD_DIR:-build-asan}
JOBS=${JOBS:-$(nproc)}
flags="-O1 -g1 -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Sanitize "${launcher[@]}" \
      -DCMAKE_CXX_FLAGS_SANITIZE="$flags" -DCMAKE_EXE_LINKER_FLAGS_SANITIZE="-fsanitize=address,undefined" \
      -DCMAKE_SHARED_LINKER_FLAGS_SANITIZE="-fsanitize=address,undefined" -DDIRCON_BUILD_BENCH=OFF
# shellcheck disable=SC2086  # TARGETS is a list
cmake --build "$BUILD_DIR" -j "$JOBS" ${TARGETS:+--target $TARGETS}
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:detect_stack_use_after_return=1:strict_init_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$root/scripts/sanitize/lsan.supp:print_suppressions=1"
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS" --timeout 3600 "$@"
