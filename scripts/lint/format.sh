#!/usr/bin/env bash
# clang-format (.clang-format) check:
#   scripts/lint/format.sh [--fix] [BASE]   the C++ lines changed since BASE (main by default),
#                                           committed or not: before landing a change
#   scripts/lint/format.sh [--fix] --all    every C++ file git tracks: what CI checks
#                                           (scripts/ci/15-lint.sh)
# Prints the layout clang-format-14 wants (per changed line, or the files that differ with
# --all) and exits non-zero when there is any; --fix applies it instead.
set -euo pipefail
cd "$(dirname "$0")/../.."
fix=0
if [ "${1:-}" = "--fix" ]; then fix=1; shift; fi
base=${1:-main}
./scripts/install-packages.sh scripts/packages/lint.txt

if [ "$base" = "--all" ]; then
  mapfile -d '' files < <(git ls-files -z -- '*.cpp' '*.hpp' '*.h' '*.cc')
  [ ${#files[@]} -gt 0 ] || { echo "format: git tracks no C++ file here" >&2; exit 2; }
  if [ "$fix" = 1 ]; then
    clang-format-14 --style=file -i "${files[@]}"
    exit 0
  fi
  status=0
  out=$(clang-format-14 --style=file --dry-run --Werror "${files[@]}" 2>&1) || status=$?
  if [ "$status" -eq 0 ]; then
    echo "format: all ${#files[@]} C++ files follow .clang-format"
    exit 0
  fi
  differing=$(printf '%s\n' "$out" | sed -n 's/^\([^:]*\):[0-9]*:[0-9]*: error: code should be clang-formatted.*/\1/p' | sort -u)
  if [ -n "$differing" ]; then
    printf '%s\n' "$differing"
    echo "format: the $(printf '%s\n' "$differing" | wc -l) files above (of ${#files[@]}) do not follow .clang-format" \
         "(scripts/lint/format.sh --fix --all)" >&2
  else
    printf '%s\n' "$out" >&2
    echo "format: clang-format-14 failed (exit $status)" >&2
  fi
  exit 1
fi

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
