# Loop closure's configuration is plain data that the core's configuration holds (so that
# every YAML file reads the same with or without it, and the config module needs no Ceres):
# a header-only library of the core.
ekfslam_add_module(loop_config HEADERS loop_config.hpp DEPS ekfslam::frontend)

# Loop closure beyond the paper (docs/loop_closure.md): the pose graph of keyframes along
# ekf-fr's online trajectory, optimized with Ceres.
if(EKFSLAM_BUILD_LOOP)
  ekfslam_add_module(loop
    SOURCES pose_graph.cpp g2o_file.cpp keyframe.cpp process_link.cpp chain_covariance.cpp loop_closure.cpp
            step_log.cpp loop_closing_estimator.cpp loop_outputs.cpp
    HEADERS chain_covariance.hpp g2o_file.hpp keyframe.hpp loop_closing_estimator.hpp loop_closure.hpp
            loop_outputs.hpp pose_graph.hpp process_link.hpp relative_pose_error.hpp step_log.hpp
    DEPS ekfslam::loop_config ekfslam::pipeline ekfslam::frontend ekfslam::io ekfslam::core
         Ceres::ceres
    COMPONENT loop)
endif()
