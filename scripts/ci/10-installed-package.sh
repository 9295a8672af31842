#!/usr/bin/env bash
# Installs the release build into a prefix and builds examples/minimal_controller against it,
# as an outside project would, then runs it. The example is built against the runtime
# component alone (no simulator, no benchmark installed), and a consumer that asks for every
# optional component must find each one's target.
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
