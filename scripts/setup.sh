#!/usr/bin/env bash
# Installs the Debian 12 packages envyLight builds against (only those missing, so a
# second run needs no network) and fetches the sample data. Sourced by run.sh/test.sh.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

PACKAGES=(
  build-essential cmake pkg-config
  libvtk9-qt-dev libvtk9-dev libopenexr-dev libimath-dev openexr libopencolorio-dev
  libembree-dev libglm-dev nlohmann-json3-dev qtbase5-dev libtbb-dev libgtest-dev
  googletest libbenchmark-dev libstb-dev xvfb xauth
)

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; elif command -v sudo >/dev/null; then sudo "$@"; else
    echo "setup: need root (or sudo) to run: $*" >&2; exit 1; fi
}

APT_UPDATED=0
apt_update_once() {
  if [ "$APT_UPDATED" -eq 0 ]; then
    echo "setup: apt-get update" >&2
    as_root apt-get update -qq
    APT_UPDATED=1
  fi
}

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  apt_update_once
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
fi

"$ROOT/scripts/fetch-samples.sh"
