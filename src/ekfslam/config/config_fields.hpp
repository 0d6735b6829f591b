#pragma once
// Every configuration key, described once. The YAML reader, the YAML writer and the JSON
// writer all walk this description, so the key list, the defaults and the checks cannot
// drift apart. Each module validates its own struct again where it is constructed.
//
// A visitor provides:
//   section(name, body)                — a nested mapping; body() visits its keys
//   number(key, double&, lo, hi)       — a finite number in [lo, hi]
//   integer(key, T&, lo, hi)           — an integer (int or std::size_t) in [lo, hi]
//   flag(key, bool&)                   — true or false
//   choice(key, E&, names)             — one of a fixed set of names (an enum)
//   optional_number(key, std::optional<double>&, lo, hi)       — "auto" or a number
//   optional_format(key, std::optional<io::DatasetFormat>&)    — "auto" or a format name

#include <cstddef>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include "ekfslam/config/config.hpp"

namespace ekfslam::config {

template <class E>
using ChoiceNames = std::vector<std::pair<const char*, E>>;

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr std::size_t kMaxCount = 1000000;

// Sections that VRO and loop closure both have (each with its own values).
template <class Visitor>
void visit_matching(Visitor& v, const char* name, frontend::MatchConfig& m) {
  v.section(name, [&] {
    v.number("ratio", m.ratio, 1e-6, 1.0);
    v.flag("mutual_check", m.mutual_check);
  });
}

template <class Visitor>
void visit_ransac(Visitor& v, const char* name, frontend::RansacConfig& r) {
  v.section(name, [&] {
    v.number("inlier_base_m", r.inlier_base_m, 1e-6, 10.0);
    v.number("inlier_depth_ratio", r.inlier_depth_ratio, 0.0, 1.0);
    v.number("confidence", r.confidence, 0.5, 0.999999);
    v.integer("max_iterations", r.max_iterations, std::size_t{1}, kMaxCount);
    v.integer("min_inliers", r.min_inliers, std::size_t{3}, kMaxCount);
  });
}

template <class Visitor>
void visit_bootstrap(Visitor& v, const char* name, frontend::BootstrapConfig& b) {
  v.section(name, [&] {
    v.integer("resamples", b.resamples, std::size_t{10}, kMaxCount);
    v.number("translation_floor_m", b.translation_floor_m, 1e-9, 10.0);
    v.number("rotation_floor", b.rotation_floor, 1e-9, 1.0);
  });
}

// ekf-fr-lc (loop/loop_config.hpp, docs/loop_closure.md).
template <class Visitor>
void visit_loop(Visitor& v, loop::LoopClosureConfig& l) {
  v.section("loop", [&] {
    v.section("keyframes", [&] {
      v.number("translation_m", l.keyframes.translation_m, 1e-6, 1000.0);
      v.number("rotation_rad", l.keyframes.rotation_rad, 1e-6, std::numbers::pi);
      v.integer("max_keypoints", l.keyframes.max_keypoints, std::size_t{3}, kMaxCount);
    });
    v.integer("min_keyframe_separation", l.min_keyframe_separation, std::size_t{1}, kMaxCount);
    v.integer("max_candidates", l.max_candidates, std::size_t{0}, kMaxCount);
    v.integer("max_loops_per_keyframe", l.max_loops_per_keyframe, std::size_t{1}, kMaxCount);
    v.integer("candidate_spacing", l.candidate_spacing, std::size_t{0}, kMaxCount);
    v.number("reach_probability", l.reach_probability, 1e-6, 0.999999);
    v.number("view_radius_m", l.view_radius_m, 0.0, 1000.0);
    v.number("view_angle_rad", l.view_angle_rad, 1e-6, std::numbers::pi);
    v.number("chain_covariance_scale", l.chain_covariance_scale, 1.0, 1e6);
    v.flag("release_revisits", l.release_revisits);
    v.flag("merge_revisits", l.merge_revisits);
    visit_matching(v, "matching", l.match);
    v.integer("min_matches", l.min_matches, std::size_t{3}, kMaxCount);
    visit_ransac(v, "ransac", l.ransac);
    v.number("min_inlier_ratio", l.min_inlier_ratio, 0.0, 1.0);
    visit_bootstrap(v, "bootstrap", l.bootstrap);
    v.number("nis_probability", l.nis_probability, 1e-6, 0.999999);
    v.number("solve_probability", l.solve_probability, 0.0, 0.999999);
    v.section("graph", [&] {
      v.choice("loop_loss", l.graph.loop_loss,
               ChoiceNames<loop::RobustLoss>{{"none", loop::RobustLoss::none},
                                             {"huber", loop::RobustLoss::huber},
                                             {"cauchy", loop::RobustLoss::cauchy}});
      v.number("loop_loss_scale", l.graph.loop_loss_scale, 1e-6, 1e6);
      v.integer("max_iterations", l.graph.max_iterations, 1, 100000);
      v.number("function_tolerance", l.graph.function_tolerance, 0.0, 1.0);
    });
  });
}

template <class Visitor>
void visit_fields(Visitor& v, Config& c) {
  v.section("dataset", [&] {
    v.optional_format("format", c.dataset.format);
    v.optional_number("depth_scale", c.dataset.depth_scale, 1e-9, kInf);
  });

  frontend::FeatureConfig& f = c.method.vro.features;
  v.section("features", [&] {
    v.choice("type", f.type,
             ChoiceNames<frontend::FeatureType>{{"sift", frontend::FeatureType::sift},
                                                {"orb", frontend::FeatureType::orb}});
    v.integer("max_features", f.max_features, 0, 100000);
    v.number("max_keypoints_per_kilopixel", f.max_keypoints_per_kilopixel, 0.0, 1000.0);
    v.number("min_confidence_ratio", f.min_confidence_ratio, 0.0, 1.0);
    v.number("sift_contrast_threshold", f.sift_contrast_threshold, 0.0, 1.0);
    v.number("sift_edge_threshold", f.sift_edge_threshold, 1e-6, 1000.0);
    v.integer("sift_octave_layers", f.sift_octave_layers, 1, 10);
    v.number("intensity_low_percentile", f.intensity.low_percentile, 0.0, 100.0);
    v.number("intensity_high_percentile", f.intensity.high_percentile, 0.0, 100.0);
    v.number("intensity_gamma", f.intensity.gamma, 1e-3, 100.0);
    v.choice(
        "intensity_range_compensation", f.intensity.range_compensation,
        ChoiceNames<frontend::RangeCompensation>{{"none", frontend::RangeCompensation::none},
                                                 {"squared", frontend::RangeCompensation::squared},
                                                 {"auto", frontend::RangeCompensation::automatic}});
    v.integer("detection_max_width", f.detection_max_width, 0, 100000);
    v.integer("min_keypoints", f.min_keypoints, 0, 100000);
    v.number("adaptive_contrast_divisor", f.adaptive_contrast_divisor, 1.0, 1000.0);
    v.integer("depth_edge_radius_px", f.depth_edge_radius_px, 0, 100);
    v.number("depth_edge_sigmas", f.depth_edge_sigmas, 1e-6, 1000.0);
    v.choice("range_sampling", f.range_sampling.mode,
             ChoiceNames<frontend::RangeSampling>{{"nearest", frontend::RangeSampling::nearest},
                                                  {"bilinear", frontend::RangeSampling::bilinear}});
    v.number("range_bilinear_max_spread_sigmas", f.range_sampling.max_spread_sigmas, 1e-6, 1000.0);
  });

  camera::PointNoiseConfig& n = c.method.vro.features.point_noise;
  v.section("point_noise", [&] {
    v.number("pixel_sigma_px", n.pixel_sigma_px, 1e-6, 100.0);
    v.number("range_sigma_base_m", n.range_sigma_base_m, 1e-6, 10.0);
    v.number("range_sigma_ratio", n.range_sigma_ratio, 0.0, 1.0);
  });

  visit_matching(v, "matching", c.method.vro.matching);
  visit_ransac(v, "ransac", c.method.vro.ransac);
  visit_bootstrap(v, "bootstrap", c.method.vro.bootstrap);

  v.section("vro", [&] {
    v.choice("fit", c.method.vro.fit,
             ChoiceNames<frontend::VroFit>{{"horn", frontend::VroFit::horn},
                                           {"anisotropic", frontend::VroFit::anisotropic}});
    v.number("failure_sigma_translation_m", c.method.vro.failure_sigma_translation_m, 1e-6, 100.0);
    v.number("failure_sigma_rotation", c.method.vro.failure_sigma_rotation, 1e-6, 10.0);
    v.number("retry_ratio", c.method.vro.retry_ratio, 0.0, 1.0);
    v.flag("guided_retry", c.method.vro.guided_retry);
    v.number("guided_radius_fraction", c.method.vro.guided_radius_fraction, 1e-6, 1.0);
    v.number("guided_ratio", c.method.vro.guided_ratio, 1e-6, 1.0);
    v.choice("failure_motion", c.method.vro.failure_motion,
             ChoiceNames<frontend::FailureMotion>{
                 {"zero", frontend::FailureMotion::zero},
                 {"constant_velocity", frontend::FailureMotion::constant_velocity}});
  });

  pipeline::EkfSlamConfig& e = c.method.ekf;
  v.section("ekf", [&] {
    v.number("pixel_sigma_px", e.update.pixel_sigma_px, 1e-6, 100.0);
    frontend::KeypointNoiseConfig& k = e.keypoint_noise;
    v.flag("estimate_pixel_sigma", k.enabled);
    v.integer("pixel_sigma_window", k.window, std::size_t{1}, kMaxCount);
    v.integer("pixel_sigma_min_residuals", k.min_residuals, std::size_t{1}, kMaxCount);
    v.number("pixel_sigma_min_px", k.min_sigma_px, 1e-6, 100.0);
    v.number("pixel_sigma_max_px", k.max_sigma_px, 1e-6, 100.0);
    frontend::RangeNoiseConfig& r = e.range_noise;
    v.flag("estimate_range_sigma", r.enabled);
    v.integer("range_sigma_window", r.window, std::size_t{1}, kMaxCount);
    v.integer("range_sigma_min_residuals", r.min_residuals, std::size_t{1}, kMaxCount);
    v.number("range_sigma_min_scale", r.min_scale, 1e-6, 1000.0);
    v.number("range_sigma_max_scale", r.max_scale, 1e-6, 1000.0);
    v.number("initial_sigma_translation_m", e.initial_sigma_translation_m, 1e-9, 10.0);
    v.number("initial_sigma_rotation", e.initial_sigma_rotation, 1e-9, 1.0);
    v.number("search_gate_probability", e.icm.gate_probability, 0.5, 0.999999);
    v.number("max_descriptor_distance_l2", e.icm.max_descriptor_distance_l2, 0.0, 1e6);
    v.number("max_descriptor_distance_hamming", e.icm.max_descriptor_distance_hamming, 0.0, 256.0);
    v.number("ransac_inlier_threshold_px", e.ransac.inlier_threshold_px, 1e-3, 100.0);
    v.number("ransac_confidence", e.ransac.confidence, 0.5, 0.999999);
    v.integer("ransac_max_hypotheses", e.ransac.max_hypotheses, std::size_t{1}, kMaxCount);
    v.number("hii_gate_probability", e.ransac.hii_gate_probability, 0.5, 0.999999);
    v.flag("observe_range", e.observe_range);
    v.integer("min_icms_for_update", e.min_icms_for_update, std::size_t{0}, kMaxCount);
    v.integer("min_liis_for_update", e.min_liis_for_update, std::size_t{0}, kMaxCount);
    v.flag("odometry_check", e.odometry_check);
    v.number("odometry_check_probability", e.odometry_check_probability, 1e-6, 0.999999);
    v.flag("reset_after_vro_failure", e.reset_after_vro_failure);
    v.number("range_gate_probability", e.range_gate_probability, 0.5, 0.999999);
    v.choice(
        "frame", e.frame,
        ChoiceNames<pipeline::FilterFrame>{{"world", pipeline::FilterFrame::world},
                                           {"robocentric", pipeline::FilterFrame::robocentric}});
    v.choice("shared_odometry", e.shared_odometry,
             ChoiceNames<pipeline::SharedOdometry>{{"ignore", pipeline::SharedOdometry::ignore},
                                                   {"inflate", pipeline::SharedOdometry::inflate}});
    v.choice("map_descriptor", e.map_descriptor,
             ChoiceNames<pipeline::MapDescriptor>{{"first", pipeline::MapDescriptor::first},
                                                  {"latest", pipeline::MapDescriptor::latest}});
    v.number("landmark_drift_px", e.landmark_drift_px, 0.0, 100.0);
    frontend::KeypointDriftConfig& d = e.keypoint_drift;
    v.flag("estimate_landmark_drift", d.enabled);
    v.integer("landmark_drift_window", d.window, std::size_t{1}, kMaxCount);
    v.integer("landmark_drift_min_residuals", d.min_residuals, std::size_t{1}, kMaxCount);
    v.integer("landmark_drift_min_tracks", d.min_tracks, std::size_t{4}, kMaxCount);
    v.number("landmark_drift_max_px", d.max_sigma_px, 1e-6, 100.0);
    v.flag("landmark_drift_remove_shared", d.remove_shared);
    v.integer("update_iterations", e.update.max_iterations, std::size_t{1}, std::size_t{100});
    v.number("update_step_tolerance", e.update.step_tolerance, 0.0, 1.0);
  });

  filter::ConsistencyConfig& t = e.consistency;
  v.section("consistency", [&] {
    v.choice("bounds", t.bounds,
             ChoiceNames<filter::ConsistencyBounds>{{"paper", filter::ConsistencyBounds::paper},
                                                    {"exact", filter::ConsistencyBounds::exact}});
    v.integer("min_tracked_steps", t.min_tracked_steps, 1, 10000);
    v.number("pass_ratio", t.pass_ratio, 0.0, 1.0);
    v.number("lower_probability", t.lower_probability, 1e-6, 0.5);
    v.number("upper_probability", t.upper_probability, 0.5, 0.999999);
    v.number("failure_significance", t.failure_significance, 0.0, 0.5);
  });

  filter::MapManagementConfig& mm = e.map;
  v.section("map", [&] {
    v.number("min_observed_ratio", mm.min_observed_ratio, 0.0, 1.0);
    v.integer("min_predictions_to_judge", mm.min_predictions_to_judge, 1, 10000);
    v.integer("max_steps_out_of_view", mm.max_steps_out_of_view, 1, 10000);
    v.integer("target_features", mm.target_features, std::size_t{1}, std::size_t{5000});
  });

  baseline::BaselineConfig& bl = c.method.baseline;
  v.section("baseline", [&] {
    v.number("max_depth_m", bl.max_depth_m, 1e-3, 1000.0);
    v.number("max_depth_difference_m", bl.max_depth_difference_m, 1e-6, 100.0);
    v.number("max_translation_m", bl.max_translation_m, 1e-6, 100.0);
    v.number("max_rotation_deg", bl.max_rotation_deg, 1e-6, 180.0);
  });

  visit_loop(v, c.method.loop);

  pipeline::PipelineConfig& p = c.method.pipeline;
  v.section("pipeline", [&] {
    v.number("mounting_tilt_deg", p.mounting_tilt_deg, -90.0, 90.0);
    v.number("max_time_difference_s", p.max_time_difference_s, 0.0, 10.0);
  });
}

}  // namespace ekfslam::config
