#!/usr/bin/env bash
# The format check of ./run test: every C++ source and header of the project against .clang-format (clang-format's
# dry run, which fails on any difference) and no line over the 120 columns of .clang-format.
# Usage: tools/check_format.sh CLANG_FORMAT
set -euo pipefail
CF="$1"
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
mapfile -t files < <(find modules apps common tutorial example test python -type f \( -name '*.cpp' -o -name '*.h' \) \
  -not -path '*/corpus/*' | sort)
bad=0
for f in "${files[@]}"; do
  if ! "$CF" --style=file --dry-run -Werror "$f" > /dev/null 2>&1; then
    echo "not formatted: $f (run: $CF -i $f)"
    bad=1
  fi
done
if awk 'length > 120 { print FILENAME ":" FNR ": " length " columns"; found = 1 } END { exit !found }' "${files[@]}"; then
  bad=1
fi
[ "$bad" = 0 ] && echo "format: ${#files[@]} files formatted, none over 120 columns"
exit "$bad"
