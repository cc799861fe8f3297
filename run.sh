#!/usr/bin/env bash
# Quick start, part 1: install what is missing, build, and run the demo into out/demo/.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
"$ROOT/scripts/setup.sh"
"$ROOT/scripts/build.sh"
exec "$ROOT/scripts/demo.sh"
