#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Builds the libFuzzer targets with clang and runs each for SECONDS (default 50) from its seed
# corpus (a working copy; the committed corpus is not changed), as many at once as there are
# cores. A crash, a sanitizer report, a timeout or a leak fails the run and leaves the input in
# build/fuzz/artifacts: add it to tests/fuzz/regressions/<target>/ so that the normal test
# suite replays it for ever.
# HIFES_FUZZ_MERGE=1 grows the committed corpus instead: after a clean run, each target merges
# its working copy back into tests/fuzz/corpus/<target> (libFuzzer -merge=1: only inputs with
# new coverage are added). How the committed corpus was grown: docs/style.md.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
secs=${1:-50}
# BUILD: a build configured with clang and -DHIFES_BUILD_FUZZERS=ON (tests/run.sh passes its
# sanitizer build); without it, build/fuzz is configured here.
dir=${2:-"$root/build/fuzz"}
if [ -z "${2:-}" ]; then
  cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug \
        -DHIFES_BUILD_FUZZERS=ON -DHIFES_BUILD_EXAMPLES=OFF >/dev/null
fi
cmake --build "$dir" --target hifes_fuzz_track hifes_fuzz_pddl hifes_fuzz_cli hifes_fuzz_frames hifes_fuzz_script hifes_fuzz_plan
mkdir -p "$dir/artifacts"
# One target at a time on each core (nproc of them at once): the same fuzzing time per target.
fuzz_one() {
  local t=$1 work="$dir/corpus-$1"
  rm -rf "$work" && mkdir -p "$work" && cp "$root/tests/fuzz/corpus/$t"/* "$work"/
  (cd "$dir" && "$dir/tests/fuzz/hifes_fuzz_$t" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 \
      -max_len=4096 -print_final_stats=1 -artifact_prefix="$dir/artifacts/$t-" "$work" 2>"$dir/fuzz-$t.log")
  if [ "${HIFES_FUZZ_MERGE:-0}" = 1 ]; then
    "$dir/tests/fuzz/hifes_fuzz_$t" -merge=1 -timeout=10 -rss_limit_mb=2048 -max_len=4096 \
        "$root/tests/fuzz/corpus/$t" "$work" 2>>"$dir/fuzz-$t.log"
  fi
}
jobs=$(nproc 2>/dev/null || echo 2)
targets=(track pddl cli frames script plan)
failed=()
for ((i = 0; i < ${#targets[@]}; i += jobs)); do
  batch=("${targets[@]:i:jobs}")
  echo "== fuzz ${batch[*]} for ${secs}s each" >&2
  pids=()
  for t in "${batch[@]}"; do fuzz_one "$t" & pids+=($!); done
  for k in "${!pids[@]}"; do
    t=${batch[$k]}
    if wait "${pids[$k]}"; then
      grep -E "stat::number_of_executed_units|cov:" "$dir/fuzz-$t.log" | tail -2 >&2
    else
      tail -40 "$dir/fuzz-$t.log" >&2
      echo "== fuzz $t FAILED; the input is in $dir/artifacts" >&2
      failed+=("$t")
    fi
  done
done
[ ${#failed[@]} -eq 0 ] || { echo "== fuzzing FAILED: ${failed[*]}" >&2; exit 1; }
echo "== fuzzing passed" >&2
