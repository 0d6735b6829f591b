# Loop closure beyond the paper (docs/loop_closure.md): the pose graph of keyframes along
# ekf-fr's online trajectory, optimized with Ceres.
ekfslam_add_module(loop
  SOURCES pose_graph.cpp g2o_file.cpp keyframe.cpp process_link.cpp loop_closure.cpp loop_closing_estimator.cpp
          loop_outputs.cpp
  DEPS ekfslam::pipeline ekfslam::frontend ekfslam::io ekfslam::core Ceres::ceres
  COMPONENT loop)
