#!/usr/bin/env bash
# The demo: a bunny on a ground plane under Blender's sunset HDRI, rendered exactly
# (B = T·L over the precomputed transport) into out/demo/ as EXR and PNG.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BIN="${ENVY_BUILD_DIR:-$ROOT/build}/bin/envylight"
cd "$ROOT"
mkdir -p out/demo
SCENE=graphs/scenes/bunny-sunset.scene.json
ENV=data/samples/hdri/sunset.exr
echo "== precompute $SCENE"
"$BIN" precompute "$SCENE"
echo "== render under $ENV"
"$BIN" render "$SCENE" --env "$ENV" --out out/demo --name bunny-sunset
echo "== done: out/demo/bunny-sunset.exr (linear) and out/demo/bunny-sunset.png (sRGB)"
