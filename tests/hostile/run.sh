#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Runs the command-line program on hostile inputs (every case of issue 15, and more) and checks
# each outcome: the documented exit code, a message that says where (a regular expression on
# the first line of standard error), and no signal. Prints one table row per case.
#
#   tests/hostile/run.sh CLI              check (the test suite runs this under both compilers
#                                         and the sanitizers; a case over 60 s is a failure)
#   tests/hostile/run.sh CLI --measure    also time each case and take its peak memory with
#                                         /usr/bin/time, and fail one over 2 s or 512 MiB
#                                         (the table in docs/reliability.md; run it by hand)
set -u
cli=$1
measure=${2:-}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
data="$root/examples/data"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
count=0
STDIN=/dev/null
STDOUT=

if [ -n "$measure" ] && [ ! -x /usr/bin/time ]; then
  echo "run.sh --measure needs /usr/bin/time (Debian package 'time')" >&2
  exit 2
fi

# check NAME CODE REGEX ARGS...: runs "$cli ARGS..." with STDIN (default /dev/null) and, if set,
# STDOUT; expects exit CODE and REGEX (grep -E) on standard error's first line ('' for none).
check() {
  local name=$1 want=$2 regex=$3
  shift 3
  local out=${STDOUT:-$tmp/out}
  count=$((count + 1))
  local code secs="" mib=""
  if [ -n "$measure" ]; then
    /usr/bin/time -f '%e %M' -o "$tmp/time" timeout 60 "$cli" "$@" <"$STDIN" >"$out" 2>"$tmp/err"
    code=$?
    # The last line is "SECONDS KIB"; a line before it may say "Command exited with non-zero
    # status N" or "Command terminated by signal N".
    local kib=""
    read -r secs kib < <(tail -n 1 "$tmp/time") || true
    [ -n "$kib" ] && mib=$((kib / 1024))
    if grep -q "terminated by signal" "$tmp/time"; then code=$((128 + $(grep -o 'signal [0-9]*' "$tmp/time" | cut -d' ' -f2))); fi
  else
    timeout 60 "$cli" "$@" <"$STDIN" >"$out" 2>"$tmp/err"
    code=$?
  fi
  local msg
  msg=$(head -1 "$tmp/err" | cut -c1-110 | sed "s|$tmp/||g; s|$root/||g; s/|/\\\\|/g")
  local verdict=ok
  if [ "$code" -ge 124 ]; then verdict="FAILED: signal or timeout (status $code)"
  elif [ "$code" != "$want" ]; then verdict="FAILED: exit $code, expected $want"
  elif [ -n "$regex" ] && ! head -1 "$tmp/err" | grep -Eq -- "$regex"; then verdict="FAILED: message does not match /$regex/"
  elif grep -q "internal error\|hifes::" "$tmp/err"; then verdict="FAILED: internal error or a function name in the message"
  elif [ -n "$measure" ]; then
    if awk -v s="${secs:-99}" 'BEGIN { exit !(s > 2.0) }'; then verdict="FAILED: over 2 s"
    elif [ "${mib:-9999}" -gt 512 ]; then verdict="FAILED: over 512 MiB"; fi
  fi
  [ "$verdict" = ok ] || fails=$((fails + 1))
  if [ -n "$measure" ]; then
    # <code> with entities, not backticks: Doxygen reads "<stdin>" in a code span as a tag.
    printf '| %s | %s | %s | %s | <code>%s</code> | %s |\n' "$name" "$code" "$secs" "$mib" \
      "$(printf '%s' "$msg" | sed 's/&/\&amp;/g; s/</\&lt;/g; s/>/\&gt;/g')" "$verdict"
  else
    printf '| %s | %s | `%s` | %s |\n' "$name" "$code" "$msg" "$verdict"
  fi
  STDIN=/dev/null
  STDOUT=
}

# ---- inputs ---------------------------------------------------------------------------------
t="$tmp/in"
mkdir -p "$t/dir"
: >"$t/empty"
track_header='# hifes-track 1
time,object,recognized,x,y,z'
two_frames() { # two_frames T1: a cup and a box at t=0 and at T1
  printf '%s\n0,cup,1,0.5,0,0.75\n0,box,1,0.7,0,0.76\n%s,cup,1,0.5,0,0.75\n%s,box,1,0.7,0,0.76\n' "$track_header" "$1" "$1"
}
two_frames 1e12 >"$t/span-1e12.csv"
two_frames 1e308 >"$t/span-1e308.csv"
script_head='# hifes-script 1
duration 10
rate 15
view 0 -1 0 2 2 2
place table 0 -1 0.6 1.5 1 0.9'
printf '%s\nobject cup cup 0.04 0.1 0.5 0 0.75\nobject box box 0.09 0.12 0.8 0 0.76\n' "$script_head" >"$t/objs.txt"
{ cat "$t/objs.txt"; echo "put-into 1 2 box box"; } >"$t/into-itself.script"
{ cat "$t/objs.txt"; echo "put-on 1 2 cup box"; echo "put-on 4 2 box cup"; echo "move 7 2 cup 0.5 0.5 0.75"; } >"$t/onto-each-other.script"
{ cat "$t/objs.txt"; echo "frame-out 8 6"; } >"$t/frame-out-reversed.script"
{ cat "$t/objs.txt"; echo "move 12 2 cup 0.5 0.5 0.75"; } >"$t/after-end.script"
{ cat "$t/objs.txt"; echo "move 1 2 mug 0.5 0.5 0.75"; } >"$t/unknown-object.script"
{ cat "$t/objs.txt"; echo "object cup dish 0.1 0.02 0.3 0 0.72"; } >"$t/object-twice.script"
printf '# hifes-script 1\nduration 100000\nrate 1000\nview 0 -1 0 2 2 2\nobject cup cup 0.04 0.1 0.5 0 0.75\n' >"$t/long-fast.script"
sed 's/^object cup cup/object red-cup cup/; s/^object box box/object red-box box/' "$t/objs.txt" >"$t/same-colour.script"
head -c 60000000 /dev/zero | tr '\0' 'a' >"$t/long-line"
{ printf '(define (domain d) (:requirements :typing) (:types a - b b - a)\n'; printf ' (:predicates (p ?x - a)) (:action go :parameters (?x - a) :precondition (p ?x) :effect (not (p ?x))))\n'; } >"$t/cyclic-types.pddl"
printf '(define (problem p) (:domain d) (:objects x - a) (:init (p x)) (:goal (not (p x))))\n' >"$t/cyclic-problem.pddl"
{ echo '# hifes-track 1'; echo '# param d_near 0.1'; echo '# param d_near 0.2'; echo 'time,object,recognized,x,y,z'; echo '0,cup,1,0,0,0'; } >"$t/param-twice.csv"
{ printf '%s\n' "$track_header" | sed '1a # place cup 0 0 0 1 1 1'; echo '0,cup,1,0.5,0.5,0.5'; } >"$t/place-like-object.csv"
{ printf '%s\n' "$track_header"; printf '0,cup,1,0.%s,0,0\n' "$(printf '5%.0s' $(seq 1 200))"; } >"$t/long-decimal.csv"
printf '%s\n0,c\x1b[31mup,1,0,0,0\n' "$track_header" >"$t/escape.csv"
printf '%s\n0,cup,1,0,0,0\n0,cup\x00,1,0,0,0\n' "$track_header" >"$t/nul.csv"
# A track of more objects than the inference takes pairs of (1449 objects, 1,049,076 pairs).
awk 'BEGIN { print "# hifes-track 1"; print "time,object,recognized,x,y,z";
           for (n = 0; n < 3; ++n) for (o = 0; o < 1449; ++o) printf "%.4f,o%d,0,,,\n", n / 30, o }' >"$t/too-many-pairs.csv"

# Frame directories: the shipped render of T1 at a small size, then broken copies.
"$cli" render t1 "$t/frames" --size 64x48 --no-noise >/dev/null 2>&1 || echo "cannot render the frame directory" >&2
cp -r "$t/frames" "$t/frames-unit"
sed -i '0,/^0 /s/^\(0 [^ ]* [^ ]*\)$/\1 0 0 1 2 0 0 0/' "$t/frames-unit/frames.txt"
cp -r "$t/frames" "$t/frames-trailing"
first_ppm=$(ls "$t/frames-trailing"/*.ppm | head -1)
printf 'junk' >>"$first_ppm"
cp -r "$t/frames" "$t/frames-models"
model=$(grep -m1 '^object ' "$t/frames-models/objects.txt" | cut -d' ' -f3-)
awk -v m="$model" 'BEGIN { for (i = 0; i < 2000; ++i) print "object m" i " " m }' >>"$t/frames-models/objects.txt"
cp -r "$t/frames" "$t/frames-place"
grep '^place ' "$t/frames-place/objects.txt" | head -1 >>"$t/frames-place/objects.txt"
"$cli" reproduce "$data/t2.csv" --out "$t/t2" >/dev/null 2>&1 || echo "cannot write the T2 problem" >&2
# One 8192 x 8192 frame: its header is refused before the raster is read, so only --measure
# writes the whole 192 MiB raster (the outcome is the same; the check run stays small).
cp -r "$t/frames" "$t/frames-huge"
find "$t/frames-huge" -name '0*.p?m' ! -name '000000.p?m' -delete
{ grep '^#' "$t/frames-huge/frames.txt"; grep -m1 -v '^#' "$t/frames-huge/frames.txt"; } >"$t/frames-huge/f" && mv "$t/frames-huge/f" "$t/frames-huge/frames.txt"
printf 'P6\n8192 8192\n255\n' >"$t/frames-huge/000000.ppm"
printf 'P5\n8192 8192\n65535\n' >"$t/frames-huge/000000.pgm"
if [ -n "$measure" ]; then
  head -c $((8192 * 8192 * 3)) /dev/zero >>"$t/frames-huge/000000.ppm"
  head -c $((8192 * 8192 * 2)) /dev/zero >>"$t/frames-huge/000000.pgm"
fi

cp -r "$t/frames" "$t/frames-size"
sed -i 's/^width 64$/width 80/' "$t/frames-size/camera.txt"
cp -r "$t/frames" "$t/frames-dir"
rm "$t/frames-dir/frames.txt" && mkdir "$t/frames-dir/frames.txt"
cp -r "$t/frames" "$t/frames-zero"
rm "$t/frames-zero/frames.txt" && ln -s /dev/zero "$t/frames-zero/frames.txt"
cp -r "$t/frames" "$t/frames-line"
cp "$t/long-line" "$t/frames-line/frames.txt"
# Objects named like hifes's own PDDL symbols: the robot, its arm, its two arms.
sed 's/,dish-green,/,aero,/; s/,dish-orange,/,arm,/' "$data/t2.csv" >"$t/aero-arm.csv"
sed 's/,dish-green,/,left-arm,/; s/,dish-orange,/,right-arm,/' "$data/t2.csv" >"$t/two-arms.csv"
# A domain whose one action has 8 parameters over 20 objects: beyond GroundingLimits::max_bindings.
printf '(define (domain d) (:requirements :strips :typing) (:types obj)\n  (:predicates (link ?a - obj ?b - obj) (done))\n  (:action a :parameters (?x0 ?x1 ?x2 ?x3 ?x4 ?x5 ?x6 ?x7 - obj) :precondition (and (link ?x7 ?x7)) :effect (and (done))))\n' >"$t/eight.pddl"
printf '(define (problem x) (:domain d) (:objects %s - obj) (:init (link o0 o1)) (:goal (and (done))))\n' "$(echo o{0..19})" >"$t/eight-problem.pddl"
printf '(define (domain toggles) (:requirements :strips :typing) (:types toggle) (:predicates (on ?t - toggle) (off ?t - toggle))\n  (:action flip-on :parameters (?t - toggle) :precondition (and (off ?t)) :effect (and (on ?t) (not (off ?t))))\n  (:action flip-off :parameters (?t - toggle) :precondition (and (on ?t)) :effect (and (off ?t) (not (on ?t)))))\n' >"$t/toggles.pddl"
printf '(define (problem p) (:domain toggles) (:objects a b - toggle) (:init (off a) (off b))\n  (:goal (and (on a) (off a))))\n' >"$t/both.pddl"
printf '(define (problem p) (:domain toggles) (:objects a b - toggle) (:init (off a) (off b))\n  (:goal (and (on a) (on b))))\n' >"$t/one.pddl"
printf '(flip-on a)\n' >"$t/wrong-plan.txt"
printf '(define (problem p) (:domain toggles) (:objects a - toggle) (:objects b - toggle) (:init (off a))\n  (:goal (and (on a))))\n' >"$t/two-objects-sections.pddl"

# ---- cases ----------------------------------------------------------------------------------
echo "| case | exit | message | verdict |" | { [ -n "$measure" ] && echo "| case | exit | s | MiB | message | verdict |" || cat; }
echo "|---|---|---|---|" | { [ -n "$measure" ] && echo "|---|---|---|---|---|---|" || cat; }

# Hangs
check "observe --svg, span 1e12 s" 0 '' observe "$t/span-1e12.csv" --svg "$tmp/a.svg"
check "observe --svg, span 1e308 s" 0 '' observe "$t/span-1e308.csv" --svg "$tmp/a.svg"
check "simulate: put into itself" 2 'into-itself.script:8:[0-9]+: .*itself' simulate "$t/into-itself.script"
check "render: put into itself" 2 'into-itself.script:8:[0-9]+: .*itself' render "$t/into-itself.script" "$tmp/r1"
check "simulate: two onto each other, then a move" 2 'onto-each-other.script:9:[0-9]+: .*cycle' simulate "$t/onto-each-other.script"
check "render: two onto each other, then a move" 2 'onto-each-other.script:9:[0-9]+: .*cycle' render "$t/onto-each-other.script" "$tmp/r2"
check "simulate: 1e5 s at 1000 Hz" 3 'long-fast.script:3:[0-9]+: .*observations' simulate "$t/long-fast.script"
check "track: 2,000 colour models" 3 'objects.txt:[0-9]+:[0-9]+: .*256' track "$t/frames-models"
check "render --size 4096x4096" 2 'hifes: expected --size WxH of at most 4194304 pixels' render t1 "$tmp/r0" --size 4096x4096
check "track --svg of one 8192x8192 frame" 3 'frames-huge/000000.ppm:1:[0-9]+: expected an image of at most' track "$t/frames-huge" --svg "$tmp/b.svg"

# Unbounded reads
check "plan: domain is /dev/zero" 2 '/dev/zero: is not a regular file' plan /dev/zero "$t/cyclic-problem.pddl"
check "plan: domain is a 60 MB line" 3 'long-line:1:[0-9]+: .*line' plan "$t/long-line" "$t/cyclic-problem.pddl"
check "simulate: script is /dev/zero" 2 '/dev/zero: is not a regular file' simulate /dev/zero
check "simulate: script is a 60 MB line" 3 'long-line: 60000000 bytes, more than the [0-9]+ a script may have' simulate "$t/long-line"
STDIN=/dev/zero check "fk: standard input is /dev/zero" 3 '<stdin>:1:4097: ' fk --arm right
STDIN="$t/long-line" check "ik: standard input is a 60 MB line" 3 '<stdin>:1:4097: ' ik --arm left
check "observe: track is a 60 MB line" 3 'long-line:1:[0-9]+: ' observe "$t/long-line"

STDIN=/dev/zero check "observe -: standard input is /dev/zero" 3 '<stdin>:1:[0-9]+: expected a line of at most' observe -
check "track: frames.txt is /dev/zero" 2 'frames.txt: is not a regular file' track "$t/frames-zero"
check "track: frames.txt is a 60 MB line" 3 'frames.txt: 60000000 bytes, more than' track "$t/frames-line"

# Accepted but wrong
check "simulate: frame-out 8 6" 2 'frame-out-reversed.script:8:[0-9]+: ' simulate "$t/frame-out-reversed.script"
check "simulate: an action after the end" 2 'after-end.script:8:[0-9]+: .*duration' simulate "$t/after-end.script"
check "plan: cyclic types" 2 'cyclic-types.pddl:1:[0-9]+: .*cycl' plan "$t/cyclic-types.pddl" "$t/cyclic-problem.pddl"
check "observe: # param d_near twice" 2 'param-twice.csv:3:[0-9]+: ' observe "$t/param-twice.csv"
check "track: a non-unit pose quaternion" 2 'frames.txt:[0-9]+:[0-9]+: .*unit' track "$t/frames-unit"
check "track: a PPM with trailing bytes" 2 '000000\.ppm:1:[0-9]+: .*end of the file' track "$t/frames-trailing"
STDOUT=/dev/full check "observe > /dev/full" 2 'cannot write standard output' observe "$data/t1.csv"
STDOUT=/dev/full check "simulate > /dev/full" 2 'cannot write standard output' simulate t1
# A reader that goes away: standard output a pipe whose reader takes one byte and leaves (the
# output, 200 Hz, is larger than the pipe's buffer, so the write after that fails for certain).
mkfifo "$tmp/pipe"
(head -c 1 <"$tmp/pipe" >/dev/null) &
STDOUT="$tmp/pipe" check "simulate, its reader gone after one byte" 2 'cannot write standard output' simulate t1 --rate 200
# (as root a read-only folder is writable: /proc/1 is a folder nobody may write into)
check "reproduce --out into an unwritable folder" 2 '^/proc/1/(domain|problem).pddl: cannot write' reproduce "$data/t2.csv" --out /proc/1
check "render into an unwritable folder" 2 '^/proc/1/000000.ppm: cannot write' render t1 /proc/1 --size 16x16
check "simulate --out into an unwritable folder" 2 '^/proc/1/t.csv: cannot ' simulate t1 --out /proc/1/t.csv
check "track --out into an unwritable folder" 2 '^/proc/1/t.csv: cannot ' track "$t/frames" --out /proc/1/t.csv
check "track --svg into an unwritable folder" 2 '^/proc/1/t.svg: cannot write' track "$t/frames" --svg /proc/1/t.svg

# Refused but valid
check "observe: a place named like an object" 2 'place-like-object.csv:4:[0-9]+: .*place' observe "$t/place-like-object.csv"
check "observe: a 200-digit decimal" 0 '' observe "$t/long-decimal.csv"
printf '0 0 0 0 0 0 0 0\r\n0.1 0 0 0 0 0 0 0\r\n' >"$t/crlf"
STDIN="$t/crlf" check "fk: CRLF line ends" 0 '' fk --arm right

check "reproduce: objects named aero and arm" 0 '' reproduce "$t/aero-arm.csv"
check "reproduce --two-hands: objects named left-arm and right-arm" 0 '' reproduce "$t/two-arms.csv" --two-hands
printf '0.1 0.2 0.3 0 0 0 0 0\r\n' | "$cli" fk --arm right 2>/dev/null | awk '{ print $1, $2, $3, 1, 0, 0, 0 }' | sed 's/$/\r/' >"$t/crlf-ik"
STDIN="$t/crlf-ik" check "ik: CRLF line ends" 0 '' ik --arm right --position-only

# Exit 1 and internal error
check "observe: a directory as the track" 2 'dir: is a directory' observe "$t/dir"
check "states: a directory as the track" 2 'dir: is a directory' states "$t/dir"
check "validate: a directory as the plan" 2 'dir: is a directory' validate "$t/t2/domain.pddl" "$t/t2/problem.pddl" "$t/dir"
check "track: a file as the frame directory" 2 'empty: is not a frame directory' track "$t/empty"

check "plan: no plan exists" 1 'no plan exists: the goal \(off a\) and \(on a\) can never hold together' plan "$t/toggles.pddl" "$t/both.pddl"
check "validate: an invalid plan" 1 '' validate "$t/toggles.pddl" "$t/one.pddl" "$t/wrong-plan.txt"
check "plan: the search budget spent" 3 'the search stopped at its time limit' plan "$t/toggles.pddl" "$t/one.pddl" --time-limit 0.000000001

# Messages without a location
check "plan: beyond the grounding's limits" 3 'eight.pddl:3:3: expected at most [0-9]+ parameter bindings' plan "$t/eight.pddl" "$t/eight-problem.pddl"
check "plan: a problem with two :objects sections" 2 'two-objects-sections.pddl:1:[0-9]+: .*objects' plan "$t/toggles.pddl" "$t/two-objects-sections.pddl"
check "track: an image that does not fit the camera" 2 'frames-size/frames.txt:3: 000000.ppm and 000000.pgm do not fit the camera' track "$t/frames-size"
check "track: frames.txt is a directory" 2 'frames.txt: is a directory' track "$t/frames-dir"
check "observe: beyond the inference's size" 3 'too-many-pairs.csv:3: expected at most [0-9]+ object pairs' observe "$t/too-many-pairs.csv"
check "simulate: an unknown object" 2 'unknown-object.script:8:[0-9]+: .*mug' simulate "$t/unknown-object.script"
check "simulate: an object named twice" 2 'object-twice.script:8:[0-9]+: .*cup' simulate "$t/object-twice.script"
check "render: two objects of one colour" 2 'same-colour.script:7: .*colour' render "$t/same-colour.script" "$tmp/r3"
check "track: a place given twice" 2 'objects.txt:[0-9]+:[0-9]+: .*place' track "$t/frames-place"
# observe --follow reads line by line: the same limits and messages
STDIN=/dev/zero check "observe - --follow: standard input is /dev/zero" 3 '<stdin>:1:[0-9]+: expected a line of at most' observe - --follow
check "observe --follow: track is a 60 MB line" 3 'long-line:1:[0-9]+: ' observe "$t/long-line" --follow
check "observe --follow: a directory as the track" 2 'dir: is a directory' observe "$t/dir" --follow
check "observe --follow: beyond the inference's size" 3 'too-many-pairs.csv:3: expected at most [0-9]+ object pairs' observe "$t/too-many-pairs.csv" --follow
check "observe --follow: a NUL byte is escaped" 2 'nul.csv:4:[0-9]+: .*\\x00' observe "$t/nul.csv" --follow
STDOUT=/dev/full check "observe --follow > /dev/full" 2 'cannot write standard output' observe "$data/t1.csv" --follow
check "observe: an ESC byte is escaped" 2 'escape.csv:3:[0-9]+: .*\\x1b' observe "$t/escape.csv"
check "observe: a NUL byte is escaped" 2 'nul.csv:4:[0-9]+: .*\\x00' observe "$t/nul.csv"

echo "$count cases, $fails failed" >&2
[ "$fails" -eq 0 ]
