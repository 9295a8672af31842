# Device interfaces and their backends, one folder each: camera/, can/, ur/, control/. The
# simulators beside them are targets of their own, never part of the runtime cgrasp::hal:
# cgrasp::camera_sim (the simulated Xtion and its scenes, src/camera/sim_* and
# simulated_xtion) and cgrasp::ur_sim (the simulated UR controller, src/sim/).
file(GLOB_RECURSE CGRASP_HAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
set(camera_sim_sources ${CGRASP_HAL_SOURCES})
list(FILTER camera_sim_sources INCLUDE REGEX "/src/camera/(sim_[^/]*|simulated_xtion)\\.cpp$")
set(ur_sim_sources ${CGRASP_HAL_SOURCES})
list(FILTER ur_sim_sources INCLUDE REGEX "/src/sim/")
list(REMOVE_ITEM CGRASP_HAL_SOURCES ${camera_sim_sources} ${ur_sim_sources})
cgrasp_headers(camera_sim_headers include/cgrasp/hal/camera/sim_*.hpp include/cgrasp/hal/camera/simulated_xtion.hpp)
cgrasp_headers(ur_sim_headers include/cgrasp/hal/sim/*.hpp)
# The OpenNI2 Xtion grabber is real with CGRASP_WITH_OPENNI2, else a backend that says it is absent.
if(CGRASP_WITH_OPENNI2)
  list(FILTER CGRASP_HAL_SOURCES EXCLUDE REGEX "/src/camera/openni2_off/")
  find_path(OPENNI2_INCLUDE_DIR OpenNI.h PATH_SUFFIXES openni2 REQUIRED)
  find_library(OPENNI2_LIBRARY NAMES OpenNI2 REQUIRED)
else()
  list(FILTER CGRASP_HAL_SOURCES EXCLUDE REGEX "/src/camera/openni2/")
endif()
cgrasp_add_module(hal
  SOURCES ${CGRASP_HAL_SOURCES}
  PUBLIC_DEPENDS cgrasp_lib
  PRIVATE_DEPENDS ${PCL_IO_LIBRARIES} ${PCL_COMMON_LIBRARIES}
  EXCLUDE_HEADERS ${camera_sim_headers} cgrasp/hal/sim)
target_include_directories(cgrasp_hal SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
if(CGRASP_WITH_OPENNI2)
  target_include_directories(cgrasp_hal SYSTEM PRIVATE ${OPENNI2_INCLUDE_DIR})
  target_link_libraries(cgrasp_hal PRIVATE ${OPENNI2_LIBRARY})
endif()

cgrasp_add_module(camera_sim COMPONENT camera_sim
  SOURCES ${camera_sim_sources} HEADERS ${camera_sim_headers}
  PUBLIC_DEPENDS cgrasp_hal)
cgrasp_add_module(ur_sim COMPONENT ur_sim
  SOURCES ${ur_sim_sources} HEADERS ${ur_sim_headers}
  PUBLIC_DEPENDS cgrasp_hal)
