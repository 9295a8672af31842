robot_file: ../../motion/robots/ur5.yaml
grasp_config_file: ../../grasp/config/grasp_default.yaml
gripper_file: ../../grasp/grippers/robotiq_2f85.yaml
home_q_rad: [0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0]
collision_objects:
  - name: table
    box: {size_m: [1.0, 1.2, 0.04], xyz_m: [0.5, 0.0, -0.02]}
  - {name: shelf, box: {size_m: [0.3, 0.2, 0.02], xyz_m: [0.6, 0.1, 0.4], rpy_rad: [0, 0, 1.5707963267948966]}}
  - {name: post, cylinder: {radius_m: 0.03, length_m: 0.5, xyz_m: [0.8, -0.3, 0.25], rpy_rad: [0.1, 0, 0]}}
  - {name: ball, sphere: {radius_m: 0.05, xyz_m: [0.2, 0.4, 0.05]}}
world:
  resolution_m: 0.02
  max_known_objects: 8
  known_object_margin_m: 0.01
pick: {}
