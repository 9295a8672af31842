cgrasp_add_test(test_firmware_bridge
  SOURCES canopen_test.cpp cia402_test.cpp object_dictionary_test.cpp finger_model_test.cpp
          gripper_node_test.cpp gripper_driver_test.cpp sdo_client_test.cpp fetch_gripper_test.cpp
  LIBS cgrasp::gripper_sim cgrasp::alloc_probe)

# The real-SocketCAN programs (tests/vcan) are not unit tests: scripts/ci/20-vcan.sh runs them
# on vcan0 inside a QEMU guest, or natively where the kernel has CAN.
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/vcan ${CMAKE_CURRENT_BINARY_DIR}/vcan)

# CiA 301/402 conformance of the frames on the bus, judged by interop/canopen_log_check.py (a
# second reading of the specifications in Python, sharing nothing with firmware_bridge/): the
# driver and the firmware node co-simulated by `cgrasp gripper sim --bus virtual` (open, close
# on a 5 cm object), and a hand-written log with seven known violations that it must find.
find_program(CGRASP_PYTHON3 python3)
if(CGRASP_PYTHON3)
  set(checker ${CMAKE_CURRENT_SOURCE_DIR}/interop/canopen_log_check.py)
  set(cosim_log ${CMAKE_CURRENT_BINARY_DIR}/gripper_cosim.candump)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " emulator)
  if(TARGET cgrasp_tool)  # not in a build without the apps (the vcan stage's)
    add_test(NAME firmware_bridge_interop_cosim_log_is_cia_conformant
             COMMAND sh -c "${emulator} '$<TARGET_FILE:cgrasp_tool>' gripper sim --bus virtual --object-width 0.05 --candump '${cosim_log}' >/dev/null && '${CGRASP_PYTHON3}' '${checker}' '${cosim_log}' --min-frames 100")
    set_tests_properties(firmware_bridge_interop_cosim_log_is_cia_conformant PROPERTIES
      LABELS firmware_bridge TIMEOUT 120
      ENVIRONMENT_MODIFICATION "PYTHONDONTWRITEBYTECODE=set:1;ASAN_OPTIONS=string_append::fast_unwind_on_malloc=0")
  endif()
  add_test(NAME firmware_bridge_interop_checker_finds_known_violations
           COMMAND ${CGRASP_PYTHON3} ${checker} ${CMAKE_CURRENT_SOURCE_DIR}/interop/nonconformant.candump)
  set_tests_properties(firmware_bridge_interop_checker_finds_known_violations PROPERTIES
    PASS_REGULAR_EXPRESSION "\n7 violation\\(s\\)"
    LABELS firmware_bridge TIMEOUT 120
    ENVIRONMENT_MODIFICATION "PYTHONDONTWRITEBYTECODE=set:1;ASAN_OPTIONS=string_append::fast_unwind_on_malloc=0")
else()
  message(WARNING "python3 not found: the CANopen conformance tests (tests/firmware_bridge/interop) are not registered")
endif()
