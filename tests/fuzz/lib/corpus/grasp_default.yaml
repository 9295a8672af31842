gripper_file: ../grippers/lacquey_fetch.yaml
workspace:
  min_F: [-5.0, -5.0, -5.0]
  max_F: [5.0, 5.0, 5.0]
  min_range_m: 0.0
  max_range_m: 5.0
object_cloud:
  voxel_m: 0.004
  max_planes: 2
  plane_distance_m: 0.008
  plane_min_extent_m: 0.25
  cluster_tolerance_m: 0.012
normals:
  k: 12
  radius_m: 0.015
  candidate_voxel_m: 0.010
search:
  delta_rad: 0.5235987755982988
  max_side_variance_m: 0.10
  sigma_preference: largest
  max_ranked_grasps: 8
  ranked_min_angle_rad: 0.3490658503988659
  ranked_min_separation_m: 0.03
  ranked_extra_normals: 32
