#!/usr/bin/env bash
# Behaviour checks of the programs on bad inputs: exit code, the message naming the input, files written or not.
# Exit codes of every program: 2 for a bad command line (unknown option, malformed or out-of-range value), 1 for a
# run that fails (unreadable or inconsistent input files, run-time errors).
# Usage: cli_checks.sh CASE BIN_DIR WORK_DIR SOURCE_DIR   (one ctest per CASE, see CMakeLists.txt)
set -uo pipefail
CASE="$1"; BIN="$(cd "$2" && pwd)"; WORK="$3/$1"; SRC="$(cd "$4" && pwd)"
rm -rf "$WORK"; mkdir -p "$WORK"; cd "$WORK" || exit 1
RUNNER="$BIN/tutorial-nmpc-quadrotor"; MC="$BIN/nmpc-montecarlo"
NMPCREC="$BIN/tutorial-nmpc-apriltag-recorded"; IBVSREC="$BIN/tutorial-ibvs-sphere-so3-apriltag-recorded"
RECORDER="$BIN/tutorial-apriltag-record-sequence"; FEATURE="$BIN/tutorial-apriltag-sphere-feature"
SERVO="$BIN/servoSimuSphereSO3FourPointsCamVelocity"
SERVONMPC="$BIN/servoSimuSphereSO3FourPointsNMPCCamVelocity"
LIVE="$BIN/tutorial-nmpc-apriltag-live" # built when OpenCV videoio is found
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

# expect_error WHAT RC_EXPECTED PATTERN -- command...: the command exits with RC (any non-zero when RC is "nz"),
# within 60 s, and its stderr matches PATTERN (extended regex, names the bad input).
expect_error() {
  local what="$1" want="$2" pattern="$3"; shift 4
  timeout 60 "$@" > "$WORK/stdout" 2> "$WORK/stderr"
  local rc=$?
  if [ "$rc" = 124 ]; then fail "$what: hangs"; return; fi
  if [ "$rc" -ge 128 ] || [ "$rc" = 0 ] || { [ "$want" != nz ] && [ "$rc" != "$want" ]; }; then
    fail "$what: exit $rc (want $want)"; cat "$WORK/stderr" >&2; return
  fi
  if ! grep -Eq -- "$pattern" "$WORK/stderr"; then
    fail "$what: message does not match /$pattern/:"; cat "$WORK/stderr" >&2
  fi
}
expect_ok() {
  local what="$1"; shift 2
  timeout 120 "$@" > "$WORK/stdout" 2> "$WORK/stderr"
  local rc=$?
  if [ "$rc" != 0 ]; then fail "$what: exit $rc"; cat "$WORK/stderr" >&2; fi
}
# copy_seq NAME FRAMES: a copy of the first frames of a recorded sequence, for editing.
. "$SRC/test/robustness/sequence_copy.sh"

case "$CASE" in
  shell-injection)
    # The output folder goes to the plotting script as one argument: shell syntax in it is not run.
    for out in 'o$(touch PWNED)' 'o";touch PWNED;echo "' "o'\`touch PWNED\`'"; do
      expect_ok "runner --out $out" -- "$RUNNER" --scenario stationary --controller ibvs --set duration=0.5 --out "$out"
      [ -f "$out/metrics.json" ] && [ -f "$out/trajectory.png" ] || fail "runner --out $out: no metrics/figures there"
    done
    for out in 'o$(touch PWNED)' 'o";touch PWNED;echo "'; do
      expect_ok "montecarlo --out $out" -- "$MC" --runs 1 --seed 1 --controller ibvs --duration 0.5 --threads 1 \
        --out "mc-$out"
      [ -f "mc-$out/summary.json" ] || fail "montecarlo --out $out: no summary.json there"
    done
    [ -e PWNED ] && fail "a shell ran text of --out (PWNED exists)"
    ;;
  frame-pairing)
    # A missing or unreadable frame is an outage of that frame only: frame k stays paired with state row k.
    copy_seq full 6
    cp -r full damaged
    rm damaged/000002.png
    echo "not a png" > damaged/000004.png
    cp "$SRC/test/fuzz/corpus-png_frame/small_gray" damaged/000005.png # 64x48, camera.xml says 376x240
    for p in "$NMPCREC" "$IBVSREC"; do
      n=$(basename "$p")
      expect_ok "$n full" -- "$p" --input full --out "out-$n-full"
      expect_ok "$n damaged" -- "$p" --input damaged --out "out-$n-damaged"
      grep -q "frame 2 (.*000002.png): missing" "$WORK/stderr" || fail "$n: frame 2 not reported"
      grep -q "frame 4 (.*000004.png): unreadable" "$WORK/stderr" || fail "$n: frame 4 not reported"
      grep -q "frame 5 (.*000005.png): wrong size 64x48" "$WORK/stderr" || fail "$n: frame 5 not reported"
      grep -q '"bad_frames": 3' "out-$n-damaged/summary.json" || fail "$n: summary.json does not count 3 bad frames"
      # Columns frame..range of the frames that are still there are those of the complete sequence.
      for k in 0 1 3; do
        a=$(awk -F, -v k=$k '$1 == k {print $1","$3","$4","$5}' "out-$n-full/commands.csv")
        b=$(awk -F, -v k=$k '$1 == k {print $1","$3","$4","$5}' "out-$n-damaged/commands.csv")
        [ -n "$a" ] && [ "$a" = "$b" ] || fail "$n: frame $k paired with another image ($a vs $b)"
      done
      for k in 2 4 5; do
        awk -F, -v k=$k '$1 == k' "out-$n-damaged/commands.csv" | grep -q ',0,nan,nan,nan,' ||
          fail "$n: bad frame $k is not an outage row"
      done
    done
    ;;
  crashes)
    # Inputs that used to crash or abort inside ViSP/AprilTag/GSL: a clear error naming the input instead.
    expect_error "recorder --blur 50" 2 "--blur 50 .*blur sigma 50" -- "$RECORDER" --scenario gate --out rec --blur 50
    [ -e rec ] && fail "recorder --blur 50 created its output folder"
    # An image the renderer cannot make (focal lengths scaled with it, so that the field of view is plausible).
    expect_error "runner image_w=33000" 2 "image_w.*33000x" -- "$RUNNER" --scenario stationary --controller ibvs \
      --target apriltag --set image_w=33000 --set fx=16000 --set duration=0.1 --no-plots --out r1
    expect_error "runner 100000x100000" 2 "image_w.*100000x100000" -- "$RUNNER" --scenario stationary \
      --controller ibvs --target apriltag --set image_w=100000 --set image_h=100000 --set fx=50000 --set fy=50000 \
      --set duration=0.1 --no-plots --out r2
    [ -e r1 ] || [ -e r2 ] && fail "runner created its output folder for a refused image size"
    # Intrinsics that make no plausible camera with the image size (field of view outside [1, 170] deg).
    expect_error "runner fx=1e-9" 2 "parameter 'fx'.*field of view" -- "$RUNNER" --scenario stationary \
      --controller ibvs --set fx=1e-9 --set duration=0.1 --no-plots --out r3
    expect_error "runner fy=1e6" 2 "parameter 'fy'.*field of view" -- "$RUNNER" --scenario stationary \
      --controller ibvs --set fy=1e6 --set duration=0.1 --no-plots --out r3
    I=/usr/share/visp-images-data/ViSP-images/AprilTag/AprilTag.pgm
    expect_error "feature --tag-size 1e-300" 2 "tag size 1e-300" -- "$FEATURE" --image "$I" --tag-size 1e-300 \
      --fx 615 --fy 615 --u0 312 --v0 243
    { printf 'P5\n40000 8\n255\n'; head -c 320000 /dev/zero; } > wide.pgm
    expect_error "feature on a 40000x8 image" 2 "40000x8" -- "$FEATURE" --image wide.pgm --tag-size 0.05 \
      --fx 615 --fy 615 --u0 1 --v0 1
    # Images AprilTag cannot handle (1x1: endless loop, 6x2: crash) are refused.
    { printf 'P5\n1 1\n255\n'; printf 'x'; } > one.pgm
    expect_error "feature on a 1x1 image" 2 "1x1" -- "$FEATURE" --image one.pgm --tag-size 0.05 --fx 615 --fy 615 \
      --u0 1 --v0 1
    # A small PNG that declares a 100000x100000 image is refused before it is decoded.
    cp "$SRC/test/fuzz/corpus-png_frame/declares_huge" huge.png
    expect_error "feature on a PNG declaring 100000x100000" 2 "100000x100000" -- "$FEATURE" --image huge.png \
      --tag-size 0.05 --fx 615 --fy 615 --u0 1 --v0 1
    copy_seq nanpx 2
    sed -i 's#<px>188</px>#<px>nan</px>#' nanpx/camera.xml
    copy_seq tinytag 2
    sed -i 's/"tag_size": 0.5/"tag_size": 1e-300/' tinytag/sequence.json
    for p in "$NMPCREC" "$IBVSREC"; do
      expect_error "$(basename "$p") camera.xml px=nan" 2 "px = nan|px" -- "$p" --input nanpx --out o1
      expect_error "$(basename "$p") tag_size 1e-300" 2 "tag.size 1e-300" -- "$p" --input tinytag --out o2
    done
    ;;
  silent-garbage)
    # Values that used to run to a wrong result with exit 0: refused with a message naming them.
    R=("$RUNNER" --scenario stationary --controller ibvs --no-plots)
    expect_error "runner dt=1e-9" 2 "'duration'.*'dt'.*steps" -- "${R[@]}" --set duration=3 --set dt=1e-9 --out a
    expect_error "runner duration=2 dt=1e-9" 2 "steps" -- "${R[@]}" --set duration=2 --set dt=1e-9 --out a
    expect_error "runner target_x=1e308" 2 "target_x" -- "${R[@]}" --set target_x=1e308 --out a
    expect_error "runner pixel_noise=1e308" 2 "pixel_noise" -- "${R[@]}" --set pixel_noise=1e308 --out a
    [ -e a ] && fail "runner created its output folder for a refused parameter"
    I=/usr/share/visp-images-data/ViSP-images/AprilTag/AprilTag.pgm
    expect_error "feature --u0 1e308" 2 "u0 = 1e\\+308" -- "$FEATURE" --image "$I" --tag-size 0.05 --fx 615 --fy 615 \
      --u0 1e308 --v0 243
    expect_error "servoSimu --rotation 30deg" 2 "--rotation.*30deg" -- "$SERVO" --rotation 30deg --out s
    expect_error "servoSimu --max-iter 5.9xyz" 2 "--max-iter.*5.9xyz" -- "$SERVO" --max-iter 5.9xyz --out s
    expect_error "recorder --duration 0" 2 "--duration" -- "$RECORDER" --scenario gate --out rec --duration 0
    expect_error "recorder --duration -1" 2 "--duration" -- "$RECORDER" --scenario gate --out rec --duration -1
    expect_error "recorder --seed -1" 2 "--seed.*-1" -- "$RECORDER" --scenario gate --out rec --seed -1
    expect_error "recorder --background missing" 2 "missing.png" -- "$RECORDER" --scenario gate --out rec \
      --background "$WORK/missing.png"
    [ -e rec ] && fail "recorder created its output folder for a refused option"
    copy_seq seq 3
    for h in 0 -1 1e12 2.5; do
      expect_error "nmpc --horizon $h" 2 "--horizon.*$h" -- "$NMPCREC" --input seq --out o --horizon "$h"
    done
    for p in "$NMPCREC" "$IBVSREC"; do
      n=$(basename "$p")
      for m in -3 1e20 0; do
        expect_error "$n --max-frames $m" 2 "--max-frames.*$m" -- "$p" --input seq --out o --max-frames "$m"
      done
      # An --input that is not a folder: missing, a file, a link loop (a bad input: exit 2, the reason named).
      ln -sfn loop loop
      expect_error "$n --input missing" 2 "--input.*No such file" -- "$p" --input no-such-seq --out o
      expect_error "$n --input a file" 2 "--input.*not a folder" -- "$p" --input seq/states.csv --out o
      expect_error "$n --input a link loop" 2 "--input.*symbolic links" -- "$p" --input loop --out o
    done
    # The sequence files are checked by vpAprilTagSequence, the same for both tutorials: one of them here.
    p="$NMPCREC"; n=$(basename "$p")
    # edit_seq NAME COMMAND: a copy of seq changed by COMMAND (run inside the copy); the program must refuse it.
    edit_seq() {
      rm -rf "bad-$1"; cp -r seq "bad-$1"; (cd "bad-$1" && eval "$2")
      expect_error "$n: $1" 2 "$3" -- "$p" --input "bad-$1" --out "o-$1"
    }
    edit_seq tag-id 'sed -i "s/\"tag_id\": 0/\"tag_id\": 1e20/" sequence.json' "tag_id"
    edit_seq r-star-0 'sed -i "s/\"r_star\": 2/\"r_star\": 0/" sequence.json' "r_star"
    edit_seq r-star-neg 'sed -i "s/\"r_star\": 2/\"r_star\": -2/" sequence.json' "r_star"
    edit_seq px-neg 'sed -i "s#<px>188</px>#<px>-188</px>#" camera.xml' "px = -188"
    edit_seq no-v_z "cut -d, -f5 --complement states.csv > s && mv s states.csv" "missing column v_z"
    edit_seq extra-col "sed -i 's/^\\([^,]*,[^,]*,[^,]*\\),/\\1,extra,/' states.csv" "not a number|column"
    edit_seq dup-col "sed -i '1s/true_u/v_x/' states.csv" "appears twice|missing column true_u"
    edit_seq short-row "sed -i '3s/,[^,]*\$//' states.csv" "line 3: 25 cells"
    edit_seq fewer-rows "sed -i '\$d' states.csv" "2 rows but sequence.json says .frames.: 3"
    edit_seq swapped "awk 'NR == 2 {a = \$0; next} NR == 3 {print; print a; next} {print}' states.csv > s && mv s states.csv" "frame 1 where frame 0"
    edit_seq dup-header "sed -i '3i $(head -1 seq/states.csv)' states.csv" "line 3: column 1 is .frame., not a number"
    # Columns are found by name: moving v_x last or inserting a column is accepted (the states are compared with the
    # original ones in testAprilTagSequence; the NMPC commands are not bit-reproducible under its time cap).
    rm -rf moved; cp -r seq moved
    awk -F, -v OFS=, '{t = $3; for (i = 3; i < NF; ++i) $i = $(i + 1); $NF = t; print}' seq/states.csv |
      awk -F, -v OFS=, '{$2 = $2 "," (NR == 1 ? "note" : 0); print}' > moved/states.csv
    expect_ok "$n: v_x last, column inserted" -- "$p" --input moved --out "o-moved-$n"
    ;;
  hang)
    # A huge --save-frames used to loop for minutes per frame: now each frame is saved at most once.
    copy_seq seq 3
    for p in "$NMPCREC" "$IBVSREC"; do
      n=$(basename "$p")
      SECONDS=0
      expect_ok "$n --save-frames 2000000000" -- "$p" --input seq --out "o-$n" --save-frames 2000000000
      [ "$SECONDS" -le 20 ] || fail "$n --save-frames 2000000000 took $SECONDS s"
      [ "$(ls "o-$n"/annotated_*.png | wc -l)" = 3 ] || fail "$n: expected one annotated frame per frame"
      expect_error "$n --save-frames 1e20" 2 "--save-frames.*1e20" -- "$p" --input seq --out "o2-$n" --save-frames 1e20
    done
    ;;
  atomic-outputs)
    # A killed run is marked and leaves no complete-looking result; earlier results do not mix with new ones.
    expect_ok "nmpc recorded, complete run" -- "$NMPCREC" --input "$SRC/data/gate" --out run --max-frames 5
    [ -f run/summary.json ] && [ ! -e run/INCOMPLETE ] || fail "complete run: no summary.json or INCOMPLETE left"
    [ -f run/annotated_000004.png ] || fail "complete run: annotated_000004.png missing"
    "$NMPCREC" --input "$SRC/data/gate" --out run > /dev/null 2>&1 &
    pid=$!
    for _ in $(seq 50); do [ -e run/commands.partial.csv ] && break; sleep 0.1; done
    kill -KILL "$pid"; wait "$pid" 2> /dev/null
    [ -e run/INCOMPLETE ] || fail "killed run: no INCOMPLETE marker"
    [ -e run/summary.json ] && fail "killed run: the previous summary.json is still there"
    [ -e run/commands.csv ] && fail "killed run: commands.csv looks complete"
    [ -e run/annotated_000004.png ] && fail "killed run: stale annotated frame of the previous run"
    expect_ok "nmpc recorded, after the killed run" -- "$NMPCREC" --input "$SRC/data/gate" --out run --max-frames 3
    [ -e run/INCOMPLETE ] || [ -e run/commands.partial.csv ] && fail "rerun: marker or partial file left"
    [ "$(ls run | sort | tr '\n' ' ')" = "annotated_000000.png annotated_000001.png annotated_000002.png commands.csv summary.json " ] ||
      fail "rerun: unexpected files $(ls run | tr '\n' ' ')"
    grep -q '"complete": true' run/summary.json || fail "summary.json does not say complete"
    # A folder holding anything else is refused and left as it was.
    mkdir mine && echo keep > mine/notes.txt
    for p in "$NMPCREC" "$IBVSREC"; do
      expect_error "$(basename "$p") into a foreign folder" 2 "notes.txt" -- "$p" --input "$SRC/data/gate" --out mine
    done
    expect_error "runner into a foreign folder" 2 "notes.txt" -- "$RUNNER" --scenario stationary --controller ibvs \
      --set duration=0.5 --no-plots --out mine
    expect_error "montecarlo into a foreign folder" 2 "notes.txt" -- "$MC" --runs 1 --seed 1 --controller ibvs \
      --duration 0.5 --threads 1 --no-plot --out mine
    expect_error "recorder into a foreign folder" 2 "notes.txt" -- "$RECORDER" --scenario gate --duration 0.1 \
      --out mine
    [ "$(ls mine)" = notes.txt ] || fail "a refused folder was changed: $(ls mine | tr '\n' ' ')"
    # The recorder replaces a previous, longer recording entirely.
    expect_ok "recorder 0.25 s" -- "$RECORDER" --scenario gate --duration 0.25 --out rec
    expect_ok "recorder 0.1 s" -- "$RECORDER" --scenario gate --duration 0.1 --out rec
    [ "$(ls rec | sort | tr '\n' ' ')" = "000000.png 000001.png camera.xml sequence.json states.csv " ] ||
      fail "recorder rerun: unexpected files $(ls rec | tr '\n' ' ')"
    # One bad state row (NaN quaternion) is one bad frame, not an aborted run.
    copy_seq nanq 4
    awk -F, -v OFS=, 'NR == 3 {$6 = "nan"} {print}' "$SRC/data/gate/states.csv" | head -n 5 > nanq/states.csv
    for p in "$NMPCREC" "$IBVSREC"; do
      n=$(basename "$p")
      expect_ok "$n NaN quaternion row" -- "$p" --input nanq --out "q-$n"
      grep -q "frame 1 .*bad_state" "$WORK/stderr" || fail "$n: bad state row not reported"
      grep -q '"bad_frames": 1' "q-$n/summary.json" || fail "$n: bad state row not counted"
      [ "$(wc -l < "q-$n/commands.csv")" = 5 ] || fail "$n: commands.csv does not have the 4 frames"
    done
    ;;
  uniform)
    # Every program's command line behaves alike (CLI11, common/vpProgramCli.h): -h and --help print the usage on
    # stdout and exit 0; an unknown option, a stray argument, a missing value or a malformed number prints
    # "error: ..." naming it and the help hint on stderr and exits 2, and nothing is written.
    CLOSEDLOOP="$BIN/nmpc-closed-loop"
    # uniform_cli PROGRAM OPTION_TAKING_A_NUMBER PATTERN_OF_ITS_ERROR (empty: no such option)
    uniform_cli() {
      local p="$1" opt="$2" n; n=$(basename "$1")
      [ -x "$p" ] || { fail "$n: not built"; return; }
      for h in -h --help; do
        expect_ok "$n $h" -- "$p" "$h"
        grep -q "^Usage: $n" "$WORK/stdout" || fail "$n $h: no 'Usage: $n' on stdout"
        grep -q -- "-h,--help" "$WORK/stdout" || fail "$n $h: the usage does not list -h,--help"
        [ -s "$WORK/stderr" ] && fail "$n $h: prints on stderr: $(head -3 "$WORK/stderr")"
      done
      rm -rf "$WORK/empty"; mkdir "$WORK/empty"; cd "$WORK/empty" || return
      expect_error "$n --no-such-option" 2 "^error: .*--no-such-option" -- "$p" --no-such-option
      grep -q "^Run $n --help for more information" "$WORK/stderr" || fail "$n: no help hint after an error"
      expect_error "$n stray arguments" 2 "^error: .*(not expected|stray)" -- "$p" stray1 stray2 stray3 stray4 \
        stray5 stray6
      if [ -n "$opt" ]; then
        expect_error "$n $opt 12abc" 2 "^error: .*$opt.*12abc" -- "$p" "$opt" 12abc
        expect_error "$n $opt without its value" 2 "^error: .*$opt" -- "$p" "$opt"
      fi
      [ -z "$(ls -A)" ] && ! grep -q . "$WORK/stdout" || fail "$n: a refused command line wrote $(ls -A) $(head -3 "$WORK/stdout")"
      cd "$WORK" || exit 1
    }
    uniform_cli "$RUNNER" --target
    uniform_cli "$MC" --runs
    uniform_cli "$NMPCREC" --max-frames
    uniform_cli "$IBVSREC" --lambda
    uniform_cli "$RECORDER" --noise
    uniform_cli "$FEATURE" --fx
    uniform_cli "$SERVO" --dt
    uniform_cli "$SERVONMPC" --horizon
    uniform_cli "$CLOSEDLOOP" ""
    [ -x "$LIVE" ] && uniform_cli "$LIVE" --max-frames
    # Values out of range and malformed parameters are errors (exit 2) too, naming the option.
    expect_error "runner --set duration=12abc" 2 "12abc.*duration" -- "$RUNNER" --set duration=12abc --out o
    expect_error "runner --set nothing" 2 "--set.*name=value" -- "$RUNNER" --set nothing --out o
    expect_error "runner --controller pid" 2 "--controller.*pid" -- "$RUNNER" --controller pid --out o
    expect_error "servoSimu --depth 0" 2 "--depth.*0" -- "$SERVO" --depth 0 --out o
    expect_error "servoSimuNMPC --horizon 0" 2 "--horizon.*0" -- "$SERVONMPC" --horizon 0 --out o
    expect_error "servoSimuNMPC --vmax 1x" 2 "--vmax.*1x" -- "$SERVONMPC" --vmax 1x --out o
    expect_error "closed-loop horizon 0" 2 "horizon.*0" -- "$CLOSEDLOOP" stationary 0
    expect_error "closed-loop unknown key" 2 "unknown key 'wat'" -- "$CLOSEDLOOP" stationary 10 ttc actual wat=1
    expect_error "closed-loop bad value" 2 "dur.*2s" -- "$CLOSEDLOOP" stationary 10 ttc actual dur=2s
    expect_error "closed-loop bad constraint" 2 "constraint.*tcc" -- "$CLOSEDLOOP" stationary 10 tcc
    [ -e o ] && fail "a refused command line created its output folder"
    ;;
  small)
    # nmpc-montecarlo -h is help (exit 0), no arguments is a usage error, not a 200-run campaign in ./montecarlo.
    expect_ok "montecarlo -h" -- "$MC" -h
    grep -q "Usage: nmpc-montecarlo" "$WORK/stdout" || fail "montecarlo -h prints no usage"
    grep -q "error" "$WORK/stdout" "$WORK/stderr" && fail "montecarlo -h prints an error"
    expect_error "montecarlo without arguments" 2 "Usage: nmpc-montecarlo" -- "$MC"
    [ -e montecarlo ] && fail "montecarlo without arguments created ./montecarlo"
    expect_error "montecarlo --out ''" 2 "--out needs a folder name" -- "$MC" --runs 1 --out ""
    # --set: the scenario runner's names and checks, every preset a run may fly (r_min = 2.5 is not below gate's r*).
    expect_error "montecarlo --set unknown" 2 "unknown parameter 'wat'" -- "$MC" --runs 1 --set wat=1 --out o
    expect_error "montecarlo --set horizon 0" 2 "nmpc_horizon" -- "$MC" --runs 1 --set nmpc_horizon=0 --out o
    expect_error "montecarlo --set r_min" 2 "r_min" -- "$MC" --runs 1 --set constraint=distance --set r_min=2.5 \
      --out o
    expect_error "montecarlo --set nmpc_solver" 2 "nmpc_solver" -- "$MC" --runs 1 --set nmpc_solver=multiple --out o
    expect_error "montecarlo --set nmpc_time_cap 0" 2 "nmpc_time_cap" -- "$MC" --runs 1 --set nmpc_time_cap=0 \
      --out o
    [ -e o ] && fail "montecarlo created its output folder for a refused --set"
    # --disturbances LIST: unknown, misplaced or empty class lists, and together with --no-disturbances.
    expect_error "montecarlo --disturbances foo" 2 "unknown or misplaced entry 'foo'" -- "$MC" --runs 1 \
      --disturbances foo --out o
    expect_error "montecarlo --disturbances noise,all" 2 "misplaced entry 'all'" -- "$MC" --runs 1 \
      --disturbances noise,all --out o
    expect_error "montecarlo --disturbances ''" 2 "empty list" -- "$MC" --runs 1 --disturbances "" --out o
    expect_error "montecarlo --disturbances with --no-disturbances" 2 "excludes" -- "$MC" --runs 1 \
      --disturbances noise --no-disturbances --out o
    [ -e o ] && fail "montecarlo created its output folder for a refused --disturbances"
    # --shard I/N and --merge: malformed or impossible shards and mixed modes are command-line errors.
    for sh in 0/4 5/4 3 a/4 2/0; do
      expect_error "montecarlo --shard $sh" 2 "--shard" -- "$MC" --runs 4 --shard "$sh" --out sh
    done
    expect_error "montecarlo --shard 2/8 of 4 runs" 2 "more shards than the 4 runs" -- "$MC" --runs 4 --shard 2/8 \
      --out sh
    expect_error "montecarlo --merge with --seed" 2 "--merge .*--seed cannot be given" -- "$MC" --merge a b --seed 3 \
      --out sh
    [ -e sh ] && fail "montecarlo created its output folder for a refused --shard/--merge"
    # A value only the image-in-the-loop target refuses is still refused before the output folder exists.
    expect_error "runner refusing the AprilTag image" 2 "33000x" -- "$RUNNER" --scenario stationary --controller ibvs \
      --target apriltag --set image_w=33000 --set fx=16000 --set duration=0.1 --no-plots --out failed
    [ -e failed ] && fail "refused runner run left its output folder"
    ;;
  *)
    echo "unknown case $CASE" >&2; exit 2 ;;
esac
[ "$fails" = 0 ] && echo "$CASE: ok"
exit $((fails > 0))
