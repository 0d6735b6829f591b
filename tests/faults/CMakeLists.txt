ekfslam_add_test(test_faults SOURCES test_sequence_faults.cpp test_filter_faults.cpp
  DEPS ekfslam::pipeline ekfslam::sim)
