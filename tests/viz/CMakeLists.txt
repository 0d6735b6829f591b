ekfslam_add_test(test_viz
  SOURCES test_overlay.cpp test_overlay_recorder.cpp test_terrain_map.cpp test_trajectory_plot.cpp
  DEPS ekfslam::viz)
