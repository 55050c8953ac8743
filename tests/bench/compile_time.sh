#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Times the compile (to an object file, -O2, C++17) of small translation units that use hifes,
# beside <Eigen/Dense> alone, for each compiler found: the budget of issue 16 (read + observe
# <= 3 s, the whole pipeline <= 6 s, on an idle machine of the CI kind), header-only and in the
# compiled mode (include/hifes/detail/extern_template.hpp). Each unit is compiled
# RUNS times (default 3) and the fastest is reported, in seconds; peak memory in MiB.
#
#   tests/bench/compile_time.sh [RUNS]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
runs=${1:-3}
[ -x /usr/bin/time ] || { echo "compile_time.sh: needs /usr/bin/time (Debian package 'time')" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

cat >"$tmp/eigen.cpp" <<'CPP'
#include <Eigen/Dense>
int main() { return 0; }
CPP
cat >"$tmp/include.cpp" <<'CPP'
#include <hifes/hifes.hpp>
int main() { return 0; }
CPP
cat >"$tmp/observe.cpp" <<'CPP'
#include <hifes/infer/observe.hpp>
#include <hifes/track/io.hpp>
#include <iostream>
int main(int argc, char** argv) {
  const auto seq = hifes::read_track_file(argc > 1 ? argv[1] : "t.csv");
  const auto r = hifes::observe(seq);
  for (const auto& g : r.goal_strings()) std::cout << g << '\n';
  return 0;
}
CPP
cat >"$tmp/instantiations.cpp" <<'CPP'
#define HIFES_INSTANTIATE_TEMPLATES
#include <hifes/hifes.hpp>
CPP
cat >"$tmp/pipeline.cpp" <<'CPP'
#include <hifes/motion/aero.hpp>
#include <hifes/motion/ik.hpp>
#include <hifes/reproduce.hpp>
#include <hifes/track/io.hpp>
#include <iostream>
int main(int argc, char** argv) {
  hifes::PipelineOptions opt;
  opt.motion = true;
  const auto r = hifes::reproduce(hifes::read_track_file(argc > 1 ? argv[1] : "t.csv"), opt);
  for (const auto& s : r.steps()) std::cout << s << '\n';
  const auto arm = hifes::aero_arm(hifes::Arm::Right, hifes::Tip::Grasp);
  const auto ik = hifes::solve_ik(arm, arm.forward(Eigen::VectorXd::Constant(8, 0.1)), Eigen::VectorXd::Zero(8));
  return ik.ok() && r.planned() ? 0 : 1;
}
CPP

echo "| unit | compiler | seconds (best of $runs) | peak MiB |"
echo "|---|---|---|---|"
for cxx in g++ clang++; do
  command -v "$cxx" >/dev/null || continue
  # A unit with "+compiled" is compiled in the compiled mode (-DHIFES_EXTERN_TEMPLATES, as linking
  # hifes::compiled gives); "instantiations" is that library's one unit, compiled once.
  for unit in eigen include observe pipeline observe+compiled pipeline+compiled instantiations; do
    best="" mib=""
    src=${unit%+compiled} flags=()
    [ "$src" != "$unit" ] && flags=(-DHIFES_EXTERN_TEMPLATES)
    for ((i = 0; i < runs; ++i)); do
      /usr/bin/time -f '%e %M' -o "$tmp/time" "$cxx" -std=c++17 -O2 -I"$root/include" -isystem /usr/include/eigen3 \
        "${flags[@]}" -c "$tmp/$src.cpp" -o "$tmp/$src.o"
      read -r secs kib < <(tail -n 1 "$tmp/time")
      if [ -z "$best" ] || awk -v a="$secs" -v b="$best" 'BEGIN { exit !(a < b) }'; then best=$secs mib=$((kib / 1024)); fi
    done
    case $unit in
      eigen) what="\`<Eigen/Dense>\` alone" ;;
      include) what="\`<hifes/hifes.hpp>\` (every stage), nothing used" ;;
      observe) what="read a track + \`observe()\`" ;;
      pipeline) what="\`reproduce()\` with motion + IK (the pipeline)" ;;
      observe+compiled) what="read a track + \`observe()\`, compiled mode" ;;
      pipeline+compiled) what="the pipeline, compiled mode" ;;
      instantiations) what="hifes::compiled's unit (once per build)" ;;
    esac
    echo "| $what | $cxx | $best | $mib |"
  done
done
