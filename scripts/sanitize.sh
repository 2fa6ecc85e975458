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
# Set before the build too: gtest_discover_tests runs the instrumented test executables at build time.
supp="$PWD/scripts/lsan.supp"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
[ -f "$supp" ] && export LSAN_OPTIONS="suppressions=$supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
# OpenMPI (hypre's MPI, initialised by the amg preconditioner): its memory "patcher" rewrites the entry points of
# mmap/munmap & co., which collides with ASan's interceptors of the same functions (open-mpi/ompi#13069: a crash
# in MPI_Init with newer libasan). The patcher only serves RDMA registration caches, unused on MPI_COMM_SELF.
export OMPI_MCA_memory=^patcher
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSPH_SANITIZE=ON -DSPH_BUILD_BENCH=OFF >/dev/null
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
ctest --test-dir "$build" -L "$labels" -j"$jobs" --output-on-failure || status=$?
echo "sanitize.sh: ctest -L '$labels' took $((SECONDS - start)) s"
exit "$status"
