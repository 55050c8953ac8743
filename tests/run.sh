#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# The README's test command, and what CI runs: installs what is missing, then builds and runs
# the whole suite twice: g++ with warnings as errors, and clang with warnings as errors plus the
# address and undefined-behaviour sanitizers. The ctest suites include the header
# self-containment check, the README example, the examples and the three consumer projects.
# Then the six fuzz targets, built in the sanitizer build, run for 15 s each from their
# committed corpus (HIFES_FUZZ_SECONDS), one per core. Before all, the format check (tests/format.sh).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/cmake/install-deps.sh" test
# Formatting first: it takes a second and needs no build.
bash "$root/tests/format.sh"
jobs=$(nproc 2>/dev/null || echo 2)
run() {  # name, then cmake options
  local name=$1; shift
  local dir="$root/build/ci-$name"
  local t0=$SECONDS
  echo "== $name: configure" >&2
  cmake -S "$root" -B "$dir" -G Ninja "$@" >/dev/null
  echo "== $name: build" >&2
  cmake --build "$dir" -j "$jobs"
  local t1=$SECONDS
  echo "== $name: test" >&2
  (cd "$dir" && ctest -j "$jobs" --output-on-failure --timeout 600)
  echo "== $name: built in $((t1 - t0)) s, tested in $((SECONDS - t1)) s" >&2
}
# Release at -O2 rather than CMake's -O3: the same optimised code paths, a fifth less compile.
# The numbered examples link the compiled mode in both builds (the same template definitions,
# instantiated once in hifes::compiled); header-only, each compiler compiles the README's
# example, the consumer projects and (here) the comparison of the two modes.
run gcc -DCMAKE_CXX_COMPILER=g++ -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" \
    -DHIFES_EXAMPLES_COMPILED=ON
# Under the sanitizers the seed sweeps (rendered T1-T4, arm motions) run 3 seeds each and the
# sampling tests (IK targets, place positions, the planner's renamings, the cache tests' hostile
# streams) 3/20 of their samples, the planner's 32-object families 4 of their 16 settings; the
# Release run above runs them all.
export HIFES_SWEEP_SEEDS=3
# lld, where installed, links the sanitizer build's two dozen programs in about half the time.
lld=()
if command -v ld.lld >/dev/null 2>&1; then lld=(-DCMAKE_EXE_LINKER_FLAGS=-fuse-ld=lld); fi
# Line tables only, not full debug information: a sanitizer report still names file and line,
# and the build is an eighth shorter.
# The comparison of the two modes runs above only: 60 s less compiling. The README's example links
# the compiled mode here (header-only above), and the test files whose cases run hifes::compiled's
# code or the program are compiled at -O0 (tests/CMakeLists.txt): 29 core-seconds less compiling,
# and the first such batch 17.8 s instead of 39.5 s (docs/style.md).
run clang-asan -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug -DHIFES_SANITIZE=ON \
    -DCMAKE_CXX_FLAGS="-O1" -DCMAKE_CXX_FLAGS_DEBUG="-gline-tables-only" -DHIFES_HEADER_CHECK=OFF \
    -DHIFES_BUILD_FUZZERS=ON -DHIFES_EXAMPLES_COMPILED=ON -DHIFES_MODE_CHECK=OFF \
    -DHIFES_README_EXAMPLE_COMPILED=ON -DHIFES_TESTS_LIGHT_OPTIONS=-O0 "${lld[@]}"
unset HIFES_SWEEP_SEEDS
# The fuzz targets (libFuzzer, built above with the sanitizers), 15 s each, one per core; a
# finding fails CI. Each starts from its committed corpus (tests/fuzz/corpus, grown by longer
# runs), whose replay alone covers more edges than 30 s from the corpus before did (docs/style.md).
t0=$SECONDS
bash "$root/tests/fuzz/run.sh" "${HIFES_FUZZ_SECONDS:-15}" "$root/build/ci-clang-asan"
echo "== fuzzing: $((SECONDS - t0)) s" >&2
echo "== all suites passed in $SECONDS s" >&2
