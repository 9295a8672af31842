#!/usr/bin/env bash
# CI stage: cross-compiles cgrasp for aarch64 and proves the result.
#  1. cross compilers, qemu and mmdebstrap (scripts/packages/cross.txt)
#  2. the arm64 sysroot (toolchains/make-sysroot.sh, cached under build/)
#  3. configure + build the "aarch64" preset (no benchmarks), run its ctest under
#     qemu-aarch64-static, two at a time, each test with the preset's timeout
#  4. cmake --install, pack the install as a tarball, check `file` says ARM aarch64
#  5. an EMULATED grasp timing of the aarch64 `cgrasp grasp` on a real cloud (sanity only)
#  6. unpack the tarball elsewhere and cross-build examples/minimal_controller against it
# Prints each step's wall time, the CPU time of its processes and the load average, so a
# run on a shared machine can be read as it would be on an idle one. Extra arguments go to
# ctest. Under CI (CGRASP_CI_DEADLINE_EPOCH_S set) a step that the run's end cuts short stops
# the stage: it says which steps were not verified and exits 0, as a skipped stage does.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
steps="cross packages, sysroot, configure, build, ctest under qemu, install + tarball,"
steps+=" emulated grasp figure, minimal_controller against the tarball"
stage_label=aarch64
stage_steps=$steps
# shellcheck source=lib/stage_clock.sh
source "$root/scripts/ci/lib/stage_clock.sh"

bounded "cross packages" "$root/scripts/install-packages.sh" "$root/scripts/packages/cross.txt"
step "cross packages"

sysroot="$root/build/sysroot-aarch64"
bounded sysroot "$root/toolchains/make-sysroot.sh" "$sysroot"
step "sysroot"

export CGRASP_AARCH64_SYSROOT="$sysroot"
cmake --preset aarch64 >/dev/null
step "configure"
bounded build cmake --build --preset aarch64 -- -j"$jobs"
step "build"

# What the aarch64 run leaves out, and why (the preset's filter does the excluding):
cat <<'EOF'
aarch64 ctest: excluded, with the reason:
  label vcan (tests/vcan, real SocketCAN on vcan0): run in an x86_64 guest kernel by
    scripts/ci/20-vcan.sh, which cannot execute aarch64 code; not built here (CGRASP_BUILD_VCAN=OFF)
  tests/bench: not built (CGRASP_BUILD_BENCHES=OFF): timings under an emulator are not the board's
  three tests whose verdict is a wall-clock race, meaningless under an emulator that runs the
  code 5-10x slower (they run natively in the release and ASan stages):
    PlannerTest.EveryRegisteredPlannerRunsAndMoveItsSolve: each planner must solve in 0.5 s
    PickPipeline.RtdeDropDuringTheApproachStopsThePick (SERIAL): the link drops 300 ms after the
      grasp, which must land during the approach; emulated planning takes longer than that
    PickPipeline.RealCapturesArePlacedByTheirTableAndPicked (SERIAL): 18 picks whose count has a
      floor; each streams to the arm in real time, and the emulated RTDE client misses samples
EOF
bounded "ctest under qemu" ctest --preset aarch64 -j"$jobs" "$@"
step "ctest under qemu"

build="$root/build/aarch64"
prefix="$build/install"
rm -rf "$prefix"
cmake --install "$build" --prefix "$prefix" >/dev/null
# The toolchain travels with the package so a consumer can cross-build against it.
mkdir -p "$prefix/share/cgrasp/toolchains"
cp "$root/toolchains/aarch64-linux-gnu.cmake" "$root/toolchains/CgraspSysrootPaths.cmake" \
   "$root/toolchains/make-sysroot.sh" "$prefix/share/cgrasp/toolchains/"
file_output=$(file -b "$prefix/bin/cgrasp")
echo "file bin/cgrasp: $file_output"
case "$file_output" in
  *"ARM aarch64"*) ;;
  *) echo "aarch64: installed cgrasp is not an aarch64 executable" >&2; exit 1 ;;
esac
version=$(sed -n 's/^CMAKE_PROJECT_VERSION:STATIC=//p' "$build/CMakeCache.txt")
tarball="$root/build/cgrasp-$version-aarch64-linux-gnu.tar.gz"
tar -czf "$tarball" -C "$prefix" .
echo "tarball: $tarball ($(du -h "$tarball" | cut -f1), $(tar -tzf "$tarball" | grep -c -v '/$') files)"
step "install + tarball"

# Grasp search timing of the aarch64 build: plan()'s total over 3 runs on a real cloud, with
# the native tool of the release stage beside it when that exists. Only a sanity figure: the
# emulator translates every instruction, and its speed says nothing about a board.
data_dir=${CGRASP_DATA_DIR:-$root/../shared/data}
cloud="$data_dir/clouds/gpd__table_mug.pcd"
grasp_total_ms() {  # grasp_total_ms CMD...: plan()'s total in ms for each of 3 runs
  local run
  for run in 1 2 3; do
    "$@" grasp "$cloud" --budget-ms 600000 | sed -n 's/.*timing_ms .* total \([0-9.]*\).*/\1/p'
  done | sort -n | tr '\n' ' '
}
if [ -f "$cloud" ]; then
  emulated=$(grasp_total_ms qemu-aarch64-static -L "$sysroot" "$prefix/bin/cgrasp")
  echo "EMULATED (qemu-aarch64-static on $(uname -m), not board performance): cgrasp grasp" \
       "$(basename "$cloud"): total ms per run, sorted: $emulated"
  [ -n "$emulated" ] || { echo "aarch64: cgrasp grasp gave no timing under qemu" >&2; exit 1; }
  native="$root/build/release/apps/cgrasp"
  if [ -x "$native" ] && "$native" grasp --help >/dev/null 2>&1; then
    echo "native $(uname -m) build/release, same cloud, same machine: total ms per run, sorted:" \
         "$(grasp_total_ms "$native")"
  fi
else
  echo "aarch64: no emulated grasp figure: $cloud not found (set CGRASP_DATA_DIR)"
fi
step "emulated grasp figure"

# As a user would: unpack the tarball anywhere, point the toolchain at the sysroot and the
# unpacked tree, build the example.
deploy="$root/build/aarch64-deploy"
rm -rf "$deploy" "$root/build/minimal_controller-aarch64"
mkdir -p "$deploy"
tar -xzf "$tarball" -C "$deploy"
cmake -S "$root/examples/minimal_controller" -B "$root/build/minimal_controller-aarch64" -G Ninja \
  -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_TOOLCHAIN_FILE="$deploy/share/cgrasp/toolchains/aarch64-linux-gnu.cmake" \
  -DCGRASP_AARCH64_SYSROOT="$sysroot" -DCMAKE_FIND_ROOT_PATH="$deploy" >/dev/null
bounded "minimal_controller against the tarball" cmake --build "$root/build/minimal_controller-aarch64" -- -j"$jobs"
controller="$root/build/minimal_controller-aarch64/minimal_controller"
echo "file minimal_controller: $(file -b "$controller")"
file -b "$controller" | grep -q "ARM aarch64"
# It runs a 500 Hz loop; under a loaded emulator a cycle may overrun (exit 1), which says
# nothing about the cross build, so only a crash or a failure to start fails the stage.
set +e
qemu-aarch64-static -L "$sysroot" "$controller"
rc=$?
set -e
[ "$rc" -le 1 ] || { echo "aarch64: minimal_controller failed under qemu (exit $rc)" >&2; exit 1; }
qemu-aarch64-static -L "$sysroot" "$prefix/bin/cgrasp" info
step "minimal_controller against the tarball"
