#!/usr/bin/env bash
# CI stage: every libFuzzer target (tests/fuzz/<module>/, executables fuzz_*) runs for a fixed
# number of executions under ASan+UBSan; any crash, leak or sanitizer report fails the stage.
# Crash inputs and the run logs are kept in build/ci-artifacts/fuzz/. The mutations follow a
# fixed seed (CGRASP_FUZZ_SEED, default 1), so a run's verdict can be reproduced on a clean
# clone; another seed explores other inputs.
# Per target, two settings differ from the defaults (CGRASP_FUZZ_RUNS runs, 512-byte inputs):
# - max_len: inputs must be as long as a real file of their kind to reach past its first
#   sections (a 6-joint URDF is about 2 KB, a robot description or a pick cell 1-2 KB);
# - runs: the YAML readers run at about 150-700 inputs/s under ASan on a loaded machine (yaml-cpp
#   parses every input, the config fuzzer six times), so they get 10% and 15% of the runs to
#   keep the stage's time small (CI's total is close to its limit); CGRASP_FUZZ_RUNS scales them.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
"$root/scripts/install-packages.sh" "$root/scripts/packages/build.txt" "$root/scripts/packages/fuzz.txt"

build="$root/build/ci-fuzz"
artifacts="$root/build/ci-artifacts/fuzz"
runs=${CGRASP_FUZZ_RUNS:-100000}
seed=${CGRASP_FUZZ_SEED:-1}
declare -A max_len_for=([fuzz_config_readers]=4096 [fuzz_urdf]=4096 [fuzz_mbm]=1024 [fuzz_benchmark_log]=2048)
declare -A runs_percent_for=([fuzz_config_readers]=10 [fuzz_mbm]=15)
mkdir -p "$artifacts"
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCGRASP_BUILD_FUZZERS=ON -DCGRASP_BUILD_APPS=OFF >/dev/null
targets=$(ninja -C "$build" -t targets all | sed -n 's/^\(fuzz_[A-Za-z0-9_]*\): .*/\1/p' | sort -u)
[ -n "$targets" ] || { echo "fuzz: no fuzz_* targets" >&2; exit 1; }
# shellcheck disable=SC2086
cmake --build "$build" --target $targets -j"$(nproc)"

# Committed seeds: tests/fuzz/<module>/corpus/<name>/ belongs to fuzz_<name>, else
# tests/fuzz/<module>/corpus/ to every fuzzer that folder declares.
seeds_for() {
  local name=${1#fuzz_} dir
  for dir in "$root"/tests/fuzz/*/; do
    if [ -d "$dir/corpus" ] && grep -q "cgrasp_add_fuzzer($name " "$dir/CMakeLists.txt"; then
      if [ -d "$dir/corpus/$name" ]; then echo "$dir/corpus/$name"; else echo "$dir/corpus"; fi
    fi
  done
}

failed=0
for t in $targets; do
  exe=$(find "$build" -type f -name "$t" -perm -u+x | head -n 1)
  corpus="$build/corpus/$t"  # new inputs go here; the committed seeds are only read
  mkdir -p "$corpus"
  seeds=$(seeds_for "$t")
  t_runs=$(( runs * ${runs_percent_for[$t]:-100} / 100 ))
  max_len=${max_len_for[$t]:-512}
  echo "fuzz: $t -runs=$t_runs -max_len=$max_len -seed=$seed, seeds: ${seeds:-none}"
  # shellcheck disable=SC2086
  if ! (cd "$artifacts" && timeout -k 30 600 "$exe" -runs="$t_runs" -max_len="$max_len" -seed="$seed" -timeout=10 \
        -artifact_prefix="$artifacts/$t-" "$corpus" $seeds >"$artifacts/$t.log" 2>&1); then
    echo "fuzz: $t FAILED (see $artifacts/$t.log)" >&2
    tail -n 30 "$artifacts/$t.log" >&2
    failed=1
  else
    tail -n 2 "$artifacts/$t.log"
  fi
done
exit $failed
