#!/usr/bin/env bash
# Configures (once) and builds envyLight in build/ (Release). A built tree rebuilds in seconds.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${ENVY_BUILD_DIR:-$ROOT/build}"
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  # ccache, when installed, lets a second build folder (or a rebuild after a clean) reuse
  # what was compiled before; it is optional and changes no result.
  LAUNCHER=()
  if command -v ccache >/dev/null; then LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache); fi
  # ENVY_SANITIZE=1 (./test.sh --sanitize): ASan + UBSan, in a build folder of its own.
  SANITIZE=()
  if [ "${ENVY_SANITIZE:-0}" = 1 ]; then SANITIZE=(-DENVY_SANITIZE=ON); fi
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release "${LAUNCHER[@]}" "${SANITIZE[@]}"
fi
cmake --build "$BUILD" -j"$(nproc)" ${ENVY_BUILD_TARGETS:+--target $ENVY_BUILD_TARGETS}
