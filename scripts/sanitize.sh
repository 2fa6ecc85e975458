#!/usr/bin/env bash
# ASan + UBSan run of the test suite (gcc): a separate RelWithDebInfo build with -DSPH_SANITIZE=ON
# (-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer), at -O1 -g, then ctest.
# .ci/run calls it with 'unit|integration' after the normal build and test suite.
#
#   scripts/sanitize.sh [LABELS]     ctest label regex, default 'unit'; e.g. 'unit|integration'
#
# BUILD_DIR (default build-asan) and JOBS (default 2) as for the normal build. Any sanitizer report fails
# the test it occurs in. Leak checking stays on, with the third-party suppressions of scripts/lsan.supp
# (documented there) and OpenMPI's (below). Installs nothing: scripts/setup.sh has brought the packages.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
labels=${1:-unit}
build=${BUILD_DIR:-build-asan}
jobs=${JOBS:-2}
mkdir -p "$build"
# Leak suppressions: scripts/lsan.supp plus OpenMPI's. Every test that uses the amg preconditioner initialises MPI
# (MPI_Init_thread, finalised at exit), and LeakSanitizer then reports some 3300 blocks / 120 kB left by Open MPI
# 4.1 and what it loads (libopen-rte, libmpi, libopen-pal, hwloc, libevent): allocated during MPI_Init, never
# freed, nothing of libsph's. Their first frame is mostly in an MCA component that MPI_Finalize has dlclose()d
# ("<unknown module>"), so no suppression matches it on the default fast unwinder's one-frame stacks (the system
# libraries have no frame pointers); fast_unwind_on_malloc=0 records the whole allocation stack, which passes
# through the Open MPI libraries below. It made the unit+integration run about 1.5x slower (224 -> 341 s on a
# loaded machine), the price of keeping leak checking on for libsph's own code.
supp="$(cd "$build" && pwd)/lsan.supp"
{
  cat scripts/lsan.supp
  printf '%s\n' '# Open MPI 4.1 (Debian 12), from MPI_Init_thread: written by scripts/sanitize.sh' \
    leak:libopen-rte.so leak:libopen-pal.so leak:libmpi.so leak:libhwloc.so leak:libevent leak:libpmix.so
} >"$supp"
# Exported before the build too: gtest_discover_tests runs the instrumented test executables at build time.
export ASAN_OPTIONS="detect_leaks=1:fast_unwind_on_malloc=0:abort_on_error=1:halt_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
# Open MPI's memory "patcher" rewrites the entry points of mmap/munmap & co., which collides with ASan's
# interceptors of the same functions with newer libasan (open-mpi/ompi#13069: a crash in MPI_Init with gcc 14).
# Not needed with Debian 12's gcc 12 (the amg tests pass without it), set so that a newer compiler does not
# break the run; the patcher only serves RDMA registration caches, unused on MPI_COMM_SELF.
export OMPI_MCA_memory=^patcher
# -O1 -g instead of RelWithDebInfo's -O2 -g: Case.cpp compiled in 34 s instead of 53 s with the sanitizers, and
# the build (not the test run) is most of this script's time on 2 cores. -g (not -g1) keeps the inlined frames
# in the reports.
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g -DNDEBUG" \
  -DSPH_SANITIZE=ON -DSPH_BUILD_BENCH=OFF >/dev/null
# Labels made only of unit and integration (what .ci/run asks for): build just what those tests run, not the
# convergence / regression / stability executables. integrationTests depends on sphRun, every plugin and the
# wrong-ABI test plugin; installedPluginTemplate installs libsph, sphRun, sphVerify and the plugins.
targets=()
if [[ $labels =~ ^\^?(unit|integration)\$?(\|\^?(unit|integration)\$?)*$ ]]; then
  targets=(unitTests integrationTests fuzzReplayCaseLoader fuzzReplayParticleFile sphRun sphVerify)
fi
start=$SECONDS
ninja -C "$build" -j"$jobs" "${targets[@]}"
echo "sanitize.sh: build ${targets[*]:-all} took $((SECONDS - start)) s"
start=$SECONDS
status=0
# Excluded: kill9Check (scripts/kill9_check.sh) kills sphRun after a random 0.2-2.5 s and needs a checkpoint to
# have been written by then; under ASan start-up and the first steps are slower, none of its 4 runs got to a
# checkpoint, and the final --restart run failed with "sphRun: no checkpoint in ..." (a timing test, no sanitizer
# report). It runs in the normal build.
ctest --test-dir "$build" -L "$labels" -E '^kill9Check$' -j"$jobs" --output-on-failure || status=$?
echo "sanitize.sh: ctest -L '$labels' took $((SECONDS - start)) s"
exit "$status"
