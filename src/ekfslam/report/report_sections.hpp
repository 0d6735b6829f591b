#pragma once
// The sections of the HTML report, each an HTML fragment (<section> with a heading, text,
// tables and inline SVG figures) built from the prepared runs.

#include <string>

#include "ekfslam/report/report_runs.hpp"

namespace ekfslam::report {

/// One row per run: method, frames, VRO failures, resets, map size, ATE, RPE, EPEN, time.
std::string summary_section(const ReportRuns& runs);

/// The trajectories of every run and each distinct ground truth, with each run's accepted
/// loops: top-down (X–Z) and side (Z against −Y) views.
std::string trajectory_section(const ReportRuns& runs);

/// Position error over time after the ATE's rigid alignment, one line per run.
std::string error_section(const ReportRuns& runs);

/// The pose NEES over time of every run with pose covariances and ground truth (log scale),
/// with the 95 % bounds of χ²(6).
std::string nees_section(const ReportRuns& runs);

/// For every run that ran the consistency test (ekf-fr): pass ratio and stable features per
/// step, with the resets marked.
std::string consistency_section(const ReportRuns& runs);

/// For every run with stable features: the histogram of their time-averaged NIS (every
/// stable feature at every step) against the χ²(2) density and the test's bounds.
std::string nis_section(const ReportRuns& runs);

/// For every run that closes loops (loops.jsonl): its candidates by outcome, and a table of
/// its accepted loops (frames, matches, inliers, inlier RMS, NIS).
std::string loop_section(const ReportRuns& runs);

/// Mean time per stage of every run (stacked bars and a table) and time per frame.
std::string timing_section(const ReportRuns& runs);

}  // namespace ekfslam::report
