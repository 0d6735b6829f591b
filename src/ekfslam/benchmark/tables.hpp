#pragma once
// The files a benchmark writes:
//   table.md      the settings, the sequences, one row per sequence × method
//   table.csv     the same rows, mean and std in separate columns, empty where undefined
//   results.json  the settings, the sequences, every job's record and the rows

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ekfslam/benchmark/suite.hpp"

namespace ekfslam::benchmark {

/// "0.0623 (0.0041)" for mean (std), "0.0623" for one value, "–" for none.
std::string format_statistic(const Statistic& s, int decimals);

/// One value as the tables print it: fixed decimals, "–" when undefined (NaN).
std::string format_value(double value, int decimals);

/// The generic part of table.md: the settings, the sequences, the results.
std::string markdown_table(const SuiteReport& report);
/// All of table.md: the suite's own section (paper-table1, stress), then markdown_table().
std::string suite_markdown(const SuiteReport& report);
std::string csv_table(const SuiteReport& report);
nlohmann::json results_json(const SuiteReport& report);

/// Writes the three files into report.options.out_dir and returns their paths. Throws
/// InputError when one cannot be written.
std::vector<std::filesystem::path> write_tables(const SuiteReport& report);

}  // namespace ekfslam::benchmark
