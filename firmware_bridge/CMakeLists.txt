# The gripper's CAN protocol: CANopen wire format, controller-side driver, the Lacquey Fetch raw
# adapter. The firmware-side node (src/firmware/: portable, no heap, with its finger model) and
# the co-simulation that runs it beside the driver are cgrasp::gripper_sim, never part of the
# runtime cgrasp::firmware_bridge.
file(GLOB_RECURSE CGRASP_FIRMWARE_BRIDGE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
set(gripper_sim_sources ${CGRASP_FIRMWARE_BRIDGE_SOURCES})
list(FILTER gripper_sim_sources INCLUDE REGEX "/src/(firmware/|gripper_cosim\\.cpp$)")
list(REMOVE_ITEM CGRASP_FIRMWARE_BRIDGE_SOURCES ${gripper_sim_sources})
cgrasp_headers(gripper_sim_headers include/cgrasp/firmware_bridge/firmware/*.hpp
                                   include/cgrasp/firmware_bridge/gripper_cosim.hpp)
cgrasp_add_module(firmware_bridge
  SOURCES ${CGRASP_FIRMWARE_BRIDGE_SOURCES}
  PUBLIC_DEPENDS cgrasp_lib cgrasp_hal
  EXCLUDE_HEADERS ${gripper_sim_headers} cgrasp/firmware_bridge/firmware)
cgrasp_add_module(gripper_sim COMPONENT gripper_sim
  SOURCES ${gripper_sim_sources} HEADERS ${gripper_sim_headers}
  PUBLIC_DEPENDS cgrasp_firmware_bridge)
