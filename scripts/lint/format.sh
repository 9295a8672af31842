#!/usr/bin/env bash
# clang-format (.clang-format) over the lines a change touches, by hand before landing:
#   scripts/lint/format.sh [BASE]     (BASE: main by default)
# Prints the layout clang-format-14 wants for the C++ lines changed since BASE (committed or
# not) and exits non-zero when there is any; --fix applies it instead. The tree as a whole is
# not reformatted: the lines nobody touches keep their layout (README.md, Lint).
set -euo pipefail
cd "$(dirname "$0")/../.."
fix=0
if [ "${1:-}" = "--fix" ]; then fix=1; shift; fi
base=${1:-main}
./scripts/install-packages.sh scripts/packages/lint.txt
git rev-parse --verify --quiet "$base^{commit}" >/dev/null || { echo "format: no commit '$base'" >&2; exit 2; }
args=(--binary clang-format-14 --extensions cpp,hpp,h,cc --style file "$base")
if [ "$fix" = 1 ]; then
  git-clang-format-14 "${args[@]}"
  exit 0
fi
out=$(git-clang-format-14 --diff "${args[@]}" || true)
case "$out" in
  ""|"no modified files to format"|"clang-format did not modify any files") echo "format: the changed lines follow .clang-format"; exit 0 ;;
esac
printf '%s\n' "$out"
echo "format: the changed lines above do not follow .clang-format (scripts/lint/format.sh --fix $base)" >&2
exit 1
