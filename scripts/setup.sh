#!/usr/bin/env bash
# Installs the Debian 12 packages envyLight builds against (only those missing, so a
# second run needs no network) and fetches the sample data. Sourced by run.sh/test.sh.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck source=scripts/apt-lock.sh
. "$ROOT/scripts/apt-lock.sh"

PACKAGES=(
  build-essential cmake pkg-config
  libvtk9-qt-dev libvtk9-dev libopenexr-dev libimath-dev openexr libopencolorio-dev
  libembree-dev libglm-dev nlohmann-json3-dev qtbase5-dev libtbb-dev libgtest-dev
  googletest libbenchmark-dev libstb-dev xvfb xauth
  clang libclang-rt-14-dev
)

# "" as root, "sudo" otherwise (the prefix apt_get runs apt-get with).
root_prefix() {
  if [ "$(id -u)" -eq 0 ]; then echo ""; elif command -v sudo >/dev/null; then echo "sudo"; else
    echo "setup: need root (or sudo) to run apt-get" >&2; exit 1; fi
}

APT_UPDATED=0
apt_update_once() {
  if [ "$APT_UPDATED" -eq 0 ]; then
    echo "setup: apt-get update" >&2
    APT_GET_PREFIX="$(root_prefix)" apt_get update -qq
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
  APT_GET_PREFIX="$(root_prefix) env DEBIAN_FRONTEND=noninteractive" \
    apt_get install -y --no-install-recommends "${missing[@]}"
fi

"$ROOT/scripts/fetch-samples.sh"
