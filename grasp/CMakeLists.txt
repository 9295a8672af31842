# grasp/: the C-shape grasp search (Lei, Meijer, Wisse, AIM 2017) on a single-view cloud.
# Its own allocation-free code for every stage (PCL is not needed at run time).
cgrasp_add_module(grasp
  SOURCES src/gripper_description.cpp src/grasp_config.cpp src/c_shape.cpp src/point_grid.cpp
          src/object_cloud.cpp src/unseen_part.cpp src/normals.cpp src/grasp_sides.cpp
          src/grasp_planner.cpp
  PUBLIC_DEPENDS cgrasp_lib)
# The search's loops over points are written to vectorize: '#pragma omp simd' reductions (no
# OpenMP runtime); sqrt without the errno side effect and selects without floating-point traps
# (never enabled here), which otherwise keep GCC from vectorizing them. Values are unchanged.
target_compile_options(cgrasp_grasp PRIVATE -fopenmp-simd -fno-math-errno -fno-trapping-math)
install(DIRECTORY grippers config DESTINATION ${CMAKE_INSTALL_DATADIR}/cgrasp/grasp COMPONENT runtime)
