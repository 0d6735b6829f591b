#include "ekfslam/benchmark/tables.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "ekfslam/benchmark/paper_table1.hpp"
#include "ekfslam/benchmark/stress_table.hpp"
#include "ekfslam/core/error.hpp"

namespace ekfslam::benchmark {

namespace fs = std::filesystem;

namespace {

std::string fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

// JSON has no NaN: null.
nlohmann::json number(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

std::string csv_number(double value) {
  if (!std::isfinite(value)) {
    return "";
  }
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

std::string joined(const std::vector<std::string>& items, const char* separator) {
  std::string out;
  for (const std::string& item : items) {
    out += (out.empty() ? "" : separator) + item;
  }
  return out;
}

// A markdown cell must not break the table.
std::string cell(std::string text) {
  for (char& c : text) {
    if (c == '|' || c == '\n') {
      c = ' ';
    }
  }
  return text;
}

struct Column {
  const char* markdown;
  const char* csv;
  const Statistic MethodRow::*statistic;
  int decimals;
};

const std::vector<Column>& metric_columns() {
  static const std::vector<Column> columns = {
      {"ATE RMSE [m]", "ate_rmse_m", &MethodRow::ate_rmse_m, 4},
      {"RPE [m/s]", "rpe_trans_m_per_s", &MethodRow::rpe_trans_m_per_s, 4},
      {"RPE [deg/s]", "rpe_rot_deg_per_s", &MethodRow::rpe_rot_deg_per_s, 3},
      {"EPEN [%]", "epen_pct", &MethodRow::epen_pct, 2},
      {"\\|end − start\\| [m]", "loop_gap_m", &MethodRow::loop_gap_m, 3},
      {"NEES median", "nees_median", &MethodRow::nees_median, 1},
      {"jumps", "jumps", &MethodRow::jumps, 1},
      {"resets", "resets", &MethodRow::resets, 1},
      {"failures", "failures", &MethodRow::failures, 1},
      {"repeated", "repeated_frames", &MethodRow::repeated_frames, 1},
      {"ms/frame", "ms_per_frame", &MethodRow::ms_per_frame, 1},
      {"CPU ms/frame", "cpu_ms_per_frame", &MethodRow::cpu_ms_per_frame, 1},
      {"fps", "fps", &MethodRow::fps, 1},
  };
  return columns;
}

nlohmann::json statistic_json(const Statistic& s) {
  return {{"n", s.n}, {"mean", number(s.mean)}, {"std", number(s.std)}};
}

nlohmann::json sequence_json(const Sequence& s) {
  return {{"name", s.name},
          {"path", s.path.string()},
          {"format", s.format},
          {"frames", s.frames},
          {"ground_truth", s.has_ground_truth},
          {"gt_path_length_m", number(s.gt_path_length_m)},
          {"gt_loop_gap_m", number(s.gt_loop_gap_m)},
          {"loop", s.is_loop}};
}

nlohmann::json job_json(const SuiteReport& report, const JobResult& r) {
  nlohmann::json j;
  j["sequence"] = report.sequences.at(r.job.sequence).name;
  j["method"] = r.job.method;
  j["seed"] = r.job.seed ? nlohmann::json(*r.job.seed) : nlohmann::json(nullptr);
  j["ok"] = r.ok();
  j["run_dir"] = r.run_dir.string();
  j["wall_s"] = r.wall_s;
  if (!r.ok()) {
    j["error"] = r.error;
    return j;
  }
  j["frames"] = r.summary.frames;
  j["steps"] = r.summary.steps;
  j["frame_errors"] = r.summary.frame_errors;
  j["failures"] = r.summary.vro_failures;
  j["repeated_frames"] = r.summary.repeated_frames;
  j["resets"] =
      r.summary.filter_steps > 0 ? nlohmann::json(r.summary.resets) : nlohmann::json(nullptr);
  j["ms_per_frame"] = r.summary.ms_per_frame;
  j["cpu_ms_per_frame"] = r.summary.cpu_ms_per_frame;
  j["fps"] = r.summary.fps;
  j["metrics"] = r.metrics ? eval::to_json(*r.metrics) : nlohmann::json(nullptr);
  j["nees"] = r.nees ? eval::to_json(*r.nees) : nlohmann::json(nullptr);
  j["jumps"] = r.jumps ? eval::to_json(*r.jumps) : nlohmann::json(nullptr);
  j["loop"] = eval::to_json(r.loop);
  return j;
}

}  // namespace

std::size_t SuiteReport::failed_jobs() const {
  std::size_t n = 0;
  for (const JobResult& r : results) {
    n += r.ok() ? 0 : 1;
  }
  return n;
}

std::string format_statistic(const Statistic& s, int decimals) {
  if (s.n == 0) {
    return "–";
  }
  if (!std::isfinite(s.std)) {
    return fixed(s.mean, decimals);
  }
  return fixed(s.mean, decimals) + " (" + fixed(s.std, decimals) + ")";
}

std::string format_value(double value, int decimals) {
  return format_statistic(statistic({value}), decimals);
}

std::string markdown_table(const SuiteReport& report) {
  const SuiteOptions& o = report.options;
  std::ostringstream md;
  md << "# ekfslam benchmark: suite `" << report.suite << "`\n\n";
  md << "- data: `" << o.data_dir.string() << "` (" << report.sequences.size()
     << " sequences); methods: " << joined(o.methods, ", ") << "\n";
  md << "- methods with randomness run " << o.runs << " time" << (o.runs == 1 ? "" : "s")
     << " (seeds 0–" << o.runs - 1 << "), the deterministic baselines once; values are mean "
     << "(std) over the runs\n";
  md << "- " << o.parallel_jobs << " parallel jobs, one OpenCV thread each; wall time "
     << fixed(report.wall_s, 1) << " s\n";
  md << "- ATE RMSE after a rigid SE(3) alignment; RPE RMSE over 1 s; EPEN = endpoint error "
     << "/ ground-truth path length, for loops only (ground truth ends within "
     << fixed(100.0 * o.search.loop_max_gap_ratio, 0) << " % of its length from its start); "
     << "|end − start| of the estimate; NEES median = the median over a run's poses of the "
     << "pose NEES against the ground truth with the covariance the method reports (6 dof: "
     << "≈ 5.3 when consistent, docs/metrics.md); jumps = the steps whose motion exceeds the "
     << "true motion by more than 5 σ of the covariance the method reports (docs/metrics.md); "
     << "failures = steps whose odometry failed (per "
        "run); repeated = frames that repeat the previous one exactly (no new measurement, "
        "the estimate holds; not failures); "
     << "ms/frame = the estimator's wall time per frame, without reading the frame; CPU "
     << "ms/frame = its thread's CPU time, which other processes on the cores do not "
     << "inflate; fps = 1000 / ms/frame\n\n";

  for (const std::string& note : report.notes) {
    md << "Note: " << note << ".\n\n";
  }
  md << "## Sequences\n\n";
  md << "| sequence | format | frames | ground truth | path [m] | end − start [m] | loop |\n";
  md << "|---|---|---|---|---|---|---|\n";
  for (const Sequence& s : report.sequences) {
    const bool gt = s.has_ground_truth;
    md << "| " << cell(s.name) << " | " << s.format << " | " << s.frames << " | "
       << (gt ? "yes" : "no") << " | " << (gt ? fixed(s.gt_path_length_m, 2) : "–") << " | "
       << (gt ? fixed(s.gt_loop_gap_m, 2) : "–") << " | " << (s.is_loop ? "yes" : "no") << " |\n";
  }

  md << "\n## Results\n\n| sequence | method | runs |";
  for (const Column& c : metric_columns()) {
    md << " " << c.markdown << " |";
  }
  md << "\n|---|---|---|";
  for (std::size_t i = 0; i < metric_columns().size(); ++i) {
    md << "---|";
  }
  md << "\n";
  for (const MethodRow& row : report.rows) {
    md << "| " << cell(report.sequences.at(row.sequence).name) << " | " << row.method << " | "
       << (row.failed_runs == 0
               ? std::to_string(row.runs)
               : std::to_string(row.runs - row.failed_runs) + " of " + std::to_string(row.runs))
       << " |";
    for (const Column& c : metric_columns()) {
      md << " " << format_statistic(row.*c.statistic, c.decimals) << " |";
    }
    md << "\n";
  }

  if (report.failed_jobs() > 0) {
    md << "\n## Failed runs\n\n";
    for (const JobResult& r : report.results) {
      if (!r.ok()) {
        md << "- " << cell(report.sequences.at(r.job.sequence).name) << ", " << r.job.method
           << (r.job.seed ? ", seed " + std::to_string(*r.job.seed) : "") << ": " << cell(r.error)
           << "\n";
      }
    }
  }
  return md.str();
}

std::string suite_markdown(const SuiteReport& report) {
  if (report.suite == "paper-table1") {
    return paper_table1_markdown(report) + markdown_table(report);
  }
  if (report.suite == "stress") {
    return stress_markdown(report) + markdown_table(report);
  }
  return markdown_table(report);
}

std::string csv_table(const SuiteReport& report) {
  std::ostringstream csv;
  csv << "sequence,method,seeded,runs,failed_runs,frames";
  for (const Column& c : metric_columns()) {
    csv << "," << c.csv << "," << c.csv << "_std";
  }
  csv << "\n";
  for (const MethodRow& row : report.rows) {
    std::string name = report.sequences.at(row.sequence).name;
    if (name.find_first_of(",\"") != std::string::npos) {
      std::string quoted = "\"";
      for (const char c : name) {
        quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
      }
      name = quoted + "\"";
    }
    csv << name << "," << row.method << "," << (row.seeded ? "true" : "false") << "," << row.runs
        << "," << row.failed_runs << "," << row.frames;
    for (const Column& c : metric_columns()) {
      const Statistic& s = row.*c.statistic;
      csv << "," << csv_number(s.mean) << "," << csv_number(s.std);
    }
    csv << "\n";
  }
  return csv.str();
}

nlohmann::json results_json(const SuiteReport& report) {
  const SuiteOptions& o = report.options;
  nlohmann::json j;
  j["suite"] = report.suite;
  j["data_dir"] = o.data_dir.string();
  j["methods"] = o.methods;
  j["runs"] = o.runs;
  j["parallel_jobs"] = o.parallel_jobs;
  j["threads_per_job"] = 1;
  j["wall_time_s"] = report.wall_s;
  j["failed_jobs"] = report.failed_jobs();
  j["notes"] = report.notes;
  j["loop_max_gap_ratio"] = o.search.loop_max_gap_ratio;
  j["sequences"] = nlohmann::json::array();
  for (const Sequence& s : report.sequences) {
    j["sequences"].push_back(sequence_json(s));
  }
  j["jobs"] = nlohmann::json::array();
  for (const JobResult& r : report.results) {
    j["jobs"].push_back(job_json(report, r));
  }
  j["rows"] = nlohmann::json::array();
  for (const MethodRow& row : report.rows) {
    nlohmann::json r;
    r["sequence"] = report.sequences.at(row.sequence).name;
    r["method"] = row.method;
    r["seeded"] = row.seeded;
    r["runs"] = row.runs;
    r["failed_runs"] = row.failed_runs;
    r["frames"] = row.frames;
    for (const Column& c : metric_columns()) {
      r[c.csv] = statistic_json(row.*c.statistic);
    }
    r["errors"] = row.errors;
    j["rows"].push_back(r);
  }
  return j;
}

std::vector<fs::path> write_tables(const SuiteReport& report) {
  const fs::path& dir = report.options.out_dir;
  const std::vector<std::pair<fs::path, std::string>> files = {
      {dir / "table.md", suite_markdown(report)},
      {dir / "table.csv", csv_table(report)},
      {dir / "results.json", results_json(report).dump(2) + "\n"},
  };
  std::vector<fs::path> written;
  for (const auto& [path, text] : files) {
    std::ofstream out(path);
    out << text;
    if (!out) {
      throw InputError("cannot write '" + path.string() + "' (give --out a folder you can write)");
    }
    written.push_back(path);
  }
  return written;
}

}  // namespace ekfslam::benchmark
