#!/usr/bin/env bash
# Fetches the real sample data into data/samples/ (git-ignored) from Debian's packages,
# without installing them: blender-data (eight CC0 world HDRIs, Blender's OCIO config)
# and libcgal-demo (CGAL's meshes). Idempotent: does nothing once the data is there.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DEST="$ROOT/data/samples"
STAMP="$DEST/.complete-v1"
[ -f "$STAMP" ] && exit 0
# shellcheck source=scripts/apt-lock.sh
. "$ROOT/scripts/apt-lock.sh"

WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
if ! apt-get download blender-data libcgal-demo >/dev/null 2>&1; then
  echo "fetch-samples: apt-get update" >&2
  if [ "$(id -u)" -eq 0 ]; then APT_GET_PREFIX="" apt_get update -qq; else APT_GET_PREFIX=sudo apt_get update -qq; fi
  apt_get download blender-data libcgal-demo
fi
for deb in ./*.deb; do dpkg -x "$deb" x; done

mkdir -p "$DEST/hdri" "$DEST/ocio" "$DEST/meshes"
cp x/usr/share/blender/datafiles/studiolights/world/*.exr "$DEST/hdri/"
cp x/usr/share/blender/datafiles/studiolights/world/license.txt "$DEST/hdri/LICENSE.txt"
cp -r x/usr/share/blender/datafiles/colormanagement/. "$DEST/ocio/"
tar -xzf x/usr/share/doc/libcgal-dev/data.tar.gz -C "$WORK" --wildcards 'data/meshes/*'
cp "$WORK"/data/meshes/*.off "$DEST/meshes/"
touch "$STAMP"
echo "fetch-samples: sample data in $DEST" >&2
