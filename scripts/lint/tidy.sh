#!/usr/bin/env bash
# clang-tidy (.clang-tidy's checks) over the library's sources, by hand:
#   scripts/lint/tidy.sh [-j N] [FILE_REGEX]
# Configures the release preset for its compile_commands.json, then runs run-clang-tidy-14 on
# every lib, hal, world, grasp, motion, firmware_bridge and pipeline source that matches
# FILE_REGEX (all by default). Exits non-zero on any warning. Over the whole library it takes
# longer than a CI stage can spend on 2 cores (docs/benchmarks.md, Lint), so CI does not run it.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
jobs=$(nproc)
if [ "${1:-}" = "-j" ]; then jobs=$2; shift 2; fi
filter=${1:-.}
./scripts/install-packages.sh scripts/packages/lint.txt
cmake --preset release >/dev/null
db=build/release/compile_commands.json
files=$(python3 - "$db" "$root" "$filter" <<'PY'
import json, re, sys
db, root, pattern = sys.argv[1], sys.argv[2], re.compile(sys.argv[3])
modules = ("lib", "hal", "world", "grasp", "motion", "firmware_bridge", "pipeline")
seen = set()
for entry in json.load(open(db)):
    rel = entry["file"][len(root) + 1:] if entry["file"].startswith(root + "/") else ""
    if rel.split("/")[0] in modules and "/src/" in rel and pattern.search(rel) and rel not in seen:
        seen.add(rel)
        print(rel)
PY
)
[ -n "$files" ] || { echo "tidy: no library source matches '$filter'" >&2; exit 2; }
echo "tidy: $(echo "$files" | wc -l) sources, $jobs jobs"
# shellcheck disable=SC2086
run-clang-tidy-14 -quiet -j "$jobs" -p build/release $files
