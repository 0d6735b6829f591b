ekfslam_add_module(core
  SOURCES quaternion.cpp pose.cpp pose_error.cpp rigid_fit.cpp chi_square.cpp binomial.cpp
          random.cpp process_memory.cpp progress.cpp
  DEPS Eigen3::Eigen Boost::headers)
