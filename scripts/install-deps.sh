#!/usr/bin/env bash
# Installs, from Debian 12's packages, whatever hoil's build, tests, benchmarks and examples need
# and this machine lacks. Needs root (apt-get); does nothing when everything is there.
set -euo pipefail

packages=(
  g++ cmake make            # the toolchain
  clang libclang-rt-14-dev  # the fuzz targets (tests/fuzz): clang 14 and its libFuzzer and sanitizer runtimes
  libeigen3-dev             # Eigen 3.4
  libmujoco-dev             # MuJoCo 2.2
  libqhull-dev libgl-dev    # named by Debian's MuJoCo CMake config (include dir, OpenGL)
  libbenchmark-dev          # Google Benchmark, for benchmarks/
  libhdf5-dev pkgconf       # demonstration datasets (HDF5, found through pkg-config)
  libcli11-dev              # command lines of the examples
  nlohmann-json3-dev        # the examples' summary.json
  python3-matplotlib python3-numpy  # examples/sweep: the plots of a sweep (Debian's /usr/bin/python3)
  python3-h5py                      # examples/sweep: the t-SNE reads the dataset files
  libopenmpi-dev openmpi-bin        # optional MPI transport (hoil::mpi) and its tests under mpiexec
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: need root to install packages (run as root or with sudo)" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
