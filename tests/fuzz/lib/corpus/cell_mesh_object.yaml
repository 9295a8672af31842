robot_file: ../../motion/robots/ur5.yaml
grasp_config_file: ../../grasp/config/grasp_default.yaml
gripper_file: ../../grasp/grippers/robotiq_2f85.yaml
home_q_rad: [0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0]
collision_objects:
  - {name: table, box: {size_m: [1.0, 1.2, 0.04], xyz_m: [0.5, 0.0, -0.02]}}
  - {name: bracket, mesh: {file: bracket.stl, scale: 0.001, xyz_m: [0.3, 0.2, 0.0], rpy_rad: [0, 0, 1.57]}}
  - {name: clamp, mesh: {file: /nonexistent/clamp.obj}}
world:
  max_known_objects: 8
pick: {}
