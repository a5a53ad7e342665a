#!/bin/bash
# Debian packages for building YADE 2025.2.0 (minimal configuration) and for the
# project's Python side (one interpreter, /usr/bin/python3, for YADE and the
# analysis; python3-mpi4py because `yade --test` imports yade.mpy).  Idempotent: apt is called only when something is missing.
set -euo pipefail
packages=(
    build-essential cmake ccache pkg-config
    libboost-all-dev libeigen3-dev libbz2-dev zlib1g-dev
    python3-dev python3-numpy python3-mpmath python3-ipython python3-matplotlib
    python3-pygraphviz python3-xlib python3-sphinx python3-tk python3-minieigen
    python3-mpi4py python3-scipy python3-pandas python3-pytest
)
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
    echo "install-deps: installing ${missing[*]}" >&2
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi
