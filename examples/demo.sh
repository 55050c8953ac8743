#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# The README's demo: build the hifes program and observe the shipped task T4
# (a penguin put into a box, the box carried to the shelf). Extra arguments go to `hifes observe`.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/cmake/install-deps.sh"
build="$root/build/demo"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DHIFES_BUILD_TESTS=OFF \
      -DHIFES_WERROR=OFF >/dev/null
cmake --build "$build" --target hifes-cli >/dev/null
exec "$build/examples/hifes" observe "$root/examples/data/t4.csv" "$@"
