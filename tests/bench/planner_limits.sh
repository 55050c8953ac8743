#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# The planner on problems that used to run away (issue 14): writes each problem, runs
# `hifes plan` (or `hifes reproduce`) under /usr/bin/time and prints one table row per case:
# exit status, wall time, peak memory and the first line of the message. The table in
# docs/planning.md comes from this script. Usage: planner_limits.sh [path/to/hifes]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cli=$(realpath "${1:-$root/build/bench/examples/hifes}")
[ -x "$cli" ] || { echo "planner_limits.sh: no hifes program at $cli (build the hifes-cli target)" >&2; exit 2; }
[ -x /usr/bin/time ] || { echo "planner_limits.sh: needs /usr/bin/time (Debian package 'time')" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
"$cli" reproduce "$root/examples/data/t2.csv" --out tidy >/dev/null  # the tidying domain, as hifes writes it

# The tidying families (hifes's domain): stack of n trays, n/2 tray-dish pairs; numeric or string order.
family() {  # family stack|pairs N ORDER(num|str) ARMS(1|2)
  python3 - "$@" <<'EOF'
import sys
fam, n, order, arms = sys.argv[1], int(sys.argv[2]), sys.argv[3], int(sys.argv[4])
arm = ["arm"] if arms == 1 else ["left-arm", "right-arm"]
items, init, goal = [], [f"(robot-at aero table)"] + [f"(free {a})" for a in arm], []
def item(x, tray):
    items.append(x); init.extend([f"(at {x} table)", f"(clear {x})", f"(liftable {x})"])
    if tray: init.extend([f"(as-mat {x})", f"(as-tray {x})"])
if fam == "stack":
    for i in range(n):
        item(f"dish{i}", True); goal.append("(at dish0 shelf)" if i == 0 else f"(on dish{i} dish{i-1})")
else:
    for i in range(n // 2):
        item(f"tray{i}", True); item(f"dish{i}", False); goal += [f"(on dish{i} tray{i})", f"(at tray{i} shelf)"]
if order == "str": items.sort(); init.sort(); goal.sort()
print(f"(define (problem {fam}-{n}) (:domain hifes-tidy)\n (:objects aero - robot {' '.join(arm)} - arm table shelf - place {' '.join(items)} - item)\n (:init {' '.join(init)})\n (:goal (and {' '.join(goal)})))")
EOF
}
objects() { local s=""; for ((i = 0; i < $1; ++i)); do s+=" o$i"; done; echo "$s - obj"; }
params() { local s=""; for ((i = 0; i < $1; ++i)); do s+=" ?x$i"; done; echo "$s - obj"; }
domain() { printf '(define (domain d) (:requirements :strips :typing) (:types obj)\n  (:predicates (p ?a - obj) (q ?a - obj ?b - obj) (link ?a - obj ?b - obj) (done))\n%s)\n' "$1"; }

family stack 14 num 1 >stack14-num.pddl
family stack 14 str 1 >stack14-str.pddl
family stack 32 str 2 >stack32-str-2h.pddl
family pairs 16 str 1 >pairs16.pddl
family pairs 32 str 1 >pairs32.pddl
family pairs 64 str 1 >pairs64.pddl
domain "  (:action a :parameters ($(params 8))
    :precondition (and (link ?x0 ?x1) (link ?x7 ?x7))
    :effect (and (p ?x0)))" >eight.pddl
links=""; for ((i = 0; i < 20; ++i)); do links+=" (link o$i o$(((i + 1) % 20)))"; done
echo "(define (problem x) (:domain d) (:objects $(objects 20)) (:init $links) (:goal (and (done))))" >eight-problem.pddl
adds=""; for ((i = 0; i < 12; ++i)); do adds+=" (q ?x$((i % 4)) ?x$(((i + 1) % 4)))"; done
domain "  (:action b :parameters ($(params 4)) :precondition (and) :effect (and $adds))" >twelve.pddl
echo "(define (problem x) (:domain d) (:objects $(objects 37)) (:init) (:goal (and (done))))" >twelve-problem.pddl
domain "  (:action c :parameters ($(params 25000)) :precondition (and (p ?x0)) :effect (and (done)))" >wide.pddl
echo "(define (problem x) (:domain d) (:objects o0 - obj) (:init (p o0)) (:goal (and (done))))" >wide-1.pddl
echo "(define (problem x) (:domain d) (:objects $(objects 2)) (:init (p o0)) (:goal (and (done))))" >wide-2.pddl
domain "  (:action a :parameters (?x - obj ?y - obj) :precondition (and (link ?x ?y) (p ?x)) :effect (and (p ?y) (not (p ?x))))" >chain.pddl
chain=""; for ((i = 0; i + 1 < 2000; ++i)); do chain+=" (link o$i o$((i + 1)))"; done
echo "(define (problem x) (:domain d) (:objects $(objects 2000)) (:init (p o0) $chain) (:goal (and (p o1999))))" >chain-problem.pddl
cat >toggles.pddl <<'EOF'
(define (domain toggles) (:requirements :strips :typing) (:types toggle) (:predicates (on ?t - toggle) (off ?t - toggle))
  (:action flip-on :parameters (?t - toggle) :precondition (and (off ?t)) :effect (and (on ?t) (not (off ?t))))
  (:action flip-off :parameters (?t - toggle) :precondition (and (on ?t)) :effect (and (off ?t) (not (on ?t)))))
EOF
objs=""; init=""; goal=""
for ((i = 0; i < 20; ++i)); do objs+=" t$i"; init+=" (off t$i)"; goal+=" (on t$i) (off t$i)"; done
echo "(define (problem x) (:domain toggles) (:objects $objs - toggle) (:init $init) (:goal (and $goal)))" >toggles-problem.pddl
# A generated demonstration: 14 dishes stacked bottom up, the stack carried to the shelf.
{
  echo "# hifes-script 1"; echo "duration 50"; echo "rate 10"; echo "view -0.5 -1.5 0.3 1.5 2.0 2.0"
  echo "place table 0.25 -1.20 0.65 0.95 1.20 0.95"; echo "place shelf 0.30 1.25 0.95 0.95 1.85 1.30"
  for ((i = 0; i < 14; ++i)); do echo "object dish$i dish 0.05 0.02 0.55 $(python3 -c "print(round(-1.05 + 0.15 * $i, 2))") 0.66"; done
  for ((i = 1; i < 14; ++i)); do echo "put-on $((i * 3 - 2)) 2.5 dish$i dish$((i - 1))"; done
  echo "move 41 6 dish0 0.60 1.55 1.00"
} >stack14.script
"$cli" simulate stack14.script --seed 1 --out stack14.csv

row() {  # row NAME EXPECTED-EXIT COMMAND...
  local name=$1 want=$2
  shift 2
  local status=0
  /usr/bin/time -f "%e %M" -o time.txt "$@" >out.txt 2>err.txt || status=$?
  read -r secs kib < <(tail -n 1 time.txt)  # a first line says "Command exited with non-zero status"
  local msg
  msg=$( (grep -m1 -E "^hifes|^[a-z0-9.-]+:[0-9]+:[0-9]+:" err.txt || grep -m1 "actions" err.txt || true) | cut -c1-110)
  [ -n "$msg" ] || msg="$(wc -l <out.txt) plan steps"
  printf '| %s | %s%s | %s s | %s MiB | %s |\n' "$name" "$status" "$([ "$status" = "$want" ] || echo " (expected $want)")" "$secs" "$((kib / 1024))" "$msg"
}
echo "| case | exit | time | peak memory | message |"
echo "|---|---|---|---|---|"
row "stack of 14 trays, numeric order" 0 "$cli" plan tidy/domain.pddl stack14-num.pddl
row "stack of 14 trays, string order" 0 "$cli" plan tidy/domain.pddl stack14-str.pddl
row "stack of 32 trays, two hands" 0 "$cli" plan tidy/domain.pddl stack32-str-2h.pddl
row "8 tray-dish pairs" 0 "$cli" plan tidy/domain.pddl pairs16.pddl
row "16 tray-dish pairs" 0 "$cli" plan tidy/domain.pddl pairs32.pddl
row "32 tray-dish pairs" 0 "$cli" plan tidy/domain.pddl pairs64.pddl
row "reproduce: generated stack of 14" 0 "$cli" reproduce stack14.csv
row "8 parameters over 20 objects" 2 "$cli" plan eight.pddl eight-problem.pddl
row "4 parameters, 12 adds, 37 objects" 2 "$cli" plan twelve.pddl twelve-problem.pddl
row "25,000 parameters, 1 object" 0 "$cli" plan wide.pddl wide-1.pddl
row "25,000 parameters, 2 objects" 2 "$cli" plan wide.pddl wide-2.pddl
row "2,000 objects, chain of 1,999 facts" 0 "$cli" plan chain.pddl chain-problem.pddl
row "20 toggles, both values at once" 1 "$cli" plan toggles.pddl toggles-problem.pddl
row "search budget: 16 pairs, --time-limit 0.00001" 2 "$cli" plan tidy/domain.pddl pairs32.pddl --time-limit 0.00001
