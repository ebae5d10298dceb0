#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine: installs what is missing, builds everything
# (release, -O3 -march=native) and runs every test; then builds the tests with AddressSanitizer
# and UndefinedBehaviorSanitizer and runs them again; then, with clang, compiles every header and
# runs each file loader's fuzz target for a minute. Any failure stops it with a non-zero exit.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${HOIL_JOBS:-$(nproc)}

# Each stage's title, and when the next begins, how long it took: CI must end within 90 minutes.
stage_name="" stage_start=$SECONDS
stage() {
  [[ -n $stage_name ]] && echo "== $stage_name took $((SECONDS - stage_start)) s (all stages so far: $SECONDS s)"
  stage_name=$1 stage_start=$SECONDS
  [[ -n $stage_name ]] && echo "== $stage_name"
  return 0
}

stage "dependencies"
bash scripts/install-deps.sh

stage "release build: tests, benchmarks, examples"
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS="-march=native"
cmake --build build/release -j "$jobs"
ctest --test-dir build/release -j "$jobs" --output-on-failure --timeout 900

stage "sanitizer build: tests under AddressSanitizer and UndefinedBehaviorSanitizer"
cmake -S . -B build/sanitize -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-g -O1" \
  -DHOIL_SANITIZE=address,undefined -DHOIL_BUILD_BENCHMARKS=OFF -DHOIL_BUILD_EXAMPLES=OFF
cmake --build build/sanitize -j "$jobs"
# Compile-only checks (headers, compile-fail, the installed package) ran in the release tree.
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build/sanitize -j "$jobs" --output-on-failure --timeout 1800 \
  -E '^(headers_compile_alone|compile_fail_.*|package_.*)$'

stage "fuzz build: clang compiles every header; each loader's libFuzzer target runs for 60 s"
# HOIL_FUZZ_SECONDS per target, two at a time on two cores (about 5 minutes in all). A crash, a
# sanitizer report or an exception other than hoil::error fails the test and saves the input in
# build/fuzz/tests/fuzz/artifacts/.
CC=clang CXX=clang++ cmake -S . -B build/fuzz -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-g -O1" \
  -DHOIL_BUILD_FUZZERS=ON -DHOIL_FUZZ_SECONDS=60 -DHOIL_BUILD_BENCHMARKS=OFF -DHOIL_BUILD_EXAMPLES=OFF
cmake --build build/fuzz -j "$jobs" --target hoil_header_units hoil_fuzz_archive hoil_fuzz_parameters \
  hoil_fuzz_dataset hoil_fuzz_dataset_structure hoil_fuzz_dataset_hdf5 hoil_fuzz_checkpoint
UBSAN_OPTIONS=print_stacktrace=1 ctest --test-dir build/fuzz -L fuzz -j "$jobs" --output-on-failure
stage ""
