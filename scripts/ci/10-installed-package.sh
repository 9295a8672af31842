#!/usr/bin/env bash
# Installs the release build into a prefix and builds examples/minimal_controller against it,
# as an outside project would, then runs it. The example is built against the runtime
# component alone (no simulator, no benchmark installed), and a consumer that asks for every
# optional component must find each one's target; a controller linking cgrasp::cgrasp is checked
# for simulator and benchmark code on its link line and in its link map. Then
# examples/pick_controller, built against the full install, runs one pick against the
# install's `cgrasp ur sim`.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
prefix="$root/build/release/install"
runtime_prefix="$root/build/release/install-runtime"
components_project="$root/build/find-components"
rm -rf "$prefix" "$runtime_prefix" "$components_project" "$root/build/minimal_controller"
cmake --install "$root/build/release" --prefix "$prefix" >/dev/null
cmake --install "$root/build/release" --prefix "$runtime_prefix" --component runtime >/dev/null
if ls "$runtime_prefix"/lib*/cmake/cgrasp/cgrasp-*-targets.cmake >/dev/null 2>&1; then
  echo "installed-package: the runtime component installed a simulator or benchmark target" >&2
  exit 1
fi
cmake -S "$root/examples/minimal_controller" -B "$root/build/minimal_controller" -G Ninja \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$runtime_prefix" >/dev/null
cmake --build "$root/build/minimal_controller"
"$root/build/minimal_controller/minimal_controller"

components="camera_sim ur_sim gripper_sim world_bench motion_bench sim_cell"
mkdir -p "$components_project"
cat >"$components_project/CMakeLists.txt" <<CMAKE
cmake_minimum_required(VERSION 3.25)
project(find_components LANGUAGES C CXX)
find_package(cgrasp 0.1 REQUIRED COMPONENTS $components)
foreach(component $components)
  if(NOT TARGET cgrasp::\${component})
    message(FATAL_ERROR "find_package(cgrasp COMPONENTS \${component}) gave no cgrasp::\${component}")
  endif()
endforeach()
CMAKE
cmake -S "$components_project" -B "$components_project/build" -G Ninja \
  -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
echo "installed-package: components found: $components"

# A controller that links cgrasp::cgrasp pulls in no simulator and no benchmark code: the
# example, built against the full install (where those libraries are), names none of them on
# its link line and its link map takes no object of theirs; and no runtime library holds an
# object of theirs.
full_build="$root/build/minimal_controller-full"
rm -rf "$full_build"
cmake -S "$root/examples/minimal_controller" -B "$full_build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_EXE_LINKER_FLAGS="-Wl,-Map=$full_build/minimal_controller.map" >/dev/null
cmake --build "$full_build" >/dev/null
libdir=$(dirname "$(ls "$prefix"/lib*/libcgrasp_lib.a)")
component_libs="camera_sim ur_sim gripper_sim world_bench motion_bench sim_cell"
component_objects=()
for component in $component_libs; do
  archive="$libdir/libcgrasp_$component.a"
  [ -f "$archive" ] || { echo "installed-package: $archive missing from the full install" >&2; exit 1; }
  if grep -q "libcgrasp_$component\.a" "$full_build/minimal_controller.map" \
     || ninja -C "$full_build" -t commands minimal_controller | tail -n 1 | grep -q "libcgrasp_$component\.a"; then
    echo "installed-package: minimal_controller links libcgrasp_$component.a through cgrasp::cgrasp" >&2
    exit 1
  fi
  while read -r object; do component_objects+=("$object"); done < <(ar t "$archive")
done
for archive in "$runtime_prefix"/lib*/libcgrasp_*.a; do
  members=$(ar t "$archive")
  for object in "${component_objects[@]}"; do
    if grep -qxF "$object" <<<"$members"; then
      echo "installed-package: runtime library $(basename "$archive") holds $object (simulator or benchmark code)" >&2
      exit 1
    fi
  done
done
echo "installed-package: cgrasp::cgrasp pulls in no simulator or benchmark library" \
     "(link line and link map of minimal_controller; ${#component_objects[@]} objects absent from the runtime libraries)"

# examples/pick_controller, built against the full install: its own cell from the runtime and
# two stand-ins (camera_sim, gripper_sim), one pick against `cgrasp ur sim` from the install's
# bin, started on free ports in the background. It must exit 0 having picked, and the simulated
# controller must have run its servo programs.
pick_build="$root/build/pick_controller"
rm -rf "$pick_build"
cmake -S "$root/examples/pick_controller" -B "$pick_build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$pick_build" >/dev/null
pick_link=$(ninja -C "$pick_build" -t commands pick_controller | tail -n 1)
if grep -q "libcgrasp_ur_sim\.a" <<<"$pick_link"; then
  echo "installed-package: pick_controller links the simulated UR controller; its arm must be the separate process" >&2
  exit 1
fi
echo "installed-package: pick_controller $(stat -c %s "$pick_build/pick_controller") bytes;" \
     "cgrasp libraries on its link line: $(grep -o 'libcgrasp_[a-z_]*\.a' <<<"$pick_link" | sort -u | tr '\n' ' ')"
echo "installed-package: pick_controller's shared libraries (ldd):" \
     "$(ldd "$pick_build/pick_controller" | awk '{print $1}' | sort | tr '\n' ' ')"
sim_log="$pick_build/ur_sim.log"
"$prefix/bin/cgrasp" ur sim --port 0 --script-port 0 --rate 125 >"$sim_log" 2>&1 &
sim_pid=$!
trap 'kill "$sim_pid" 2>/dev/null || true' EXIT
ports=""
for _ in $(seq 100); do
  ports=$(sed -n 's/^simulated UR controller: RTDE [0-9.]*:\([0-9]*\), script [0-9.]*:\([0-9]*\),.*/\1 \2/p' "$sim_log")
  [ -n "$ports" ] && break
  kill -0 "$sim_pid" 2>/dev/null || break
  sleep 0.1
done
if [ -z "$ports" ]; then
  echo "installed-package: cgrasp ur sim did not start:" >&2
  cat "$sim_log" >&2
  exit 1
fi
read -r rtde_port script_port <<<"$ports"
pick_log="$pick_build/pick.log"
if ! "$pick_build/pick_controller" --rtde-port "$rtde_port" --script-port "$script_port" | tee "$pick_log"; then
  echo "installed-package: pick_controller failed" >&2
  exit 1
fi
kill -TERM "$sim_pid"
wait "$sim_pid"
trap - EXIT
scripts_run=$(sed -n 's/.* data packages sent, \([0-9]*\) scripts run.*/\1/p' "$sim_log")
if ! grep -q "^pick_controller: picked:" "$pick_log" || [ "${scripts_run:-0}" -lt 2 ]; then
  echo "installed-package: pick_controller did not pick against cgrasp ur sim (servo programs run: ${scripts_run:-none})" >&2
  cat "$sim_log" >&2
  exit 1
fi
echo "installed-package: pick_controller picked against cgrasp ur sim on port $rtde_port ($scripts_run servo programs run)"
