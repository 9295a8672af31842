#!/usr/bin/env bash
# Installs the release build into a prefix and builds examples/minimal_controller against it,
# as an outside project would, then runs it. The example is built against the runtime
# component alone (no simulator, no benchmark installed), and a consumer that asks for every
# optional component must find each one's target; a controller linking cgrasp::cgrasp is checked
# for simulator and benchmark code on its link line and in its link map.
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
