# Benchmark suites: jobs (sequence × method × seed) run in parallel into result records,
# summarized into table.md, table.csv and results.json; and the Monte-Carlo consistency study
# on the feature-level simulation (consistency_study.hpp).
ekfslam_add_module(benchmark
  SOURCES sequences.cpp job_runner.cpp aggregate.cpp tables.cpp suite.cpp paper_table1.cpp
          rendered_sequences.cpp stress_suite.cpp stress_table.cpp
          consistency_study.cpp
  DEPS ekfslam::config ekfslam::methods ekfslam::pipeline ekfslam::eval ekfslam::report ekfslam::sim ekfslam::io
       ekfslam::core
       nlohmann_json::nlohmann_json Threads::Threads
  COMPONENT tools)
