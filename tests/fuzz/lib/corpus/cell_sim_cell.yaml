robot_file: ../../motion/robots/ur5.yaml
grasp_config_file: ../../grasp/config/grasp_default.yaml
gripper_file: ../../grasp/grippers/robotiq_2f85.yaml
robot_base_xyz_m: [0.0, 0.0, 0.0]
robot_base_yaw_rad: 0.0
home_q_rad: [0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0]
control_rate_hz: 125
cloud_target_W: [0.5, 0.0, 0.08]
camera_mount:
  target_W: [0.4, 0.0, 0.05]
  distance_m: 0.9
  elevation_rad: 0.7853981633974483
  azimuth_rad: 3.141592653589793
camera_seed: 1
collision_objects:
  - name: table
    box: {size_m: [1.0, 1.2, 0.04], xyz_m: [0.5, 0.0, -0.02]}
planner:
  name: BiTRRT
  motion_resolution_rad: 0.01
  max_states: 200000
  parallel_searches: 1
world:
  resolution_m: 0.02
  workspace_min_W: [0.15, -0.45, -0.06]
  workspace_max_W: [0.95, 0.45, 0.22]
  max_range_m: 3.0
  memory_cap_bytes: 67108864
  unknown_policy: occupied_in_shadows
  shadow_depth_m: 0.3
pick:
  budgets_ms:
    perceive: 100
    integrate: 100
    grasp: 1000
    plan: 500
    parameterise: 50
    execute: 15000
    close: 3000
    lift: 10000
  overrun_policy: keep_best_so_far
  pregrasp_distances_m: [0.10, 0.07, 0.05]
  lift_height_m: 0.10
  close_force_n: 20
  target_margin_m: 0.01
  free_stretches: false
  clearance_cell_m: 0.02
  clearance_margin_m: 0.3
