# hal/sim: the kinematic UR5 and the simulated UR controller (RTDE as a standard client sees it,
# loopback-only binding, peers other than the configured one refused).
cgrasp_add_test(hal_sim_ur5_kinematic_model_test SOURCES ur5_kinematic_model_test.cpp LIBS cgrasp::ur_sim)
cgrasp_add_test(hal_sim_ur_sim_controller_test SOURCES ur_sim_controller_test.cpp LIBS cgrasp::ur_sim)
cgrasp_add_test(hal_sim_rtde_fields_test SOURCES rtde_fields_test.cpp LIBS cgrasp::ur_sim)
# The UR5 kinematics the controller reports, checked against motion/'s independent forward kinematics.
cgrasp_add_test(hal_sim_ur5_arm_model_test SOURCES ur5_arm_model_test.cpp LIBS cgrasp::ur_sim cgrasp::motion)

