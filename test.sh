#!/usr/bin/env bash
# Quick start, part 2: install what is missing, build, and run every test through ctest.
# The GUI tests run on Qt's offscreen platform; gui_xcb_screenshot starts its own Xvfb
# (xvfb-run -a, installed by setup.sh) and runs envylight-gui once on the real xcb platform.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
"$ROOT/scripts/setup.sh"
"$ROOT/scripts/build.sh"
cd "${ENVY_BUILD_DIR:-$ROOT/build}"
ctest --output-on-failure -j"$(nproc)" "$@"
