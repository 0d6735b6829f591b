#include "ekfslam/benchmark/paper_table1.hpp"

#include <cmath>

#include "ekfslam/benchmark/rendered_sequences.hpp"
#include "ekfslam/benchmark/tables.hpp"
#include "ekfslam/core/error.hpp"

namespace ekfslam::benchmark {

namespace fs = std::filesystem;

namespace {

// The paper's Table I averages (SPEC §9).
constexpr double kPaperEpenVro = 7.10, kPaperEpenEkf = 4.45, kPaperEpenEkfFr = 2.34;
constexpr double kPaperEpenrEkf = 27.0, kPaperEpenrEkfFr = 60.9;

/// EPEN reduction of `epen` relative to vro's, in percent.
double epenr(double epen_vro, double epen) {
  return 100.0 * (epen_vro - epen) / epen_vro;
}

/// Mean of the defined values (NaN when there are none).
double average(const std::vector<double>& values) {
  return statistic(values).mean;
}

}  // namespace

std::vector<std::string> paper_table1_methods() {
  return {"vro", "ekf", "ekf-fr"};
}

std::vector<Sequence> simulate_paper_sequences(const fs::path& data_dir,
                                               const SimulatedSequences& simulation,
                                               std::size_t parallel_jobs) {
  std::vector<const sim::Scenario*> scenarios;
  if (simulation.scenarios.empty()) {
    for (const sim::Scenario& s : sim::scenarios()) {
      scenarios.push_back(&s);
    }
  } else {
    for (const std::string& name : simulation.scenarios) {
      scenarios.push_back(&sim::find_scenario(name));  // throws for an unknown one
    }
  }
  std::vector<Rendering> renderings;
  for (const sim::Scenario* s : scenarios) {
    Rendering r{s->name, s, {}};
    r.options.seed = simulation.sensor_seed;
    r.options.max_frames = simulation.max_frames;
    renderings.push_back(std::move(r));
  }
  return render_sequences(data_dir, renderings, parallel_jobs);
}

std::string paper_table1_markdown(const SuiteReport& report) {
  std::string md = "## Table I (the paper's layout)\n\n";
  md +=
      "EPEN [%] mean (std) over the runs; EPENR [%] = reduction of the mean EPEN relative to "
      "vro; ATE RMSE [m] and RPE [m/s] means. Path lengths from the ground truth.\n\n";
  md +=
      "| # | loop | length [m] | EPEN vro | EPEN ekf | EPEN ekf-fr | EPENR ekf | EPENR ekf-fr "
      "| ATE vro | ATE ekf | ATE ekf-fr | RPE vro | RPE ekf | RPE ekf-fr | resets ekf-fr |\n";
  md += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<double> epen[3], ate[3], rpe[3], reduction_ekf, reduction_ekf_fr;
  std::size_t fr_better = 0, compared = 0;
  const std::vector<std::string> methods = paper_table1_methods();
  for (std::size_t s = 0; s < report.sequences.size(); ++s) {
    const Sequence& sequence = report.sequences[s];
    const MethodRow* rows[3];
    for (int m = 0; m < 3; ++m) {
      rows[m] = find_row(report.rows, s, methods[static_cast<std::size_t>(m)]);
      epen[m].push_back(mean_of(rows[m], &MethodRow::epen_pct));
      ate[m].push_back(mean_of(rows[m], &MethodRow::ate_rmse_m));
      rpe[m].push_back(mean_of(rows[m], &MethodRow::rpe_trans_m_per_s));
    }
    const double r_ekf = epenr(epen[0].back(), epen[1].back());
    const double r_fr = epenr(epen[0].back(), epen[2].back());
    reduction_ekf.push_back(r_ekf);
    reduction_ekf_fr.push_back(r_fr);
    if (std::isfinite(epen[1].back()) && std::isfinite(epen[2].back())) {
      ++compared;
      fr_better += epen[2].back() < epen[1].back() ? 1 : 0;
    }
    const std::string number = sequence.name.substr(sequence.name.find_last_of('-') + 1);
    md +=
        "| " + number + " | " + sequence.name + " | " + format_value(sequence.gt_path_length_m, 2);
    for (int m = 0; m < 3; ++m) {
      md += " | " + (rows[m] ? format_statistic(rows[m]->epen_pct, 2) : std::string("–"));
    }
    md += " | " + format_value(r_ekf, 1) + " | " + format_value(r_fr, 1);
    for (int m = 0; m < 3; ++m) {
      md += " | " + format_value(ate[m].back(), 3);
    }
    for (int m = 0; m < 3; ++m) {
      md += " | " + format_value(rpe[m].back(), 4);
    }
    md += " | " + format_value(mean_of(rows[2], &MethodRow::resets), 1) + " |\n";
  }
  md += "| | **average** | | **" + format_value(average(epen[0]), 2) + "** | **" +
        format_value(average(epen[1]), 2) + "** | **" + format_value(average(epen[2]), 2) +
        "** | **" + format_value(average(reduction_ekf), 1) + "** | **" +
        format_value(average(reduction_ekf_fr), 1) + "** | " + format_value(average(ate[0]), 3) +
        " | " + format_value(average(ate[1]), 3) + " | " + format_value(average(ate[2]), 3) +
        " | " + format_value(average(rpe[0]), 4) + " | " + format_value(average(rpe[1]), 4) +
        " | " + format_value(average(rpe[2]), 4) + " | |\n";
  md += "| | paper (Table I) | | " + format_value(kPaperEpenVro, 2) + " | " +
        format_value(kPaperEpenEkf, 2) + " | " + format_value(kPaperEpenEkfFr, 2) + " | " +
        format_value(kPaperEpenrEkf, 1) + " | " + format_value(kPaperEpenrEkfFr, 1) +
        " | | | | | | | |\n\n";
  const double ratio = 100.0 * average(epen[2]) / average(epen[0]);
  md += "Targets: ekf-fr below ekf on " + std::to_string(fr_better) + " of " +
        std::to_string(compared) + " loops (target: all); ekf-fr's average EPEN is " +
        format_value(ratio, 1) + " % of vro's (target ≤ 33 %; the paper: 33 %).\n\n";
  return md;
}

}  // namespace ekfslam::benchmark
