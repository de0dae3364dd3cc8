#!/usr/bin/env bash
# The output-folder policy and the input-file checks of every program, one ctest per class (see CMakeLists.txt):
#   folders       a folder holding a user file, a planted link, a look-alike of a previous run (no run record),
#                 another program's record, a previous run plus a user file, or a previous run with a file changed
#                 since (edited, replaced) is refused (exit 2) and left byte-identical; a previous run of the same
#                 program is reused; a symbolic link as --out is used;
#   concurrent    a second run into a folder in use is refused (exit 2), the first one completes;
#   inputs        FIFOs and devices as input files are refused without hanging; strict numbers, BOM, rotations;
#   shards        corrupt shards of nmpc-montecarlo --merge are refused naming file, line and field;
#   write-error   a write error (file-size limit, and a full tmpfs where one can be mounted) leaves no file under
#                 a final name and INCOMPLETE with the reason; a closed stdout does not fail a run;
#   scripts       the figure and report scripts and ./run clean never replace or remove a file the project did not
#                 write, never write through a link, and keep the programs' folders reusable; their inputs are
#                 checked like the programs' (a FIFO or a device refused, never waited on);
#   programs      the benchmarks' --benchmark_out and bench-apriltag's --frames_csv write new files only (a user's
#                 file or a planted link is refused with exit 2 and left as it was, a fresh name gets the complete
#                 report); the fuzz replay drivers refuse a FIFO, a device or a folder as input (exit 2, no wait).
# Usage: output_policy.sh CASE BIN_DIR WORK_DIR SOURCE_DIR
set -uo pipefail
CASE="$1"; BIN="$(cd "$2" && pwd)"; WORK="$3/$1"; SRC="$(cd "$4" && pwd)"
rm -rf "$WORK"; mkdir -p "$WORK"; cd "$WORK" || exit 1
RUNNER="$BIN/tutorial-nmpc-quadrotor"; MC="$BIN/nmpc-montecarlo"
NMPCREC="$BIN/tutorial-nmpc-apriltag-recorded"; IBVSREC="$BIN/tutorial-ibvs-sphere-so3-apriltag-recorded"
RECORDER="$BIN/tutorial-apriltag-record-sequence"
SERVO="$BIN/servoSimuSphereSO3FourPointsCamVelocity"; SERVONMPC="$BIN/servoSimuSphereSO3FourPointsNMPCCamVelocity"
LIVE="$BIN/tutorial-nmpc-apriltag-live"
RECORD=.vispnmpc-run.json
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

# expect_rc WHAT RC PATTERN [--] command...: the command exits with RC within 120 s and its stderr matches PATTERN
# (extended regex; empty: anything); stdout and stderr are kept in $WORK/stdout, $WORK/stderr.
expect_rc() {
  local what="$1" want="$2" pattern="$3"; shift 3
  [ "${1:-}" = "--" ] && shift
  timeout "${EXPECT_TIMEOUT:-120}" "$@" > "$WORK/stdout" 2> "$WORK/stderr"
  RC=$?
  if [ "$RC" = 124 ]; then fail "$what: hangs"; return; fi
  if [ "$RC" != "$want" ]; then fail "$what: exit $RC (want $want)"; head -5 "$WORK/stderr" >&2; return; fi
  if [ -n "$pattern" ] && ! grep -Eq -- "$pattern" "$WORK/stderr"; then
    fail "$what: message does not match /$pattern/:"; head -5 "$WORK/stderr" >&2
  fi
}
# snapshot DIR: names, types, link targets and checksums of everything in DIR (byte-identical check).
snapshot() {
  (cd "$1" && find . -printf '%p %y %l %s\n' | LC_ALL=C sort && find . -type f -exec sha256sum {} + | LC_ALL=C sort)
}
# copy_seq NAME FRAMES: a copy of the first frames of a recorded sequence, for editing.
. "$SRC/test/robustness/sequence_copy.sh"

# Each program with a short run into the folder given last.
copy_seq seq 3
programs=(runner montecarlo recorder nmpcrec ibvsrec servo servonmpc)
[ -x "$LIVE" ] && programs+=(live)
cmd_of() { # cmd_of NAME DIR -> the command in the array CMD
  case "$1" in
    runner) CMD=("$RUNNER" --scenario stationary --controller ibvs --set duration=0.3 --no-plots --out "$2") ;;
    montecarlo) CMD=("$MC" --runs 1 --seed 1 --controller ibvs --duration 0.3 --threads 1 --no-plot --out "$2") ;;
    recorder) CMD=("$RECORDER" --scenario gate --duration 0.1 --out "$2") ;;
    nmpcrec) CMD=("$NMPCREC" --input "$WORK/seq" --max-frames 2 --out "$2") ;;
    ibvsrec) CMD=("$IBVSREC" --input "$WORK/seq" --max-frames 2 --out "$2") ;;
    servo) CMD=("$SERVO" --max-iter 20 --out "$2") ;;
    servonmpc) CMD=("$SERVONMPC" --max-iter 5 --out "$2") ;;
    live) CMD=("$LIVE" --video "$WORK/seq/%06d.png" --max-frames 2 --out "$2") ;;
  esac
}
# refused NAME WHAT DIR: the program refuses DIR with exit 2 and leaves it byte-identical.
refused() {
  local before; before="$(snapshot "$3")"
  cmd_of "$1" "$3"
  expect_rc "$1 $2" 2 "output folder" "${CMD[@]}"
  [ "$(snapshot "$3")" = "$before" ] || fail "$1 $2: the refused folder was changed"
}

case "$CASE" in
  folders)
    echo secret > "$WORK/outside.txt"
    for p in "${programs[@]}"; do
      d="$WORK/$p"
      # A user's files (names a run could write, a partial-looking name).
      mkdir -p "$d/user" && cp "$SRC/data/gate/000000.png" "$d/user/holiday.png" && echo x > "$d/user/thesis.partial.docx"
      echo '{}' > "$d/user/summary.json"; echo 'a,b' > "$d/user/commands.csv"
      refused "$p" "user files" "$d/user"
      # Planted links: to a file outside, to a folder, dangling, under the names the program writes.
      mkdir -p "$d/links"
      for n in metrics.json trajectory.csv log.csv summary.json runs.csv commands.csv states.csv 000000.png \
        INCOMPLETE "$RECORD"; do ln -s "$WORK/outside.txt" "$d/links/$n"; done
      refused "$p" "planted links" "$d/links"
      [ "$(cat "$WORK/outside.txt")" = secret ] || fail "$p: a link target outside the folder was changed"
      # A real previous run: reused; with a user file added, or without its record (a look-alike), refused.
      cmd_of "$p" "$d/run"
      expect_rc "$p first run" 0 "" "${CMD[@]}"
      [ -f "$d/run/$RECORD" ] && [ ! -e "$d/run/INCOMPLETE" ] || fail "$p: no run record, or INCOMPLETE left"
      grep -q "\"program\"" "$d/run/$RECORD" || fail "$p: the run record names no program"
      expect_rc "$p rerun" 0 "" "${CMD[@]}"
      ls -A "$d/run" | grep -q partial && fail "$p rerun: temporary files left: $(ls -A "$d/run")"
      cp -a "$d/run" "$d/plus" && echo mine > "$d/plus/notes.txt"
      refused "$p" "previous run plus a user file" "$d/plus"
      cp -a "$d/run" "$d/lookalike" && rm "$d/lookalike/$RECORD"
      refused "$p" "look-alike without run record" "$d/lookalike"
      cp -a "$d/run" "$d/planted" && victim=$(ls "$d/planted" | head -1) && rm "$d/planted/$victim" &&
        ln -s "$WORK/outside.txt" "$d/planted/$victim"
      refused "$p" "previous run with a planted link" "$d/planted"
      # A file of the previous run changed since (edited, or replaced by the user's own of the same size).
      cp -a "$d/run" "$d/edited" && victim=$(ls "$d/edited" | head -1) && echo "my note" >> "$d/edited/$victim"
      refused "$p" "previous run with an edited file" "$d/edited"
      cp -a "$d/run" "$d/swapped" && victim=$(ls "$d/swapped" | head -1) &&
        head -c "$(stat -c %s "$d/swapped/$victim")" /dev/urandom > "$d/swapped/$victim"
      refused "$p" "previous run with a file of the same size replaced" "$d/swapped"
      # A symbolic link given as --out: the policy applies to the folder it points to.
      mkdir -p "$d/real" && ln -s "$d/real" "$d/alias"
      cmd_of "$p" "$d/alias"
      expect_rc "$p --out through a link" 0 "" "${CMD[@]}"
      [ -f "$d/real/$RECORD" ] || fail "$p: --out through a link did not write into the folder it points to"
    done
    # Another program's run is refused by each program.
    for p in "${programs[@]}"; do
      other=runner; [ "$p" = runner ] && other=montecarlo
      cp -a "$WORK/$other/run" "$WORK/$p/other"
      refused "$p" "another program's run" "$WORK/$p/other"
    done
    ;;
  concurrent)
    # The full recorded sequence takes seconds: a second run into the same folder meanwhile is refused.
    for p in "$NMPCREC"; do
      n=$(basename "$p"); d="$WORK/c-$n"
      if [ "$p" = "$RUNNER" ]; then a=("$p" --scenario gate --controller ibvs --no-plots --out "$d")
      else a=("$p" --input "$SRC/data/gate" --out "$d"); fi
      "${a[@]}" > /dev/null 2> "$WORK/first.err" &
      pid=$!
      for _ in $(seq 100); do [ -e "$d/INCOMPLETE" ] && break; sleep 0.05; done
      expect_rc "$n second run" 2 "in use by another run" "${a[@]}"
      wait "$pid"; rc=$?
      [ "$rc" = 0 ] || { fail "$n first run: exit $rc"; cat "$WORK/first.err" >&2; }
      [ -e "$d/INCOMPLETE" ] && fail "$n: first run not complete"
    done
    ;;
  inputs)
    # FIFOs and devices as inputs: refused, never a hang (every run within the timeout).
    for what in states.csv sequence.json camera.xml; do
      for kind in fifo zero; do
        rm -rf "in-$what-$kind"; cp -r seq "in-$what-$kind"; rm "in-$what-$kind/$what"
        if [ "$kind" = fifo ]; then mkfifo "in-$what-$kind/$what"; else ln -s /dev/zero "in-$what-$kind/$what"; fi
        for p in "$NMPCREC" "$IBVSREC"; do
          expect_rc "$(basename "$p") $what as $kind" 2 "$what.*(FIFO|device)" -- "$p" --input "in-$what-$kind" \
            --out "o-$what-$kind"
        done
      done
    done
    # A frame that is a FIFO is a bad frame (an outage), not a hang.
    rm -rf fifoframe; cp -r seq fifoframe; rm fifoframe/000001.png; mkfifo fifoframe/000001.png
    expect_rc "frame as FIFO" 0 "" "$NMPCREC" --input fifoframe --out o-fifoframe
    grep -q "frame 1 .*FIFO" "$WORK/stderr" || fail "frame as FIFO: not reported"
    mkfifo bg.png
    expect_rc "recorder --background FIFO" 2 "bg.png.*FIFO" -- "$RECORDER" --scenario gate --duration 0.1 \
      --background "$WORK/bg.png" --out o-bg
    if [ -x "$LIVE" ]; then
      expect_rc "live --video FIFO" 2 "FIFO" -- "$LIVE" --video "$WORK/bg.png" --out o-live
      mkfifo cam.xml
      expect_rc "live --camera-xml FIFO" 2 "cam.xml.*FIFO" -- "$LIVE" --video "$WORK/seq/%06d.png" \
        --camera-xml "$WORK/cam.xml" --out o-live
    fi
    # Numbers are read strictly: trailing characters and decimal commas are errors naming the file.
    edit() { rm -rf "e-$1"; cp -r seq "e-$1"; (cd "e-$1" && eval "$2"); expect_rc "$1" 2 "$3" -- "$NMPCREC" \
      --input "e-$1" --out "o-e-$1"; }
    edit trailing "sed -i '2s/^0,/0x,/' states.csv" "states.csv line 2"
    edit cell-unit "awk -F, -v OFS=, 'NR == 3 {\$3 = \$3 \"m\"} {print}' states.csv > s && mv s states.csv" "states.csv line 3"
    edit px-comma "sed -i 's#<px>188</px>#<px>188,5</px>#' camera.xml" "camera.xml.*px"
    edit px-trailing "sed -i 's#<px>188</px>#<px>188abc</px>#' camera.xml" "camera.xml.*px"
    # A rotation with determinant -1 in bMc (a reflection) is refused.
    edit reflection "python3 -c \"import json; j = json.load(open('sequence.json')); m = j['bMc']; m[0:3] = [-x for x in m[0:3]]; json.dump(j, open('sequence.json', 'w'))\"" "bMc.*(rotation|homogeneous)"
    # A UTF-8 byte order mark before the header is accepted.
    rm -rf bom; cp -r seq bom; { printf '\xef\xbb\xbf'; cat seq/states.csv; } > bom/states.csv
    expect_rc "states.csv with a BOM" 0 "" "$NMPCREC" --input bom --out o-bom
    # Option values: strict numbers, one validation of the duration for the runner and the Monte-Carlo, bounds
    # printed exactly, --merge does not take an option as a folder.
    expect_rc "runner duration=1e-9" 2 "duration" -- "$RUNNER" --set duration=1e-9 --no-plots --out o-d
    expect_rc "montecarlo --duration 1e-9" 2 "duration" -- "$MC" --runs 1 --duration 1e-9 --out o-d
    expect_rc "runner --set dt=0,01" 2 "dt" -- "$RUNNER" --set dt=0,01 --no-plots --out o-d
    expect_rc "montecarlo --merge --out" 2 "--out.*option" -- "$MC" --merge --out o-m
    [ -e o-d ] || [ -e o-m ] || [ -e --out ] && fail "a refused command line created a folder"
    expect_rc "runner --set nmpc_horizon out of range" 2 "allowed" -- "$RUNNER" --set nmpc_horizon=100000 --out o-d
    grep -Eq "\[[0-9.e+-]+, [0-9.e+-]+\]" "$WORK/stderr" || fail "range not printed"
    # The summary reports the values the runs flew (--set included).
    expect_rc "montecarlo --set nmpc_horizon=3" 0 "" "$MC" --runs 1 --seed 1 --controller nmpc --duration 0.2 \
      --threads 1 --no-plot --set nmpc_horizon=3 --out o-h
    grep -q '"nmpc_horizon": 3' o-h/summary.json || fail "summary.json does not report --set nmpc_horizon=3"
    ;;
  shards)
    M=("$MC" --runs 2 --seed 3 --controller ibvs --duration 0.3 --threads 1 --no-plot)
    expect_rc "shard 1/2" 0 "" "${M[@]}" --shard 1/2 --out s1
    expect_rc "shard 2/2" 0 "" "${M[@]}" --shard 2/2 --out s2
    expect_rc "merge" 0 "" "$MC" --merge s1 s2 --no-plot --out merged
    # bad NAME WHERE COMMAND PATTERN: a copy of shard 1 changed by COMMAND (in the copy) is refused by --merge.
    bad() {
      rm -rf "b-$1"; cp -r s1 "b-$1"; (cd "b-$1" && eval "$2")
      expect_rc "merge $1" 2 "$3" -- "$MC" --merge "b-$1" s2 --no-plot --out "m-$1"
      [ -e "m-$1" ] && fail "merge $1: created its output folder"
    }
    jq_set() { python3 -c "import json, sys; j = json.load(open('shard.json')); exec(sys.argv[1]); json.dump(j, open('shard.json', 'w'))" "$1"; }
    bad extra-column "sed -i '2s/\$/,extra/' runs.csv" "runs.csv line 2.*cells"
    bad nan-cell "awk -F, -v OFS=, 'NR == 2 {\$5 = \"nan\"} {print}' runs.csv > r && mv r runs.csv" "runs.csv line 2: field start_dy"
    bad comma-number "awk -F, -v OFS=, 'NR == 2 {\$5 = \$5 \"x\"} {print}' runs.csv > r && mv r runs.csv" "runs.csv line 2: field start_dy"
    bad fraction "$(declare -f jq_set); jq_set \"j['results'][0]['visible_fraction'] = 5\"" "visible_fraction.*\[0, 1\]"
    bad threads "$(declare -f jq_set); jq_set \"j['threads'] = -5\"" "threads"
    bad runs "$(declare -f jq_set); jq_set \"j['campaign']['runs'] = 50000000\"" "runs"
    bad solve-ms "$(declare -f jq_set); jq_set \"j['results'][0]['solve_ms'] = [-1]\"" "solve_ms"
    bad csv-fifo "rm runs.csv && mkfifo runs.csv" "runs.csv.*FIFO"
    bad json-device "rm shard.json && ln -s /dev/zero shard.json" "shard.json.*device"
    bad mismatch "awk -F, -v OFS=, 'NR == 2 {\$27 = 1 - \$27} {print}' runs.csv > r && mv r runs.csv" "differ from shard.json|crashed"
    # Columns 31 and 32: solve_failures, steps_without_measurement.
    bad solve-failures "awk -F, -v OFS=, 'NR == 2 {\$31 = \$31 + 1} {print}' runs.csv > r && mv r runs.csv" "differ from shard.json"
    bad unmeasured "awk -F, -v OFS=, 'NR == 2 {\$32 = \$32 + 1} {print}' runs.csv > r && mv r runs.csv" "differ from shard.json"
    bad unmeasured-json "$(declare -f jq_set); jq_set \"del(j['results'][0]['steps_without_measurement'])\"" "steps_without_measurement"
    ;;
  write-error)
    # A file-size limit makes the writes fail (EFBIG): no file under a final name, INCOMPLETE says why (in a folder
    # the user made: a failed run removes a folder it created itself when nothing else is left).
    mkdir fsize
    (ulimit -f 4; exec "$RUNNER" --scenario stationary --controller ibvs --set duration=2 --no-plots --out fsize) \
      > /dev/null 2> "$WORK/stderr"
    rc=$?
    [ "$rc" = 1 ] || fail "write error (file-size limit): exit $rc"
    grep -q "File too large" "$WORK/stderr" || fail "write error: the message does not give the reason"
    [ -e fsize/log.csv ] && fail "write error: log.csv exists under its final name"
    ls -A fsize 2> /dev/null | grep -q partial && fail "write error: temporary files left"
    grep -q "File too large" fsize/INCOMPLETE 2> /dev/null || fail "write error: INCOMPLETE does not say why"
    (ulimit -f 8; exec "$NMPCREC" --input "$SRC/data/gate" --max-frames 40 --out fsize2) > /dev/null 2>&1
    [ $? = 1 ] || fail "recorded tutorial on a file-size limit: not a failure"
    [ -e fsize2/summary.json ] && fail "recorded tutorial on a file-size limit: summary.json claims completion"
    # A full tmpfs, where one can be mounted here.
    mkdir -p tiny
    if mount -t tmpfs -o size=16k tmpfs tiny 2> /dev/null; then
      mkdir tiny/run
      "$RUNNER" --scenario stationary --controller ibvs --set duration=3 --no-plots --out tiny/run > /dev/null \
        2> "$WORK/stderr"
      rc=$?
      [ "$rc" = 1 ] || fail "full tmpfs: exit $rc"
      grep -q "No space left" "$WORK/stderr" || fail "full tmpfs: the message does not give the reason"
      [ -e tiny/run/log.csv ] && fail "full tmpfs: log.csv exists under its final name"
      grep -q "No space left" tiny/run/INCOMPLETE || fail "full tmpfs: INCOMPLETE does not say why"
      umount tiny
    else
      echo "full-disk check skipped: cannot mount a tmpfs here (the file-size limit check ran)"
    fi
    # A closed stdout never kills a run nor fails a finished one.
    "$MC" --runs 1 --seed 1 --controller ibvs --duration 0.3 --threads 1 --out mc-pipe 2> /dev/null | head -c1 > /dev/null
    rc=${PIPESTATUS[0]}
    [ "$rc" = 0 ] || fail "montecarlo | head -c1: exit $rc"
    [ -e mc-pipe/INCOMPLETE ] && fail "montecarlo | head -c1: the campaign is marked incomplete"
    "$RUNNER" --scenario stationary --controller ibvs --set duration=0.3 --out closed >&- 2> /dev/null
    rc=$?
    [ "$rc" = 0 ] || fail "runner >&-: exit $rc"
    [ -f closed/metrics.json ] && [ ! -e closed/INCOMPLETE ] || fail "runner >&-: not complete"
    ;;
  scripts)
    # The scripts (tools/safe_output.py) and ./run clean: never over a file the project did not write, never through
    # a planted link; what they add to a program's run folder is entered in its record (the program's rerun reuses
    # the folder); their own folders follow the programs' rule.
    PY=/usr/bin/python3; TOOLS="$SRC/tools"
    "$RUNNER" --scenario stationary --controller ibvs --set duration=0.5 --no-plots --out fl > /dev/null 2>&1
    expect_rc "plot_flight.py into a run folder" 0 "" -- "$PY" "$TOOLS/plot_flight.py" fl
    grep -q '"trajectory.png"' fl/$RECORD || fail "plot_flight.py: trajectory.png not entered in the run record"
    expect_rc "plot_flight.py again (replaces its own figures)" 0 "" -- "$PY" "$TOOLS/plot_flight.py" fl
    expect_rc "runner into the plotted folder" 0 "" -- "$RUNNER" --scenario stationary --controller ibvs \
      --set duration=0.5 --no-plots --out fl
    [ -e fl/trajectory.png ] && fail "runner rerun: the previous figures are left"
    # A user file or a planted link of a figure's name, in a run folder and in a folder without a record.
    for d in fl plain; do
      mkdir -p "$d"; [ -f "$d/log.csv" ] || cp fl/log.csv fl/metrics.json "$d/"
      echo "mine" > "$d/trajectory.png"; echo secret > "outside-$d"; ln -sf "$WORK/outside-$d" "$d/image_plane.png"
      before=$(snapshot "$d"); rec=$(cat "$d/$RECORD" 2> /dev/null)
      expect_rc "plot_flight.py over a user file and a link ($d)" 2 "not written by this project|not replaced" -- \
        "$PY" "$TOOLS/plot_flight.py" "$d"
      [ "$(snapshot "$d")" = "$before" ] || fail "plot_flight.py ($d): the folder changed"
      [ "$(cat "outside-$d")" = secret ] || fail "plot_flight.py ($d): wrote through the link"
      [ "$(cat "$d/$RECORD" 2> /dev/null)" = "$rec" ] || fail "plot_flight.py ($d): the record changed"
      rm -f "$d/trajectory.png" "$d/image_plane.png"
    done
    # A figure of a run edited since it was drawn is the user's now: not replaced; the run's rerun refuses the folder.
    expect_rc "plot_flight.py (figures of the run)" 0 "" -- "$PY" "$TOOLS/plot_flight.py" fl
    echo "annotated" >> fl/trajectory.png; before=$(snapshot fl)
    expect_rc "plot_flight.py over its own figure edited since" 2 "changed since" -- "$PY" "$TOOLS/plot_flight.py" fl
    [ "$(snapshot fl)" = "$before" ] || fail "plot_flight.py: an edited figure was replaced"
    expect_rc "runner into a run folder with an edited figure" 2 "changed since" -- "$RUNNER" --scenario stationary \
      --controller ibvs --set duration=0.5 --no-plots --out fl
    rm fl/trajectory.png fl/image_plane.png fl/attitude_speed.png
    "$RUNNER" --scenario stationary --controller ibvs --set duration=0.5 --no-plots --out fl2 > /dev/null 2>&1
    cp fl2/log.csv fl2/metrics.json fl/ && cp fl2/$RECORD fl/
    # A link planted under the record's temporary name is neither followed nor removed.
    cp -a fl lk && echo secret > outside-lk && ln -s "$WORK/outside-lk" "lk/.vispnmpc-run.partial.json"
    before=$(snapshot lk)
    expect_rc "plot_flight.py with a link as the record's temporary file" 2 "symbolic link" -- \
      "$PY" "$TOOLS/plot_flight.py" lk
    [ "$(snapshot lk)" = "$before" ] && [ "$(cat outside-lk)" = secret ] ||
      fail "plot_flight.py: the planted link was used"
    # A figure file the user names: written when new, never over an existing file.
    "$MC" --runs 2 --seed 1 --controller ibvs --duration 0.3 --threads 1 --no-plot --out mc > /dev/null 2>&1
    expect_rc "plot_montecarlo.py --out NEW" 0 "" -- "$PY" "$TOOLS/plot_montecarlo.py" mc --out new.png
    [ -s new.png ] || fail "plot_montecarlo.py --out NEW: no figure"
    echo "thesis" > thesis.png
    expect_rc "plot_montecarlo.py --out a user file" 2 "not written by this project" -- \
      "$PY" "$TOOLS/plot_montecarlo.py" mc --out thesis.png
    [ "$(cat thesis.png)" = thesis ] || fail "plot_montecarlo.py: the user file changed"
    expect_rc "make_report.py --compare --png a user file" 2 "not written by this project" -- \
      "$PY" "$TOOLS/make_report.py" --compare fl fl --png thesis.png
    [ "$(cat thesis.png)" = thesis ] || fail "make_report.py: the user file changed"
    # A folder of the script's own: created, reused, but a user folder is refused and left as it was.
    "$MC" --runs 2 --seed 1 --controller ibvs --duration 0.3 --threads 1 --no-plot --envelope --out env > /dev/null 2>&1
    expect_rc "plot_envelope.py --out-dir NEW" 0 "" -- "$PY" "$TOOLS/plot_envelope.py" env --out-dir figs
    expect_rc "plot_envelope.py --out-dir its own folder again" 0 "" -- "$PY" "$TOOLS/plot_envelope.py" env --out-dir figs
    mkdir -p userfigs; echo mine > userfigs/notes.txt; before=$(snapshot userfigs)
    expect_rc "plot_envelope.py --out-dir a user folder" 2 "no run of plot_envelope.py recorded" -- \
      "$PY" "$TOOLS/plot_envelope.py" env --out-dir userfigs
    [ "$(snapshot userfigs)" = "$before" ] || fail "plot_envelope.py: the user folder changed"
    # The example's figure is entered in its record: the example's next run into the folder reuses it.
    "$SERVO" --max-iter 20 --out ex > /dev/null 2>&1
    expect_rc "plot_example_trajectories.py" 0 "" -- "$PY" "$TOOLS/plot_example_trajectories.py" ex
    expect_rc "the example into its plotted folder" 0 "" -- "$SERVO" --max-iter 20 --out ex
    # An input that is a FIFO or a device is refused, never waited on.
    cp -a fl fifo && rm fifo/log.csv && mkfifo fifo/log.csv
    expect_rc "plot_flight.py with log.csv a FIFO" 2 "log.csv is a FIFO" -- "$PY" "$TOOLS/plot_flight.py" fifo
    cp -a mc mcdev && rm mcdev/runs.csv && ln -s /dev/zero mcdev/runs.csv
    expect_rc "plot_montecarlo.py with runs.csv a device" 2 "runs.csv is a device" -- \
      "$PY" "$TOOLS/plot_montecarlo.py" mcdev --out dev.png
    # ./run clean (a copy of run in a scratch source tree): only this tree's CMake build folders and, below out/,
    # what the records list; a user folder given as the build folder, and user files in out/, stay.
    mkdir -p root/tools root/build root/out/doc root/user-build
    cp "$SRC/run" root/; cp "$TOOLS/safe_output.py" "$TOOLS/safe_input.py" root/tools/
    ROOTP="$(cd root && pwd)"
    echo "CMAKE_HOME_DIRECTORY:INTERNAL=$ROOTP" > root/build/CMakeCache.txt
    echo "mine" > root/user-build/notes.txt
    cp -a fl root/out/fl; echo mine > root/out/fl-notes.txt; echo mine > root/out/doc/user.html
    cp -a fl root/out/fl-edited; echo "my edit" >> root/out/fl-edited/metrics.json
    expect_rc "run clean" 0 "" -- env VISPNMPC_BUILD_DIR="$ROOTP/user-build" bash root/run clean
    expect_rc "run clean (the tree's build folder)" 0 "" -- env -u VISPNMPC_BUILD_DIR bash root/run clean
    [ -d root/build ] && fail "run clean: the tree's build folder is left"
    [ "$(cat root/user-build/notes.txt 2> /dev/null)" = mine ] || fail "run clean: removed a user build folder"
    [ -e root/out/fl/metrics.json ] && fail "run clean: a recorded run file is left"
    [ -f root/out/fl-notes.txt ] && [ -f root/out/doc/user.html ] || fail "run clean: removed a user file in out/"
    grep -q "my edit" root/out/fl-edited/metrics.json 2> /dev/null || fail "run clean: removed a run file edited since"
    [ -e root/out/fl-edited/log.csv ] && fail "run clean: an unchanged run file is left"
    ;;
  programs)
    # The benchmark programs, each with one benchmark of well under a second (bench-apriltag's flights: a few s).
    benches=()
    for b in bench-nmpc:BM_NMPC/stationary/10/ bench-nmpc-camera:BM_NMPCCamera/10/ \
      bench-quadrotor-simulator:BM_SimulatorControlPeriod bench-apriltag:BM_AprilTag/376x240/full_dec2/ \
      bench-target-estimator:BM_FrequencyFit; do
      if [ -x "$BIN/${b%%:*}" ]; then benches+=("$b"); else echo "note: ${b%%:*} not built" >&2; fi
    done
    echo secret > outside.json
    for b in "${benches[@]}"; do
      prog="$BIN/${b%%:*}"; name="${b%%:*}"; filter="--benchmark_filter=${b#*:}"
      args=("$filter" --benchmark_min_time=0.01)
      mkdir -p "$name"
      # A user's file of the report's name: untouched (content and inode), exit 2 naming it, no other file.
      echo '{"mine": 1}' > "$name/user.json"; ino=$(stat -c %i "$name/user.json")
      expect_rc "$name --benchmark_out=a user file" 2 "user.json" -- "$prog" "${args[@]}" \
        --benchmark_out="$name/user.json"
      [ "$(cat "$name/user.json")" = '{"mine": 1}' ] && [ "$(stat -c %i "$name/user.json")" = "$ino" ] ||
        fail "$name: the user's file was changed"
      # A planted link (to a file, dangling): not followed, the target untouched, exit 2.
      ln -s "$WORK/outside.json" "$name/link.json"; ln -s "$WORK/$name/absent.json" "$name/dangling.json"
      for l in link dangling; do
        expect_rc "$name --benchmark_out=a $l" 2 "$l.json" -- "$prog" "${args[@]}" --benchmark_out="$name/$l.json"
        [ "$(readlink "$name/$l.json")" != "" ] || fail "$name: the $l was replaced"
      done
      [ "$(cat outside.json)" = secret ] || fail "$name: wrote through the planted link"
      [ -e "$name/absent.json" ] && fail "$name: created the dangling link's target"
      expect_rc "$name --benchmark_out into a missing folder" 2 "does not exist" -- "$prog" "${args[@]}" \
        --benchmark_out="$name/missing/r.json"
      [ "$(ls -A "$name" | LC_ALL=C sort | tr '\n' ' ')" = "dangling.json link.json user.json " ] ||
        fail "$name: a refused run left files: $(ls -A "$name")"
      # A fresh name: the complete report, valid JSON with the benchmark's result; no temporary file left.
      expect_rc "$name --benchmark_out=a new file" 0 "" -- "$prog" "${args[@]}" --benchmark_out="$name/new.json"
      /usr/bin/python3 -c 'import json, sys; r = json.load(open(sys.argv[1]))["benchmarks"]
assert len(r) >= 1 and r[0]["name"].startswith(sys.argv[2]), r' "$name/new.json" "${b#*:}" ||
        fail "$name: new.json is not the complete JSON report"
      [ "$(ls -A "$name" | grep -c partial)" = 0 ] || fail "$name: a temporary file is left"
      # The same name again: now an existing file, refused and kept.
      sum=$(sha256sum < "$name/new.json")
      expect_rc "$name --benchmark_out=its own previous report" 2 "new.json" -- "$prog" "${args[@]}" \
        --benchmark_out="$name/new.json"
      [ "$(sha256sum < "$name/new.json")" = "$sum" ] || fail "$name: the previous report was changed"
    done
    # bench-apriltag --frames_csv=DIR: new files only, refused before any benchmark runs.
    if [ -x "$BIN/bench-apriltag" ]; then
      AT=("$BIN/bench-apriltag" --benchmark_filter=BM_AprilTag/376x240/full_dec2/)
      mkdir -p frames; echo "my table" > frames/376x240_full_dec2.csv
      expect_rc "bench-apriltag --frames_csv over a user file" 2 "376x240_full_dec2.csv" -- "${AT[@]}" \
        --frames_csv=frames
      [ "$(cat frames/376x240_full_dec2.csv)" = "my table" ] || fail "bench-apriltag: the user's table was changed"
      rm frames/376x240_full_dec2.csv; ln -s "$WORK/outside.json" frames/376x240_full_dec2.csv
      expect_rc "bench-apriltag --frames_csv over a planted link" 2 "376x240_full_dec2.csv" -- "${AT[@]}" \
        --frames_csv=frames
      [ "$(cat outside.json)" = secret ] && [ -L frames/376x240_full_dec2.csv ] ||
        fail "bench-apriltag: wrote through the planted link"
      rm frames/376x240_full_dec2.csv
      expect_rc "bench-apriltag --frames_csv into a new name" 0 "" -- "${AT[@]}" --frames_csv=frames
      head -1 frames/376x240_full_dec2.csv 2> /dev/null | grep -q '^scenario,frame,wall_ms' &&
        [ "$(wc -l < frames/376x240_full_dec2.csv)" -gt 100 ] || fail "bench-apriltag: no complete per-frame table"
      [ "$(ls -A frames)" = 376x240_full_dec2.csv ] || fail "bench-apriltag: other files in DIR: $(ls -A frames)"
    fi
    # The fuzz replay drivers: a FIFO, a device and a folder as input exit 2 at once, naming it; a corpus file
    # replays (exit 0).
    mkfifo input.fifo; mkdir -p input.dir
    for t in feature_task camera_xml sequence_json states_csv png_frame; do
      prog="$BIN/fuzz_${t}_replay"
      [ -x "$prog" ] || { fail "fuzz_${t}_replay is not built"; continue; }
      corpus="$SRC/test/fuzz/corpus-$t"; [ "$t" = feature_task ] && corpus="$SRC/test/fuzz/corpus"
      EXPECT_TIMEOUT=20 expect_rc "fuzz_${t}_replay with a FIFO" 2 "input.fifo is a FIFO" -- "$prog" input.fifo
      EXPECT_TIMEOUT=20 expect_rc "fuzz_${t}_replay with /dev/zero" 2 "/dev/zero is a character device" -- \
        "$prog" /dev/zero
      EXPECT_TIMEOUT=20 expect_rc "fuzz_${t}_replay with a folder" 2 "input.dir is a folder" -- "$prog" input.dir
      first="$(find "$corpus" -maxdepth 1 -type f | LC_ALL=C sort | head -1)"
      expect_rc "fuzz_${t}_replay with a corpus file" 0 "" -- "$prog" "$first"
      grep -q "replayed 1 files" "$WORK/stdout" || fail "fuzz_${t}_replay: the corpus file was not replayed"
    done
    ;;
  *)
    echo "unknown case $CASE" >&2; exit 2 ;;
esac
[ "$fails" = 0 ] && echo "$CASE: ok"
exit $((fails > 0))
