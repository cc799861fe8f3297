#!/usr/bin/env bash
# The demo: a bunny on a ground plane under Blender's sunset HDRI.
#  1. the exact render (B = T·L over the precomputed transport) → out/demo/bunny-sunset.{exr,png}
#  2. graphs/demo.envy: three stacked feature splits (the sun's highlight moved, the shadow's
#     contrast raised and its edge blurred, the sky tinted), keyframed over frames 1-3 →
#     out/demo/demo-env.####.exr (edited maps) and demo-preview.####.png (PRT previews).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BIN="${ENVY_BUILD_DIR:-$ROOT/build}/bin/envylight"
cd "$ROOT"
mkdir -p out/demo
SCENE=graphs/scenes/bunny-sunset.scene.json
ENV=data/samples/hdri/sunset.exr
echo "== precompute $SCENE"
"$BIN" precompute "$SCENE"
echo "== exact render under $ENV"
"$BIN" render "$SCENE" --env "$ENV" --out out/demo --name bunny-sunset
echo "== graph graphs/demo.envy, frames 1-3"
"$BIN" render graphs/demo.envy --frames 1-3
echo "== done: see out/demo/"
ls out/demo
