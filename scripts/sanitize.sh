#!/usr/bin/env bash
# ASan + UBSan run of the test suite (gcc): a separate RelWithDebInfo build with -DSPH_SANITIZE=ON
# (-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer), then ctest.
#
#   scripts/sanitize.sh [LABELS]     ctest label regex, default 'unit'; e.g. 'unit|integration'
#
# BUILD_DIR (default build-asan) and JOBS (default 2) as for the normal build. Any sanitizer report fails
# the test it occurs in. Leak checking stays on, with the third-party suppressions of scripts/lsan.supp
# (documented there).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
labels=${1:-unit}
build=${BUILD_DIR:-build-asan}
jobs=${JOBS:-2}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSPH_SANITIZE=ON -DSPH_BUILD_BENCH=OFF >/dev/null
ninja -C "$build" -j"$jobs"
supp="$PWD/scripts/lsan.supp"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
[ -f "$supp" ] && export LSAN_OPTIONS="suppressions=$supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
ctest --test-dir "$build" -L "$labels" -j"$jobs" --output-on-failure
