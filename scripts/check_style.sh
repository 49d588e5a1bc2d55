#!/usr/bin/env bash
# The C++ sources keep .clang-format's style and stay short (docs/architecture.md, "Style"):
#   scripts/check_style.sh [SOURCE_DIR]   exit 1 naming each file that is off (clang-format-14)
#   scripts/check_style.sh --fix          reformat every source in place
set -euo pipefail
fix=0
if [ "${1:-}" = "--fix" ]; then fix=1; shift; fi
cd "${1:-$(dirname "${BASH_SOURCE[0]}")/..}"
max_lines=450
format=$(command -v clang-format || true)
if [ -z "$format" ]; then
  echo "clang-format is not installed (scripts/setup.sh test installs it)" >&2
  exit 1
fi
mapfile -d '' sources < <(find core sim experiments viewer app maps sensors vehicles plugins tests docs/examples \
                               \( -name '*.cpp' -o -name '*.h' \) -print0 | sort -z)
if [ "$fix" -eq 1 ]; then
  "$format" --style=file -i "${sources[@]}"
  echo "reformatted ${#sources[@]} files"
  exit 0
fi
bad=0
for file in "${sources[@]}"; do
  if ! "$format" --style=file --dry-run --Werror "$file" >/dev/null 2>&1; then
    echo "not formatted: $file (scripts/check_style.sh --fix; first difference below)"
    "$format" --style=file "$file" | diff "$file" - | head -6 || true
    bad=1
  fi
  lines=$(wc -l < "$file")
  if [ "$lines" -gt "$max_lines" ]; then
    echo "too long: $file has $lines lines (at most $max_lines: split it by job)"
    bad=1
  fi
done
[ "$bad" -eq 0 ] && echo "ok: ${#sources[@]} C++ files formatted by .clang-format, none over $max_lines lines"
exit "$bad"
