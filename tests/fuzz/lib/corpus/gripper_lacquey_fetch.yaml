name: lacquey_fetch
source: "estimate; Lei, Meijer, Wisse 2017 give the C-shape (III.A) but no values for r1, r2, w"
c_shape:
  r1_m: 0.055
  r2_m: 0.080
  width_m: 0.035
limits:
  max_opening_m: 0.110
  min_object_width_m: 0.010
body:
  length_m: 0.10
  half_width_m: 0.045
  half_depth_m: 0.0175
  front_m: 0.0
