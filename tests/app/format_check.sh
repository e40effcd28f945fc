#!/usr/bin/env bash
# The tree's C++ is formatted by .clang-format: every tracked .cpp/.hpp outside the folders still
# pending their formatting commit must come out of clang-format unchanged. Pending (formatted after
# the coupled solver's open work, issues 24 and 25, has landed there, so that the two do not touch
# the same files at once): src/fluid, src/coupling, include/tumbler/fluid, include/tumbler/coupling,
# tests/fluid, tests/coupling. Fix a failure with: clang-format-14 -i FILE...
# Args: source-folder
set -euo pipefail
source "$(dirname "$0")/../support/checks.sh"
src=$1
fmt=$(command -v clang-format-14 || command -v clang-format || true)
[ -n "$fmt" ] || { bad "no clang-format (tools/bootstrap.sh installs clang-format-14)"; finish; }
cd "$src"
files=$(git ls-files '*.cpp' '*.hpp' 2>/dev/null || find src include tests bench tools -name '*.cpp' -o -name '*.hpp')
keep=()
for f in $files; do
  case "$f" in src/fluid/* | src/coupling/* | include/tumbler/fluid/* | include/tumbler/coupling/* | tests/fluid/* | tests/coupling/*) continue ;; esac
  keep+=("$f")
done
# one run over every file; each unformatted file is named in its "code should be clang-formatted" lines
unformatted=$("$fmt" --dry-run "${keep[@]}" 2>&1 | grep -oE '^[^:]+:[0-9]+:[0-9]+: (error|warning): code should be clang-formatted' | cut -d: -f1 | sort -u || true)
for f in "${keep[@]}"; do
  if grep -qxF -- "$f" <<<"$unformatted"; then bad "$f is not formatted ($fmt -i $f)"; else ok; fi
done
finish
