#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: installs what is missing, builds (release,
# -O3 -march=native) and runs the HOIL process on Hopper with IWRE and with GAIL, then prints the
# comparison table (expert, pi_1, GAIL, IWRE, query ratio, wall time) and draws the learning
# curves. hoil-mujoco trains the expert (PPO, full observation, 2M steps), records 20
# demonstrations, trains pi_1 (GAIL on O_E, a quarter of pi_2's steps) and records 20 episodes of
# initial data once, in out/demo/hopper; the second learner reuses them. A 5-minute build, then
# about 6 minutes of training on this 2-core machine.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${HOIL_JOBS:-$(nproc)}

bash scripts/install-deps.sh
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS="-march=native"
cmake --build build/release -j "$jobs" --target hoil-mujoco hoil-compare
for algo in iwre gail; do
  # hoil-mujoco refuses to write over a finished run: run the demo again, and it keeps what it has.
  if [[ -f out/demo/hopper/$algo-1/summary.json ]]; then
    echo "demo: out/demo/hopper/$algo-1 has finished already; kept (remove it to train it again)"
    continue
  fi
  build/release/examples/hoil-mujoco --task Hopper --algo "$algo" --seed 1 --out "out/demo/hopper/$algo-1" \
    --work out/demo/hopper
done
build/release/examples/hoil-compare out/demo/hopper --csv out/demo/hopper/comparison.csv --plot out/demo/hopper/curves.svg
echo "demo: runs in out/demo/hopper/{iwre-1,gail-1} (metrics.csv, summary.json, policy); table in comparison.csv, curves in curves.svg"
