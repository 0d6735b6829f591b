ekfslam_add_module(report
  SOURCES axis_scale.cpp histogram.cpp markup.cpp svg_plot.cpp run_record.cpp report_runs.cpp
          table_sections.cpp trajectory_sections.cpp consistency_sections.cpp loop_sections.cpp
          html_report.cpp
  DEPS ekfslam::eval ekfslam::filter ekfslam::io ekfslam::core nlohmann_json::nlohmann_json
  COMPONENT tools)
