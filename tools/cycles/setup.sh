#!/usr/bin/env bash
# Installs what the Cycles data generators need (Debian 12, as root): Blender with Cycles,
# and numpy and PIL for Blender's Python. Not needed by the build or the tests.
set -euo pipefail
packages=(blender python3-numpy python3-pil)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""
  [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
echo "cycles setup: ${packages[*]} present"
