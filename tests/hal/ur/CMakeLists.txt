# hal/ur: RTDE wire format (golden bytes), the backend against hand-written controller bytes and
# against the simulated controller.
cgrasp_add_test(hal_ur_rtde_protocol_test SOURCES rtde_protocol_test.cpp LIBS cgrasp::hal)
cgrasp_add_test(hal_ur_rtde_arm_golden_test SOURCES ur_rtde_arm_golden_test.cpp LIBS cgrasp::hal)
cgrasp_add_test(hal_ur_rtde_arm_test SOURCES ur_rtde_arm_test.cpp LIBS cgrasp::ur_sim cgrasp::alloc_probe)
cgrasp_add_test(hal_ur_servo_program_test SOURCES servo_program_test.cpp LIBS cgrasp::hal)
cgrasp_add_test(hal_ur_kinematics_test SOURCES ur_kinematics_test.cpp LIBS cgrasp::hal)

# Interop: a second RTDE implementation written from UR's guide in Python (interop/rtde_spec.py)
# plays a standard client against `cgrasp ur sim` and a controller against `cgrasp ur status`.
# On a cross build the tool runs through the emulator, Python on the host.
find_program(CGRASP_PYTHON3 python3)
if(NOT TARGET cgrasp_tool)
  # A build without the apps (CGRASP_BUILD_APPS=OFF, as the vcan stage) has no tool to try.
elseif(CGRASP_PYTHON3)
  foreach(script IN ITEMS rtde_client_against_sim rtde_controller_against_status)
    add_test(NAME hal_ur_interop_${script}
             COMMAND ${CGRASP_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/interop/${script}.py
                     ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:cgrasp_tool>)
    set_tests_properties(hal_ur_interop_${script} PROPERTIES LABELS ur TIMEOUT 180
      ENVIRONMENT_MODIFICATION "PYTHONDONTWRITEBYTECODE=set:1;ASAN_OPTIONS=string_append::fast_unwind_on_malloc=0")
  endforeach()
else()
  message(WARNING "python3 not found: the RTDE interop tests (tests/hal/ur/interop) are not registered")
endif()
