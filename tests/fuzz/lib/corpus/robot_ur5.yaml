name: ur5
dh: {d1_m: 0.089159, a2_m: -0.425, a3_m: -0.39225, d4_m: 0.10915, d5_m: 0.09465, d6_m: 0.0823}
joints:
  position_min_rad: [-6.283185307179586, -6.283185307179586, -3.141592653589793, -6.283185307179586, -6.283185307179586, -6.283185307179586]
  position_max_rad: [6.283185307179586, 6.283185307179586, 3.141592653589793, 6.283185307179586, 6.283185307179586, 6.283185307179586]
  velocity_max_rad_s: [3.14159, 3.14159, 3.14159, 3.14159, 3.14159, 3.14159]
  acceleration_max_rad_s2: [3.14, 3.14, 3.14, 3.14, 3.14, 3.14]
tool: {xyz_m: [0.0, 0.0, 0.19], rpy_rad: [0.0, 0.0, 0.0]}
collision:
  padding_m: 0.0
  min_link_gap: 2
  bodies:
    - {name: base, link: 0, check_world: false,
       capsule: {a_m: [0, 0, 0.02], b_m: [0, 0, 0.06], radius_m: 0.075}}
    - {name: shoulder, link: 1, capsule: {a_m: [0, 0, -0.01], b_m: [0, 0, 0.135], radius_m: 0.065}}
    - {name: upper_arm, link: 2, capsule: {a_m: [0.425, 0, 0.136], b_m: [0, 0, 0.136], radius_m: 0.06}}
    - {name: forearm, link: 3, capsule: {a_m: [0.39225, 0, 0.016], b_m: [0.25, 0, 0.016], radius_m: 0.05}}
    - {name: forearm_tube, link: 3, capsule: {a_m: [0.25, 0, 0.016], b_m: [0, 0, 0.016], radius_m: 0.04}}
    - {name: wrist_1, link: 4, capsule: {a_m: [0, -0.07, 0], b_m: [0, 0, 0], radius_m: 0.045}}
    - {name: wrist_2, link: 5, capsule: {a_m: [0, 0.05, 0], b_m: [0, -0.01, 0], radius_m: 0.045}}
    - {name: wrist_3, link: 6, capsule: {a_m: [0, 0, -0.06], b_m: [0, 0, -0.01], radius_m: 0.045}}
    - {name: ft_coupling, link: 6, capsule: {a_m: [0, 0, 0.0], b_m: [0, 0, 0.04], radius_m: 0.04}}
    - {name: gripper_body, link: 6, box: {size_m: [0.13, 0.07, 0.10], xyz_m: [0, 0, 0.10]}}
    - {name: fingers, link: 6, box: {size_m: [0.12, 0.03, 0.05], xyz_m: [0, 0, 0.175]}}
