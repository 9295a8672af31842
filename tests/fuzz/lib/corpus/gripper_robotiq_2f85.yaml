name: robotiq_2f85
source: "Robotiq 2F-85 stroke 85 mm (published); finger width and thickness approximate"
c_shape:
  r1_m: 0.0425
  r2_m: 0.0625
  width_m: 0.022
limits:
  max_opening_m: 0.085
  min_object_width_m: 0.005
body:
  length_m: 0.0775
  half_width_m: 0.065
  half_depth_m: 0.015
  front_m: 0.04
wrist:
  radius_m: 0.045
  front_m: 0.11
  back_m: 0.295
