# Loop closure beyond the paper (docs/loop_closure.md): the pose graph of ekf-fr's filter
# processes, optimized with Ceres.
ekfslam_add_module(loop
  SOURCES pose_graph.cpp g2o_file.cpp
  HEADERS pose_graph.hpp relative_pose_error.hpp g2o_file.hpp
  DEPS ekfslam::core Ceres::ceres
  COMPONENT loop)
