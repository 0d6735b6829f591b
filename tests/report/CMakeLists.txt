ekfslam_add_test(test_report
  SOURCES test_axis_scale.cpp test_histogram.cpp test_svg_plot.cpp test_html_report.cpp
  DEPS ekfslam::report ekfslam::pipeline ekfslam::sim)

# Renders the report in headless Chromium (skipped when it is not installed).
ekfslam_add_test(test_report_browser
  SOURCES test_report_browser.cpp
  DEPS ekfslam::report ekfslam::pipeline ekfslam::sim)
