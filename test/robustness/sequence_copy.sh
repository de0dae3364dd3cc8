# Sourced by cli_checks.sh and output_policy.sh (which set WORK and SRC): a copy of the first frames of the recorded
# sequence data/gate, for editing.
copy_seq() { # copy_seq NAME FRAMES
  local d="$WORK/$1" n="$2"
  mkdir -p "$d"
  cp "$SRC/data/gate/camera.xml" "$SRC/data/gate/sequence.json" "$d/"
  head -n $((n + 1)) "$SRC/data/gate/states.csv" > "$d/states.csv"
  for ((k = 0; k < n; ++k)); do cp "$SRC/data/gate/$(printf %06d $k).png" "$d/"; done
  sed -i "s/\"frames\": [0-9]*/\"frames\": $n/" "$d/sequence.json"
}
