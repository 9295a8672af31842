# cgrasp_add_module(<name> SOURCES ... [PUBLIC_DEPENDS ...] [PRIVATE_DEPENDS ...]
#                   [COMPONENT <component>] [HEADERS ...] [EXCLUDE_HEADERS ...]):
# one static library, exported as cgrasp::<name>, with public headers under the calling
# folder's include/cgrasp/<module>/.
#
# A module (no COMPONENT) is part of the runtime: it lands in the package's main export set and
# in cgrasp::cgrasp, and installs its include/ folder except EXCLUDE_HEADERS. A simulator or
# benchmark target beside a module's sources gives COMPONENT <name> and its HEADERS (paths
# under include/): it is installed as the optional package component <name> (its own export
# file, find_package(cgrasp COMPONENTS <name>)) and is never linked into cgrasp::cgrasp.
function(cgrasp_add_module name)
  cmake_parse_arguments(ARG "" "COMPONENT" "SOURCES;PUBLIC_DEPENDS;PRIVATE_DEPENDS;HEADERS;EXCLUDE_HEADERS" ${ARGN})
  set(target cgrasp_${name})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(cgrasp::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES OUTPUT_NAME cgrasp_${name} EXPORT_NAME ${name})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPENDS} PRIVATE ${ARG_PRIVATE_DEPENDS})
  target_compile_features(${target} PUBLIC cxx_std_20)
  cgrasp_set_warnings(${target})
  if(ARG_COMPONENT)
    set(component ${ARG_COMPONENT})
    set(export_set cgrasp_${component}Targets)
    set_property(GLOBAL APPEND PROPERTY CGRASP_COMPONENTS ${component})
    foreach(header IN LISTS ARG_HEADERS)
      get_filename_component(header_dir ${header} DIRECTORY)
      install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/include/${header}
              DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${header_dir} COMPONENT ${component})
    endforeach()
  else()
    set(component runtime)
    set(export_set cgraspTargets)
    set_property(GLOBAL APPEND PROPERTY CGRASP_RUNTIME_MODULES ${target})
    set(excludes)
    foreach(header IN LISTS ARG_EXCLUDE_HEADERS)
      list(APPEND excludes PATTERN ${header} EXCLUDE)
    endforeach()
    install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
            COMPONENT runtime ${excludes})
  endif()
  install(TARGETS ${target} EXPORT ${export_set}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT ${component})
endfunction()

# cgrasp_headers(<var> <glob>...): the headers under the calling folder's include/ matching the
# globs, as paths relative to include/ (for HEADERS and EXCLUDE_HEADERS above).
function(cgrasp_headers var)
  file(GLOB_RECURSE headers CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/include ${ARGN})
  set(${var} ${headers} PARENT_SCOPE)
endfunction()

function(cgrasp_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
  if(CGRASP_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
