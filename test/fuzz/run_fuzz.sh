#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan + libFuzzer) in their own build directory and runs each of
# them for a bounded time, one after the other:
#   fuzz_feature_task                      the feature and NMPC task APIs (corpus test/fuzz/corpus)
#   fuzz_camera_xml, fuzz_sequence_json,   every file the recorded-sequence programs read
#   fuzz_states_csv, fuzz_png_frame        (corpora test/fuzz/corpus-<file>)
# Usage: test/fuzz/run_fuzz.sh [SECONDS per target (default 60)] [BUILD_DIR (default build-fuzz)] [JOBS (default 2)]
# Findings: crash-*/leak-*/timeout-*/oom-* files in BUILD_DIR/fuzz-out/<target>; exit code != 0 if any target found one.
# BUILD_DIR is new, empty or a CMake build folder (a folder holding anything else is refused, exit 2); each run's
# log is a new file BUILD_DIR/fuzz-out/<target>/log-<UTC time>-<pid>.txt (never over an existing file).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
SECONDS_MAX="${1:-60}"
BUILD_DIR="${2:-$ROOT/build-fuzz}"
JOBS="${3:-2}"
CXX_BIN="$(command -v clang++ || command -v clang++-14 || true)"
CC_BIN="$(command -v clang || command -v clang-14 || true)"
if [ -z "$CXX_BIN" ] || [ -z "$CC_BIN" ]; then
  echo "[fuzz] clang not found: apt-get install clang libclang-rt-14-dev" >&2
  exit 2
fi
# Everything instrumented for coverage and the sanitizers; only the fuzz targets link libFuzzer's main.
if [ -e "$BUILD_DIR" ] && [ ! -f "$BUILD_DIR/CMakeCache.txt" ] && [ -n "$(ls -A "$BUILD_DIR" 2>&1)" ]; then
  echo "[fuzz] error: $BUILD_DIR is not empty and not a CMake build folder: not used" >&2
  exit 2
fi
FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g -O1"
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER="$CC_BIN" \
    -DCMAKE_CXX_COMPILER="$CXX_BIN" -DCMAKE_CXX_FLAGS="$FLAGS" -DCMAKE_C_FLAGS="$FLAGS" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DVISPNMPC_BUILD_FUZZERS=ON
fi
# FUZZ_TARGETS="fuzz_png_frame ..." runs a subset.
read -r -a TARGETS <<< "${FUZZ_TARGETS:-fuzz_feature_task fuzz_camera_xml fuzz_sequence_json fuzz_states_csv fuzz_png_frame}"
cmake --build "$BUILD_DIR" -j "$JOBS" --target "${TARGETS[@]}"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
status=0
set -o noclobber # a log is a new file: the shell's > then refuses an existing one
for t in "${TARGETS[@]}"; do
  seeds="$ROOT/test/fuzz/corpus"
  [ "$t" = fuzz_feature_task ] || seeds="$ROOT/test/fuzz/corpus-${t#fuzz_}"
  OUT="$BUILD_DIR/fuzz-out/$t"
  mkdir -p "$OUT/corpus"
  LOG="$OUT/log-$(date -u +%Y%m%dT%H%M%SZ)-$$.txt"
  echo "[fuzz] $t for $SECONDS_MAX s (seeds $seeds)" >&2
  if ! (cd "$OUT" && "$BUILD_DIR/bin/$t" -max_total_time="$SECONDS_MAX" -rss_limit_mb=4096 -print_final_stats=1 \
    "$OUT/corpus" "$seeds" > "$LOG" 2>&1); then
    echo "[fuzz] $t: FINDING (see $LOG and $OUT/crash-*)" >&2
    tail -40 "$LOG" >&2
    status=1
  else
    echo "[fuzz] $t: $(grep -E 'stat::number_of_executed_units' "$LOG" | tail -1), no finding" >&2
  fi
done
exit "$status"
