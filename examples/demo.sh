#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# The README's demo: build the hifes program, observe a shipped task (T4 unless t1..t4 is given:
# a penguin put into a box, the box carried to the shelf), then reproduce it: the PDDL problem,
# the robot's plan with the fewest actions, and Aero's joint targets for every step; then the
# same from pixels: render the task as RGB-D frames from Aero's head camera, track, observe, plan.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
task=${1:-t4}
case "$task" in t1|t2|t3|t4) ;; *) echo "usage: examples/demo.sh [t1|t2|t3|t4]" >&2; exit 2 ;; esac
bash "$root/cmake/install-deps.sh"
build="$root/build/demo"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DHIFES_BUILD_TESTS=OFF \
      -DHIFES_WERROR=OFF >/dev/null
cmake --build "$build" --target hifes-cli >/dev/null
hifes="$build/examples/hifes"
data="$root/examples/data/$task.csv"
echo "== hifes observe examples/data/$task.csv --svg build/demo/$task-timeline.svg"
"$hifes" observe "$data" --svg "$build/$task-timeline.svg"
echo
echo "== hifes reproduce examples/data/$task.csv --out build/demo/$task --motion"
"$hifes" reproduce "$data" --out "$build/$task" --motion
echo
echo "== from pixels: hifes render $task build/demo/$task-frames, then track, observe, reproduce"
"$hifes" render "$task" "$build/$task-frames"
"$hifes" track "$build/$task-frames" --out "$build/$task-tracked.csv" --svg "$build/$task-detections.svg"
"$hifes" observe "$build/$task-tracked.csv"
"$hifes" reproduce "$build/$task-tracked.csv"
