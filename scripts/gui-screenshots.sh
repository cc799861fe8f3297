#!/usr/bin/env bash
# Regenerates the screenshots of docs/gui.md (docs/images/gui-*.png) with
# `envylight-gui graphs/demo.envy --screenshot …`: each opens the demo, waits for its first
# complete evaluation and writes the window, downscaled so the committed PNGs stay small.
#
# The demo's transport cache is needed (the first run precomputes it: ~30-100 s, then it is
# cached; `scripts/demo.sh` or `envylight precompute graphs/scenes/bunny-sunset.scene.json`
# makes it too). Runs on a private Xvfb display when xvfb-run is installed (as on a
# desktop), else on Qt's offscreen platform.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
GUI="${ENVY_BUILD_DIR:-$ROOT/build}/bin/envylight-gui"
OUT="$ROOT/docs/images"
[ -x "$GUI" ] || { echo "gui-screenshots: $GUI not built (scripts/build.sh)" >&2; exit 1; }
mkdir -p "$OUT"
cd "$ROOT"

# One screenshot per line: the PNG's name, then envylight-gui's options for it.
SHOTS=(
  "gui-window.png      --size 1280x800 --select sky_tint"
  "gui-strokes.png     --size 1280x800 --select sun_select"
  "gui-params.png      --size 960x600 --select env --scale 0.75"
  "gui-mapview.png     --size 1280x800 --select shadow_select --map-view hemispheres --layer fg"
)

run() {
  if [ -z "${DISPLAY:-}" ] && command -v xvfb-run >/dev/null; then
    # A private display; Qt wants a runtime folder of its own.
    local scratch rc=0
    scratch="$(mktemp -d)"
    mkdir -m 700 "$scratch/runtime"
    XDG_RUNTIME_DIR="$scratch/runtime" xvfb-run -a -s "-screen 0 1600x1000x24 -nolisten tcp" "$GUI" "$@" || rc=$?
    rm -rf "$scratch"
    return "$rc"
  fi
  "$GUI" "$@"  # a display, or none: then envylight-gui draws offscreen
}

for shot in "${SHOTS[@]}"; do
  read -r name opts <<<"$shot"
  echo "== docs/images/$name" >&2
  # shellcheck disable=SC2086  # the options are words
  run graphs/demo.envy --screenshot "$OUT/$name" --scale 0.5 $opts  # a later --scale wins
done
du -ch "$OUT"/gui-*.png | tail -1 >&2
