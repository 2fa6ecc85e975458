#!/usr/bin/env bash
# The layer check (scripts/check_layers.py) passes on libsph as it is, and fails, naming the file, the line and
# the rule, when a forbidden include is added: core including the ISPH application, and operators including a
# plugin. The same check runs before every build of libsph (target layerCheck), so such an include fails the build.
set -euo pipefail
src=$1 tmp=$2
python3 "$src/scripts/check_layers.py" "$src/libsph"
rm -rf "$tmp" && mkdir -p "$tmp" && cp -r "$src/libsph" "$tmp/"
echo '#include "sph/app/IsphCase.hpp"' >> "$tmp/libsph/include/sph/core/Types.hpp"
if out=$(python3 "$src/scripts/check_layers.py" "$tmp/libsph" 2>&1); then
  echo "FAIL: core including app passed the check"; exit 1
fi
grep -q "core/Types.hpp:[0-9]*: layer 'core' may not include 'sph/app/IsphCase.hpp'" <<<"$out" || { echo "FAIL: unexpected message: $out"; exit 1; }
rm -rf "$tmp/libsph" && cp -r "$src/libsph" "$tmp/"
echo '#include "plugins/laplacian/normal/Normal.hpp"' >> "$tmp/libsph/src/operators/Stencil.cpp"
if out=$(python3 "$src/scripts/check_layers.py" "$tmp/libsph" 2>&1); then
  echo "FAIL: libsph including a plugin passed the check"; exit 1
fi
grep -q "may not include a plugin" <<<"$out" || { echo "FAIL: unexpected message: $out"; exit 1; }
echo "layers: the check passes on libsph and refuses both forbidden includes"
