cgrasp_add_bench(bench_grasp_speed SOURCES grasp_speed_bench.cpp pcl_baseline.cpp
  LIBS cgrasp::grasp cgrasp::camera_sim pcl_common pcl_filters pcl_segmentation pcl_features pcl_kdtree pcl_search
       pcl_sample_consensus)
cgrasp_add_bench(bench_grasp_quality SOURCES grasp_quality_bench.cpp LIBS cgrasp::grasp cgrasp::camera_sim)
cgrasp_add_bench(bench_grasp_real_scenes SOURCES real_scenes_bench.cpp LIBS cgrasp::grasp cgrasp::hal)
