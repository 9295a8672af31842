# The embedded default pick cell (pipeline/include/cgrasp/pipeline/sim_cell.hpp): a UR5
# on the table's edge at the origin of W, the object on the table in front of it (table top
# z = 0), a fixed Xtion above the robot's side of the table, a Robotiq 2F-85-like gripper on
# the firmware node over the virtual CAN bus. Files are relative to this folder.
robot_file: ../../motion/robots/ur5.yaml
grasp_config_file: ../../grasp/config/grasp_default.yaml
gripper_file: ../../grasp/grippers/robotiq_2f85.yaml
robot_base_xyz_m: [0.0, 0.0, 0.0]
robot_base_yaw_rad: 0.0
# Tool above the table in front of the robot, pointing down.
home_q_rad: [0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0]
# CB3 rate: RTDE at 125 Hz (8 ms period; the backend calls the link lost after 2 silent periods).
control_rate_hz: 125
cloud_target_W: [0.5, 0.0, 0.08]
# The Xtion's fixed mount behind the robot base, 45 deg down, chosen so that its view covers
# the workspace box below from the robot's side of the table: unknown space there counts as
# occupied, and the arm reaches into that near strip for every approach from the robot's side.
camera_mount:
  target_W: [0.4, 0.0, 0.05]
  distance_m: 0.9
  elevation_rad: 0.7853981633974483
  azimuth_rad: 3.141592653589793
camera_seed: 1
# The cell's known solids in W, checked exactly (not as voxels) in every collision check of the
# pick: the transit, the approach, the grasp and the lift (motion/collision_object.hpp). Each is
# a name and one shape: box {size_m: full edge lengths, xyz_m, rpy_rad} centred on its pose,
# cylinder {radius_m, length_m along its z, xyz_m, rpy_rad}, sphere {radius_m, xyz_m}, mesh
# {file: an STL or OBJ relative to this folder, scale: its unit in metres (default 1, 0.001 for
# millimetres), xyz_m, rpy_rad}; rpy_rad is fixed-axis roll, pitch, yaw (R = Rz Ry Rx), xyz_m
# and rpy_rad default to 0. At most 256, names unique. The table is the simulated scenes' (hal/camera/sim_scene.hpp TableSpec): top
# face z = 0 centred at x 0.5, 1.0 x 1.2 m, 0.04 m thick.
collision_objects:
  - name: table
    box: {size_m: [1.0, 1.2, 0.04], xyz_m: [0.5, 0.0, -0.02]}
planner:
  name: BiTRRT
  motion_resolution_rad: 0.01
  max_states: 200000
  # Searches racing on their own threads, the first path wins (motion/planner.hpp); 1 keeps the
  # plan stage on one core.
  parallel_searches: 1
world:
  resolution_m: 0.02
  # The table's region up to just above the objects: what the map stores. Unknown voxels in it
  # count as occupied for the planner where they lie within shadow_depth_m behind a surface the
  # camera saw (the objects' hidden sides, the table's underside); docs/pipeline.md has the
  # measurements behind this choice.
  workspace_min_W: [0.15, -0.45, -0.06]
  workspace_max_W: [0.95, 0.45, 0.22]
  max_range_m: 3.0
  memory_cap_bytes: 67108864
  unknown_policy: occupied_in_shadows
  shadow_depth_m: 0.3
pick:
  # Hard caps per stage (the anytime grasp search returns its best within its cap); the
  # speed targets themselves are measured by tests/bench/pipeline, not enforced here. The
  # grasp cap is far above its idle time because the search fails (kTimeout) when the cap
  # expires before its first grasp, which a shared 2-core machine under load can cause.
  budgets_ms:
    perceive: 100
    integrate: 100
    grasp: 1000
    plan: 500
    parameterise: 50
    execute: 15000
    close: 3000
    lift: 10000
    release: 3000
  overrun_policy: keep_best_so_far
  # Tried in order: the first distance with a reachable, collision-free pre-grasp is used.
  pregrasp_distances_m: [0.10, 0.07, 0.05]
  lift_height_m: 0.10
  close_force_n: 20
  target_margin_m: 0.01
  # The lift is checked with the target's box held by the tool (docs/pipeline.md, "The object
  # in the hand"); false: with the hand empty. A lift the box blocks straight up is planned
  # around what it meets.
  attach_target: true
  # The robot's collision bodies (motion/robots/ur5.yaml) the held box may touch; every name
  # must be one of them. Left out: the bodies on the tool link (wrist_3, ft_coupling,
  # gripper_body, fingers), as MoveIt's touch links.
  # held_object_contacts: [fingers, gripper_body, ft_coupling, wrist_3]
  # true: after the lift the gripper opens and the box is detached where it is, left in the
  # pick's checks as a collision object (the release stage); false: the pick ends holding it.
  release_after_lift: false
  # Certified free stretches in the planner's motion validation, from a clearance grid of the
  # transit view built for every map (motion/planner.hpp, CollisionChecker::build_clearance).
  # Off: building the grid per frame costs more than the stretches save here (docs/pipeline.md).
  free_stretches: false
  clearance_cell_m: 0.02
  clearance_margin_m: 0.3
