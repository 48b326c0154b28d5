#!/usr/bin/env bash
# Installs every Debian package flowarrest needs. Idempotent: packages already present are not
# touched, and apt is only called when something is missing. Needs root (or sudo) the first time.
set -euo pipefail

packages=(
    build-essential cmake pkg-config
    libeigen3-dev libgsl-dev libnlopt-dev libnlopt-cxx-dev
    libboost-program-options-dev libhdf5-dev hdf5-tools
    libgtest-dev gnuplot-nox
    python3-scipy python3-numpy
)

missing=()
for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$p")
    fi
done

if [ ${#missing[@]} -eq 0 ]; then
    echo "setup: all ${#packages[@]} packages present" >&2
    exit 0
fi

echo "setup: installing ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
