# Re-roots absolute paths that Debian's CMake package configs hard-code, for a cross build
# against a sysroot (included by toolchains/aarch64-linux-gnu.cmake).
#
# Why: most configs locate their files relative to themselves and CMAKE_SYSROOT plus
# CMAKE_FIND_ROOT_PATH handle them, but some write the path they were built with: OMPL's
# config sets OMPL_INCLUDE_DIRS=/usr/include/ompl-1.5;/usr/include and
# OMPL_LIBRARIES=/usr/lib/aarch64-linux-gnu/libompl.so, and imported targets of PCL's and
# VTK's dependencies name /usr/lib/aarch64-linux-gnu/lib*.so. Left alone, the compiler
# would read the host's x86_64 headers and the linker would find no arm64 library.
#
# How: find_package is wrapped (once per CMake run). After each call, every path element
# that is absolute, not yet inside the sysroot, and exists inside the sysroot is prefixed
# with the sysroot, in
#   - the <Name>_* / <NAME>_* result variables of that package (…_INCLUDE_DIRS, …_LIBRARIES…),
#   - the include, link and location properties of every imported target in the directory.
# The sysroot's files stay exactly as the packages ship them.

# cgrasp_sysroot_rebase_list(<out-var> <list>): <list> with its host-absolute paths re-rooted.
# Handles bare paths, -I/-L prefixed paths and one-level generator expressions ($<LINK_ONLY:p>).
function(cgrasp_sysroot_rebase_list out_var)
  set(root "${CMAKE_SYSROOT}")
  set(result "")
  foreach(item IN LISTS ARGN)
    set(prefix "")
    set(path "${item}")
    set(suffix "")
    if(item MATCHES "^(\\$<[A-Za-z_:]+:)(/[^<>$]*)(>)$")
      set(prefix "${CMAKE_MATCH_1}")
      set(path "${CMAKE_MATCH_2}")
      set(suffix "${CMAKE_MATCH_3}")
    elseif(item MATCHES "^(-[IL])(/.*)$")
      set(prefix "${CMAKE_MATCH_1}")
      set(path "${CMAKE_MATCH_2}")
    endif()
    # The compiler's own system header folder: named explicitly (yaml-cpp's and OMPL's configs
    # do), it would put the sysroot's glibc headers before the cross toolchain's libc headers,
    # which the compiler searches first and which may be another Debian point release (their
    # pthread_cond_t layouts differ); the compiler finds it under the sysroot anyway.
    string(REGEX REPLACE "/$" "" bare "${path}")
    if(prefix MATCHES "^(-I)?$" AND suffix STREQUAL "" AND (bare STREQUAL "/usr/include" OR bare STREQUAL "${root}/usr/include"))
      continue()
    endif()
    string(FIND "${path}/" "${root}/" inside)
    if(path MATCHES "^/" AND NOT inside EQUAL 0 AND EXISTS "${root}${path}")
      set(item "${prefix}${root}${path}${suffix}")
    endif()
    list(APPEND result "${item}")
  endforeach()
  set(${out_var} "${result}" PARENT_SCOPE)
endfunction()

# cgrasp_sysroot_rebase_target(<target>): re-roots one imported target's path properties.
function(cgrasp_sysroot_rebase_target target)
  get_target_property(aliased ${target} ALIASED_TARGET)
  if(aliased)
    return()
  endif()
  set(properties INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES
                 INTERFACE_LINK_LIBRARIES INTERFACE_LINK_DIRECTORIES INTERFACE_COMPILE_OPTIONS
                 INTERFACE_LINK_OPTIONS IMPORTED_LOCATION IMPORTED_IMPLIB
                 IMPORTED_LINK_INTERFACE_LIBRARIES IMPORTED_LINK_DEPENDENT_LIBRARIES)
  get_target_property(configs ${target} IMPORTED_CONFIGURATIONS)
  if(configs)
    foreach(config IN LISTS configs)
      string(TOUPPER "${config}" config)
      list(APPEND properties IMPORTED_LOCATION_${config} IMPORTED_IMPLIB_${config}
           IMPORTED_LINK_INTERFACE_LIBRARIES_${config} IMPORTED_LINK_DEPENDENT_LIBRARIES_${config})
    endforeach()
  endif()
  foreach(property IN LISTS properties)
    get_target_property(value ${target} ${property})
    if(value)
      cgrasp_sysroot_rebase_list(rebased ${value})
      if(NOT rebased STREQUAL value)
        set_property(TARGET ${target} PROPERTY ${property} "${rebased}")
      endif()
    endif()
  endforeach()
endfunction()

# cgrasp_sysroot_rebase_package(<name>): re-roots what find_package(<name>) left behind.
function(cgrasp_sysroot_rebase_package name)
  if(NOT CMAKE_SYSROOT)
    return()
  endif()
  string(TOUPPER "${name}" upper)
  get_cmake_property(variables VARIABLES)
  foreach(variable IN LISTS variables)
    if(variable MATCHES "^(${name}|${upper})_.*(INCLUDE_DIRS?|INCLUDE_PATH|LIBRARY|LIBRARIES|LIBRARY_DIRS?|LIBS|LDFLAGS|CFLAGS)$"
       AND DEFINED ${variable})
      cgrasp_sysroot_rebase_list(rebased ${${variable}})
      if(NOT rebased STREQUAL "${${variable}}")
        set(${variable} "${rebased}" PARENT_SCOPE)
      endif()
    endif()
  endforeach()
  get_directory_property(targets IMPORTED_TARGETS)
  foreach(target IN LISTS targets)
    cgrasp_sysroot_rebase_target(${target})
  endforeach()
endfunction()

get_property(_cgrasp_find_package_wrapped GLOBAL PROPERTY CGRASP_FIND_PACKAGE_WRAPPED)
if(NOT _cgrasp_find_package_wrapped)
  set_property(GLOBAL PROPERTY CGRASP_FIND_PACKAGE_WRAPPED TRUE)
  # A macro, so that the variables find_package sets land in the caller's scope.
  macro(find_package)
    _find_package(${ARGV})
    cgrasp_sysroot_rebase_package("${ARGV0}")
  endmacro()
endif()
unset(_cgrasp_find_package_wrapped)
