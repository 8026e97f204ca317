#!/usr/bin/env bash
# Installs knudsen's build and run dependencies from Debian 12's archive (as root, or via sudo).
# Does nothing, quickly, when everything is already installed.
set -euo pipefail

packages=(
  build-essential cmake pkg-config     # compiler and build system
  libsundials-dev                      # KINSOL (Newton) and CVODES for the BVP solver
  libhdf5-dev                          # md run files (serial HDF5)
  doctest-dev                          # unit tests
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libfmt-dev   # CLI, scenes, JSON, formatting
  libgsl-dev libeigen3-dev             # GSL: md standard errors, the temperature-jump fit, the layer detector
  libbenchmark-dev                     # bench/
  libopenmpi-dev openmpi-bin           # optional: knudsen md --replicas and knudsen study over MPI ranks
  python3 python3-numpy python3-matplotlib   # figures (PNG)
  python3-scipy                        # bench/: scipy's solve_bvp, the peer the BVP solver is timed against
  python3-dev pybind11-dev python3-pybind11   # the Python module (python/)
  python3-pytest python3-pandas        # its tests (pytest; profiles given as DataFrames)
)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} dependencies are installed"
  exit 0
fi

sudo=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo > /dev/null; then
    sudo=(sudo)
  else
    echo "install-deps: missing packages (${missing[*]}); run this script as root" >&2
    exit 1
  fi
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -q
"${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
