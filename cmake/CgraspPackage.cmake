include(CMakePackageConfigHelpers)
set(CGRASP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/cgrasp)
# The runtime (cgrasp::cgrasp and its modules) in cgraspTargets.cmake; each simulator or
# benchmark target (cgrasp_add_module ... COMPONENT) in cgrasp-<component>-targets.cmake,
# loaded by find_package(cgrasp COMPONENTS <component>).
install(EXPORT cgraspTargets NAMESPACE cgrasp:: DESTINATION ${CGRASP_CMAKE_DIR} COMPONENT runtime)
get_property(CGRASP_COMPONENTS GLOBAL PROPERTY CGRASP_COMPONENTS)
foreach(component IN LISTS CGRASP_COMPONENTS)
  install(EXPORT cgrasp_${component}Targets NAMESPACE cgrasp:: DESTINATION ${CGRASP_CMAKE_DIR}
          FILE cgrasp-${component}-targets.cmake COMPONENT ${component})
endforeach()
# cgrasp_DATA_DIR: the installed data (robot descriptions, grasp configurations, grippers).
set(CGRASP_DATA_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/cgrasp)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/cgrasp-config.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/cgrasp-config.cmake INSTALL_DESTINATION ${CGRASP_CMAKE_DIR}
  PATH_VARS CGRASP_DATA_INSTALL_DIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cgrasp-config-version.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cgrasp-config.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/cgrasp-config-version.cmake
              ${CMAKE_CURRENT_LIST_DIR}/CgraspImportedTargets.cmake
        DESTINATION ${CGRASP_CMAKE_DIR} COMPONENT runtime)
