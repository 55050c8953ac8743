#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Builds and runs the benchmarks (Google Benchmark), the robustness table and the planner's
# limits table (planner_limits.sh).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bash "$root/cmake/install-deps.sh" bench
dir="$root/build/bench"
cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DHIFES_BUILD_BENCHMARKS=ON \
      -DHIFES_BUILD_TESTS=OFF -DHIFES_BUILD_EXAMPLES=ON -DHIFES_CHECK_FRAMES=OFF >/dev/null
cmake --build "$dir" --target hifes_bench_inference hifes_bench_planner hifes_bench_ik hifes_bench_perception hifes_bench_motion hifes_robustness hifes-cli
"$dir/tests/bench/hifes_bench_inference" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true "$@"
"$dir/tests/bench/hifes_bench_planner"
bash "$root/tests/bench/planner_limits.sh" "$dir/examples/hifes"
"$dir/tests/bench/hifes_bench_ik" 10000
"$dir/tests/bench/hifes_bench_motion"
"$dir/tests/bench/hifes_bench_perception"
"$dir/tests/bench/hifes_robustness" 200
