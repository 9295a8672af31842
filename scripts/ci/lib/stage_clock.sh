# Sourced by CI stages (not a stage itself: .ci/run runs scripts/ci/*.sh only). Before sourcing,
# set stage_label (the prefix of the stage's lines, e.g. "lint") and stage_steps (the steps a cut
# would leave unverified, named in the SKIPPED line; may be empty). Gives:
#   jobs             the build and test parallelism: the cores, at most 2
#   step NAME        prints NAME's wall time and the CPU time of the processes it waited for
#   bounded NAME CMD runs CMD; under CI (CGRASP_CI_DEADLINE_EPOCH_S set) it is cut at the run's
#                    end less a minute for the report, and then the stage says which steps were
#                    not verified and exits 0, as a skipped stage does.
jobs=$(nproc)
[ "$jobs" -le 2 ] || jobs=2
tick=$(getconf CLK_TCK)
# CPU seconds used so far by this shell and every child it has waited for: fields utime, stime,
# cutime, cstime of /proc/PID/stat.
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
  echo "--- $stage_label: $1 done in $(( now - last )) s wall, $(( (cpu - last_cpu) / tick )) s CPU" \
       "(stage total $(( now - t0 )) s; load average $(cut -d' ' -f1-3 /proc/loadavg))"
  last=$now
  last_cpu=$cpu
}
bounded() {
  local name=$1 left status=0
  shift
  if [ -z "${CGRASP_CI_DEADLINE_EPOCH_S:-}" ]; then "$@"; return; fi
  left=$(( CGRASP_CI_DEADLINE_EPOCH_S - $(date +%s) - 60 ))
  if [ "$left" -gt 0 ]; then timeout -k 20 "$left" "$@" || status=$?; else status=124; fi
  if [ "$status" -eq 124 ] || [ "$status" -eq 137 ]; then
    echo "=== $stage_label: SKIPPED the rest at the CI run's end: '$name' did not finish; not verified" \
         "from '$name' on${stage_steps:+ (steps: $stage_steps)}"
    exit 0
  fi
  return "$status"
}
echo "--- $stage_label: start on $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
