#!/usr/bin/env bash
# Builds the libFuzzer target with clang (ASan + UBSan + libFuzzer) in its own build directory and runs it for a
# bounded time.  Usage: test/fuzz/run_fuzz.sh [SECONDS (default 60)] [BUILD_DIR (default build-fuzz)] [JOBS (default 2)]
# Findings: crash-*/leak-*/timeout-* files in the fuzz working directory (BUILD_DIR/fuzz-out); exit code != 0.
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
# Everything instrumented for coverage and the sanitizers; only the fuzz target links libFuzzer's main.
FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g -O1"
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER="$CC_BIN" \
    -DCMAKE_CXX_COMPILER="$CXX_BIN" -DCMAKE_CXX_FLAGS="$FLAGS" -DCMAKE_C_FLAGS="$FLAGS" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DVISPNMPC_BUILD_FUZZERS=ON
fi
cmake --build "$BUILD_DIR" -j "$JOBS" --target fuzz_feature_task
OUT="$BUILD_DIR/fuzz-out"
mkdir -p "$OUT/corpus"
cd "$OUT"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
"$BUILD_DIR/bin/fuzz_feature_task" -max_total_time="$SECONDS_MAX" -rss_limit_mb=4096 -print_final_stats=1 \
  "$OUT/corpus" "$ROOT/test/fuzz/corpus"
