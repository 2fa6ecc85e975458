#!/usr/bin/env bash
# Fuzz the case loader and the particle-file reader with libFuzzer for a bounded time (fuzz/README.md).
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]      SECONDS per target (default 60); TARGET: caseLoader, particleFile
#
# Configures a separate clang build (BUILD_DIR, default build-fuzz; -DSPH_FUZZ=ON: ASan + UBSan + libFuzzer
# coverage), seeds each target's corpus from the shipped cases/ and tests/data/cases files (mode byte + file
# text, as the targets expect) plus fuzz/regressions/<target>, and runs each target with -max_total_time,
# -timeout and -rss_limit_mb. The corpus grows in BUILD_DIR/fuzz-corpus/<target> across runs; crashing inputs
# are written to BUILD_DIR/fuzz-artifacts/<target>/ and make the script exit non-zero. Third-party leaks are
# suppressed as documented in scripts/lsan.supp.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(caseLoader particleFile)
build=${BUILD_DIR:-build-fuzz}
jobs=${JOBS:-2}

command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found (apt-get install clang libclang-rt-14-dev libomp-14-dev)" >&2; exit 1; }
CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSPH_FUZZ=ON \
  -DSPH_BUILD_TESTS=OFF -DSPH_BUILD_BENCH=OFF >/dev/null
ninja -C "$build" -j"$jobs" fuzzCaseLoader fuzzParticleFile

# Seeds: one file per shipped case file, prefixed with the mode byte of the target that reads it.
seed() { # prefix mode file: writes <prefix>/<hash of the file name> (prefix "dir/3d-" adds to the name)
  local out="$1$([ "${1: -1}" = - ] || echo /)$(printf '%s' "$3" | sha1sum | cut -c1-16)"
  { printf "\\x$(printf '%02x' "$2")"; cat "$3"; } >"$out"
}
caseMode() {
  case "$(basename "$1")" in
    controlDict.yaml) echo 0 ;; schemes.yaml) echo 1 ;; geometry.yaml) echo 2 ;; physics.yaml) echo 3 ;;
    solver.yaml) echo 4 ;; sample.yaml) echo 5 ;; *.csv) echo 6 ;; *.vtp) echo 7 ;; *) echo -1 ;;
  esac
}
for t in "${targets[@]}"; do
  seeds="$build/fuzz-seeds/$t"
  rm -rf "$seeds"
  mkdir -p "$seeds" "$build/fuzz-corpus/$t" "$build/fuzz-artifacts/$t"
  while IFS= read -r f; do
    m=$(caseMode "$f")
    [ "$m" -ge 0 ] || continue
    if [ "$t" = caseLoader ]; then
      seed "$seeds" "$m" "$f"
    elif [ "$m" -ge 6 ]; then # particle files: 2D and 3D (mode bit 0), CSV or VTP (bit 1)
      vtp=$([ "$m" = 7 ] && echo 2 || echo 0)
      seed "$seeds" "$vtp" "$f"
      seed "$seeds/3d-" "$((vtp + 1))" "$f"
    fi
  done < <(find cases tests/data/cases -type f \( -name '*.yaml' -o -name '*.csv' -o -name '*.vtp' \) | sort)
  [ -d "fuzz/regressions/$t" ] && cp fuzz/regressions/"$t"/* "$seeds"/ 2>/dev/null || true
  echo "== $t: $(ls "$seeds" | wc -l) seeds, ${seconds}s"
  exe="$build/bin/fuzz$(tr '[:lower:]' '[:upper:]' <<<"${t:0:1}")${t:1}"
  LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}" \
  "$exe" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 \
    -artifact_prefix="$build/fuzz-artifacts/$t/" "$build/fuzz-corpus/$t" "$seeds"
done
