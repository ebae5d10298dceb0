#!/usr/bin/env bash
# The main example on a fresh Debian 12 machine: installs what is missing, builds (release,
# -O3 -march=native) and runs it. Until the Hopper HOIL demo exists, the main example is the
# density-ratio demo: a discriminator trained as IWRE trains D1, checked against the closed form.
# Extra arguments go to the example (try --help).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${HOIL_JOBS:-$(nproc)}

bash scripts/install-deps.sh
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS="-march=native"
cmake --build build/release -j "$jobs" --target hoil-density-ratio-demo
build/release/examples/hoil-density-ratio-demo --out out/density_ratio_demo "$@"
