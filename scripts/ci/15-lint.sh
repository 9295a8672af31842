#!/usr/bin/env bash
# CI stage: the lint of README.md's Lint section over the whole tree.
#  1. clang-format-14: every C++ file git tracks follows .clang-format (scripts/lint/format.sh --all)
#  2. clang-tidy-14: .clang-tidy's checks over every library source (scripts/lint/tidy.sh), no warning
# Both run, and either failing fails the stage. Installs its packages (scripts/packages/lint.txt).
# Prints each step's wall time, the CPU time of its processes and the load average. clang-tidy
# parses every source afresh (nothing is cached): it is most of the stage's time
# (docs/benchmarks.md, Lint). Under CI (CGRASP_CI_DEADLINE_EPOCH_S set) a step that the run's
# end cuts short stops the stage: it says so and exits 0, as a skipped stage does.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
stage_label=lint
stage_steps=""
# shellcheck source=lib/stage_clock.sh
source "$root/scripts/ci/lib/stage_clock.sh"

bounded "packages" "$root/scripts/install-packages.sh" "$root/scripts/packages/lint.txt"
step "packages"
# Both checks run whatever the other finds, so one run reports everything; either fails the stage.
failed=""
bounded "format check" "$root/scripts/lint/format.sh" --all || failed+=" format"
step "format check"
bounded "clang-tidy" "$root/scripts/lint/tidy.sh" -j "$jobs" || failed+=" clang-tidy"
step "clang-tidy"
if [ -n "$failed" ]; then
  echo "=== lint: FAILED:$failed (the output above names each file)" >&2
  exit 1
fi
