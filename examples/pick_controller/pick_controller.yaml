# The pick controller's cell (examples/pick_controller/README.md): which parts, which files,
# which addresses. Files are relative to the installed cgrasp package's data folder
# (share/cgrasp, from find_package; pick_controller --data-dir overrides it).
robot_file: motion/robots/ur5.yaml
grasp_config_file: grasp/config/grasp_default.yaml
gripper_file: grasp/grippers/robotiq_2f85.yaml
robot_base_xyz_m: [0.0, 0.0, 0.0]
robot_base_yaw_rad: 0.0
# Runtime: the UR backend over RTDE (hal::ur::UrRtdeArm), here aimed at `cgrasp ur sim`.
arm:
  address: 127.0.0.1
  rtde_port: 30004
  script_port: 30002
  control_rate_hz: 125
  # Control periods without an RTDE sample before the link counts as lost: UR's own is 2; the
  # simulated controller runs in another process on a shared machine, so allow a few stalls.
  rtde_timeout_cycles: 4
# Runtime: the CANopen gripper driver (firmware_bridge::GripperDriver) on a CAN bus; the
# stand-in here is the gripper's firmware node on the in-process virtual bus.
gripper:
  node_id: 16
  heartbeat_ms: 50
# Stand-in: the simulated Xtion (cgrasp::camera_sim) rendering a synthetic scene from a fixed
# mount behind the robot base, 45 degrees down over the table.
camera:
  scene: default
  seed: 1
  target_W: [0.4, 0.0, 0.05]
  distance_m: 0.9
  elevation_rad: 0.7853981633974483
  azimuth_rad: 3.141592653589793
planner:
  name: BiTRRT
  motion_resolution_rad: 0.01
  max_states: 200000
world:
  resolution_m: 0.02
  # The table's region; unknown voxels in it count as occupied for the planner within
  # shadow_depth_m behind what the camera saw.
  workspace_min_W: [0.15, -0.45, -0.06]
  workspace_max_W: [0.95, 0.45, 0.22]
  max_range_m: 3.0
  memory_cap_bytes: 67108864
  unknown_policy: occupied_in_shadows
  shadow_depth_m: 0.3
pick:
  # Hard caps per stage; the grasp cap is far above its idle time so that a loaded machine
  # does not cut the search before its first grasp.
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
