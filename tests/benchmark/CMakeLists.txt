ekfslam_add_test(test_benchmark SOURCES test_benchmark.cpp test_paper_table1.cpp
  test_stress_suite.cpp
  DEPS ekfslam::benchmark ekfslam::sim)
ekfslam_add_test(test_consistency_study SOURCES test_consistency_study.cpp
  DEPS ekfslam::benchmark)
