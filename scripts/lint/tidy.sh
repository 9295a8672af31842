#!/usr/bin/env bash
# clang-tidy (.clang-tidy's checks) over the library's sources:
#   scripts/lint/tidy.sh [-j N] [FILE_REGEX]
# Configures the release preset for its compile_commands.json, then runs run-clang-tidy-14 on
# every source under src/ of the modules CMakeLists.txt lists in CGRASP_MODULES (their runtime
# targets and their simulator and benchmark components) that matches FILE_REGEX (all by
# default), with the headers of those modules. Exits non-zero on any warning. CI runs it over the whole library
# (scripts/ci/15-lint.sh; its time is in docs/benchmarks.md, Lint). The OpenNI2 grabber
# (hal/src/camera/openni2/) is checked only in a build with CGRASP_WITH_OPENNI2=ON: without
# that option it is not compiled, so it has no compile command.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
jobs=$(nproc)
if [ "${1:-}" = "-j" ]; then jobs=$2; shift 2; fi
filter=${1:-.}
./scripts/install-packages.sh scripts/packages/lint.txt
cmake --preset release >/dev/null
db=build/release/compile_commands.json
modules=$(sed -n 's/^set(CGRASP_MODULES \(.*\))$/\1/p' CMakeLists.txt)
[ -n "$modules" ] || { echo "tidy: no set(CGRASP_MODULES ...) line in CMakeLists.txt" >&2; exit 2; }
files=$(python3 - "$db" "$root" "$filter" "$modules" <<'PY'
import json, re, sys
db, root, pattern = sys.argv[1], sys.argv[2], re.compile(sys.argv[3])
modules = tuple(sys.argv[4].split())
seen = set()
for entry in json.load(open(db)):
    rel = entry["file"][len(root) + 1:] if entry["file"].startswith(root + "/") else ""
    if rel.split("/")[0] in modules and "/src/" in rel and pattern.search(rel) and rel not in seen:
        seen.add(rel)
        print(rel)
PY
)
[ -n "$files" ] || { echo "tidy: no library source matches '$filter'" >&2; exit 2; }
# Headers: those of the same modules (include/ and src/), so a module's own header is checked
# once per source that includes it and no system or test header is.
header_filter="/($(echo "$modules" | tr ' ' '|'))/(include|src)/"
echo "tidy: $(echo "$files" | wc -l) sources of $modules, $jobs jobs"
# shellcheck disable=SC2086
run-clang-tidy-14 -quiet -j "$jobs" -p build/release -header-filter "$header_filter" $files
