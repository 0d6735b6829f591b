ekfslam_add_test(test_benchmark SOURCES test_benchmark.cpp DEPS ekfslam::benchmark ekfslam::sim)
