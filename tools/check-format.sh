#!/usr/bin/env bash
# The layout check of the test command: every C++ file the repository tracks is as
# clang-format (.clang-format) writes it. Prints the files that are not and fails; with --fix,
# rewrites them in place instead.
set -euo pipefail
cd "$(dirname "$0")/.."
fix=0
[ "${1:-}" = "--fix" ] && fix=1
mapfile -t files < <(git ls-files --cached --others --exclude-standard '*.cpp' '*.hpp' '*.inl' '*.h' | sort -u | while read -r f; do [ -f "$f" ] && echo "$f"; done)
if [ "$fix" -eq 1 ]; then
  clang-format -i --style=file "${files[@]}"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  if ! clang-format --style=file --dry-run -Werror "$f" >/dev/null 2>&1; then bad+=("$f"); fi
done
if [ "${#bad[@]}" -gt 0 ]; then
  echo "check-format: ${#bad[@]} file(s) not as clang-format writes them (tools/check-format.sh --fix):" >&2
  printf '  %s\n' "${bad[@]}" >&2
  exit 1
fi
echo "check-format: ${#files[@]} files as clang-format writes them"
