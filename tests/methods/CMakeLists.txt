ekfslam_add_test(test_methods SOURCES test_methods.cpp DEPS ekfslam::methods ekfslam::eval)
