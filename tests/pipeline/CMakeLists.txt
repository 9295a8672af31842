cgrasp_add_test(test_pipeline_stage_runner SOURCES stage_runner_test.cpp
  LIBS cgrasp::pipeline cgrasp::alloc_probe)
cgrasp_add_test(test_pipeline_pick SERIAL SOURCES pick_pipeline_test.cpp LIBS cgrasp::sim_cell)
# One stage alone against fakes, and the default cell with a stage replaced and one inserted.
cgrasp_add_test(test_pipeline_pick_stages SERIAL SOURCES pick_stages_test.cpp LIBS cgrasp::sim_cell)
cgrasp_add_test(test_pipeline_capture_placement SOURCES capture_placement_test.cpp LIBS cgrasp::sim_cell)
# The cell's collision objects: read from the cell file, tested exactly by the plan stage's checkers.
cgrasp_add_test(test_pipeline_cell_objects SERIAL SOURCES cell_objects_test.cpp LIBS cgrasp::sim_cell)
# The lift with the object in the hand: a plate over the object that only the held object meets.
cgrasp_add_test(test_pipeline_held_object SERIAL SOURCES held_object_test.cpp LIBS cgrasp::sim_cell)
# The held box kept clear of what the camera saw beside the object (src/stages/held_box.hpp).
cgrasp_add_test(test_pipeline_held_box SOURCES held_box_test.cpp LIBS cgrasp::pipeline)
