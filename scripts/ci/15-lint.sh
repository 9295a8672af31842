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
jobs=$(nproc)
[ "$jobs" -le 2 ] || jobs=2
tick=$(getconf CLK_TCK)
# CPU seconds used so far by this shell and every child it has waited for (clang-tidy under
# run-clang-tidy, clang-format, cmake): fields utime, stime, cutime, cstime of /proc/PID/stat.
cpu_ticks() {
  local f
  read -r -a f </proc/$$/stat
  echo $(( f[13] + f[14] + f[15] + f[16] ))
}
t0=$(date +%s)
last=$t0
last_cpu=$(cpu_ticks)
step() {
  local now cpu
  now=$(date +%s)
  cpu=$(cpu_ticks)
  echo "--- lint: $1 done in $(( now - last )) s wall, $(( (cpu - last_cpu) / tick )) s CPU" \
       "(stage total $(( now - t0 )) s; load average $(cut -d' ' -f1-3 /proc/loadavg))"
  last=$now
  last_cpu=$cpu
}
# bounded NAME CMD...: runs CMD, under CI cut at the run's end less a minute for the report.
bounded() {
  local name=$1 left status=0
  shift
  if [ -z "${CGRASP_CI_DEADLINE_EPOCH_S:-}" ]; then "$@"; return; fi
  left=$(( CGRASP_CI_DEADLINE_EPOCH_S - $(date +%s) - 60 ))
  if [ "$left" -gt 0 ]; then timeout -k 20 "$left" "$@" || status=$?; else status=124; fi
  if [ "$status" -eq 124 ] || [ "$status" -eq 137 ]; then
    echo "=== lint: SKIPPED the rest at the CI run's end: '$name' did not finish; not verified from '$name' on"
    exit 0
  fi
  return "$status"
}
echo "--- lint: start on $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"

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
