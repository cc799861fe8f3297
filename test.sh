#!/usr/bin/env bash
# Quick start, part 2: install what is missing, build, and run every test through ctest.
#   ./test.sh [CTEST ARGS...]             the Release build in build/
#   ./test.sh --sanitize [CTEST ARGS...]  AddressSanitizer + UndefinedBehaviorSanitizer, in
#                                         build-sanitize/ (docs/reliability.md)
# The GUI tests run on Qt's offscreen platform; gui_xcb_screenshot starts its own Xvfb
# (xvfb-run -a, installed by setup.sh) and runs envylight-gui once on the real xcb platform.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
if [ "${1:-}" = "--sanitize" ]; then
  shift
  export ENVY_SANITIZE=1
  export ENVY_BUILD_DIR="${ENVY_BUILD_DIR:-$ROOT/build-sanitize}"
  # Fail on the first report; leaks are reported at exit. Third-party libraries' own
  # one-time allocations (VTK, Qt, OCIO singletons) are listed in the suppressions file.
  export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:halt_on_error=1}"
  export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$ROOT/scripts/lsan.supp:print_suppressions=0}"
  export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
fi
"$ROOT/scripts/setup.sh"
"$ROOT/scripts/build.sh"
# The fuzz targets (clang, from scripts/setup.sh) build and replay their seeds and saved
# regressions once: seconds, after a few minutes' build (docs/reliability.md). They run
# before ctest so that ctest's summary is the last thing printed.
if [ "${ENVY_SANITIZE:-0}" != 1 ] && [ "${ENVY_SKIP_FUZZ:-0}" != 1 ]; then
  "$ROOT/scripts/fuzz.sh" --regressions
fi
cd "${ENVY_BUILD_DIR:-$ROOT/build}"
ctest --output-on-failure -j"$(nproc)" "$@"
