# hal/sim: the kinematic UR5 and the simulated UR controller (RTDE as a standard client sees it,
# loopback-only binding, peers other than the configured one refused).
cgrasp_add_test(hal_sim_ur5_kinematic_model_test SOURCES ur5_kinematic_model_test.cpp LIBS cgrasp::ur_sim)
cgrasp_add_test(hal_sim_ur_sim_controller_test SOURCES ur_sim_controller_test.cpp LIBS cgrasp::ur_sim)
cgrasp_add_test(hal_sim_rtde_fields_test SOURCES rtde_fields_test.cpp LIBS cgrasp::ur_sim)
# The UR5 kinematics the controller reports, checked against motion/'s independent forward kinematics.
cgrasp_add_test(hal_sim_ur5_arm_model_test SOURCES ur5_arm_model_test.cpp LIBS cgrasp::ur_sim cgrasp::motion)

# Interop: clients written from UR's RTDE guide in Python (interop/rtde_guide_client.py, on
# tests/hal/ur/interop/rtde_spec.py; nothing shared with hal/ur's codec) against `cgrasp ur sim`:
# every output at 500 Hz, every input read back, four hostile clients beside a well-behaved one,
# protocol version 1, the CB3 profile. On a cross build the tool runs through the emulator.
find_program(CGRASP_PYTHON3 python3)
if(NOT TARGET cgrasp_tool)
  # A build without the apps (CGRASP_BUILD_APPS=OFF, as the vcan stage) has no tool to try.
elseif(CGRASP_PYTHON3)
  add_test(NAME hal_sim_interop_rtde_guide_client
           COMMAND ${CGRASP_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/interop/rtde_guide_client.py
                   ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:cgrasp_tool>)
  set_tests_properties(hal_sim_interop_rtde_guide_client PROPERTIES LABELS sim TIMEOUT 240
    ENVIRONMENT_MODIFICATION "PYTHONDONTWRITEBYTECODE=set:1;ASAN_OPTIONS=string_append::fast_unwind_on_malloc=0")
else()
  message(WARNING "python3 not found: the RTDE interop test (tests/hal/sim/interop) is not registered")
endif()
