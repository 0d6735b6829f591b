ekfslam_add_test(test_pipeline SOURCES test_run_sequence.cpp DEPS ekfslam::pipeline ekfslam::sim)
