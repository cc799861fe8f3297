#!/usr/bin/env bash
# Runs a command on a private Xvfb display (xvfb-run -a picks a free one), so that the GUI
# is tested once on Qt's real xcb platform. Exits 77 (ctest: skipped) only when Xvfb is not
# installed; scripts/setup.sh installs it.
set -euo pipefail
if ! command -v xvfb-run >/dev/null || ! command -v Xvfb >/dev/null; then
  echo "SKIPPED: xvfb-run/Xvfb not installed (scripts/setup.sh installs xvfb and xauth); the xcb GUI test did not run" >&2
  exit 77
fi
# Qt wants a private runtime folder; settings go to a throwaway folder, never the user's.
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
mkdir -m 700 "$scratch/runtime"
export XDG_RUNTIME_DIR="$scratch/runtime" XDG_CONFIG_HOME="$scratch/config"
exec xvfb-run -a -s "-screen 0 1600x1000x24 -nolisten tcp" "$@"
