#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: installs what is missing, builds (release,
# -O3 -march=native) and runs the most complete pipeline that exists so far (the HOIL demo on
# Hopper comes with the learner): a PPO expert trained on Hopper's full observation for 500k
# steps, then rolled out into 20 demonstration episodes with both views (HDF5, Minari layout).
# Outputs go to out/demo/. About a minute on this 2-core machine.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${HOIL_JOBS:-$(nproc)}

bash scripts/install-deps.sh
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS="-march=native"
cmake --build build/release -j "$jobs" --target hoil-expert hoil-collect
build/release/examples/hoil-expert --task Hopper --steps 500000 --eval-every 100000 --seed 1 --out out/demo/expert
build/release/examples/hoil-collect --task Hopper --policy out/demo/expert/policy --episodes 20 --seed 2 \
  --out out/demo/hopper-demonstrations.h5
echo "demo: expert in out/demo/expert (metrics.csv, summary.json), demonstrations in out/demo/hopper-demonstrations.h5"
