cmake_minimum_required(VERSION 3.25)
# C is enabled because PCL's CMake config pulls VTK, whose VTK::mpi target needs MPI::MPI_C.
project(cgrasp VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Fast C-shape grasping of unknown objects for a UR5 with an under-actuated gripper")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(CGRASP_BUILD_TESTS "Build the unit tests and benchmarks" ON)
option(CGRASP_BUILD_APPS "Build the cgrasp command-line tool" ON)
option(CGRASP_WITH_OPENNI2 "Build the OpenNI2 Xtion grabber" OFF)
option(CGRASP_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
option(CGRASP_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(CgraspDependencies)
include(CgraspModule)

# Dependencies run down this list and never back up (docs/ARCHITECTURE.md). Each module's
# folder also holds its simulator or benchmark targets (optional package components).
set(CGRASP_MODULES lib hal world grasp motion firmware_bridge pipeline)
foreach(module IN LISTS CGRASP_MODULES)
  add_subdirectory(${module})
endforeach()

# What runs on the robot: every module's runtime library, no simulator, no benchmark.
add_library(cgrasp INTERFACE)
add_library(cgrasp::cgrasp ALIAS cgrasp)
foreach(module IN LISTS CGRASP_MODULES)
  target_link_libraries(cgrasp INTERFACE cgrasp_${module})
endforeach()
install(TARGETS cgrasp EXPORT cgraspTargets COMPONENT runtime)

if(CGRASP_BUILD_APPS)
  add_subdirectory(apps)
endif()

if(CGRASP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(CgraspPackage)
