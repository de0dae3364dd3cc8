#!/usr/bin/env bash
# Behaviour checks of the programs on bad inputs: exit code, the message naming the input, files written or not.
# Usage: cli_checks.sh CASE BIN_DIR WORK_DIR SOURCE_DIR   (one ctest per CASE, see CMakeLists.txt)
set -uo pipefail
CASE="$1"; BIN="$2"; WORK="$3/$1"; SRC="$4"
rm -rf "$WORK"; mkdir -p "$WORK"; cd "$WORK" || exit 1
RUNNER="$BIN/tutorial-nmpc-quadrotor"; MC="$BIN/nmpc-montecarlo"
NMPCREC="$BIN/tutorial-nmpc-apriltag-recorded"; IBVSREC="$BIN/tutorial-ibvs-sphere-so3-apriltag-recorded"
RECORDER="$BIN/tutorial-apriltag-record-sequence"; FEATURE="$BIN/tutorial-apriltag-sphere-feature"
SERVO="$BIN/servoSimuSphereSO3FourPointsCamVelocity"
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
# A copy of the first frames of a recorded sequence, for editing.
copy_seq() { # copy_seq NAME FRAMES
  local d="$WORK/$1" n="$2"
  mkdir -p "$d"
  cp "$SRC/data/gate/camera.xml" "$SRC/data/gate/sequence.json" "$d/"
  head -n $((n + 1)) "$SRC/data/gate/states.csv" > "$d/states.csv"
  for ((k = 0; k < n; ++k)); do cp "$SRC/data/gate/$(printf %06d $k).png" "$d/"; done
  sed -i "s/\"frames\": [0-9]*/\"frames\": $n/" "$d/sequence.json"
}

case "$CASE" in
  shell-injection)
    # The output folder goes to the plotting script as one argument: shell syntax in it is not run.
    for out in 'o$(touch PWNED)' 'o";touch PWNED;echo "' "o'\`touch PWNED\`'"; do
      expect_ok "runner --out $out" -- "$RUNNER" --scenario stationary --controller ibvs --set duration=1 --out "$out"
      [ -f "$out/metrics.json" ] && [ -f "$out/trajectory.png" ] || fail "runner --out $out: no metrics/figures there"
      expect_ok "montecarlo --out $out" -- "$MC" --runs 1 --seed 1 --controller ibvs --duration 1 --threads 1 \
        --out "mc-$out"
      [ -f "mc-$out/summary.json" ] || fail "montecarlo --out $out: no summary.json there"
    done
    [ -e PWNED ] && fail "a shell ran text of --out (PWNED exists)"
    ;;
  *)
    echo "unknown case $CASE" >&2; exit 2 ;;
esac
[ "$fails" = 0 ] && echo "$CASE: ok"
exit $((fails > 0))
