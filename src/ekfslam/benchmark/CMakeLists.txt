# Benchmark suites: jobs (sequence × method × seed) run in parallel into result records,
# summarized into table.md, table.csv and results.json.
ekfslam_add_module(benchmark
  SOURCES sequences.cpp job_runner.cpp aggregate.cpp tables.cpp suite.cpp paper_table1.cpp
  DEPS ekfslam::config ekfslam::pipeline ekfslam::eval ekfslam::sim ekfslam::io ekfslam::core
       nlohmann_json::nlohmann_json Threads::Threads)
