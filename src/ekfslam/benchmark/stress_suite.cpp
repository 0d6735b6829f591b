#include "ekfslam/benchmark/stress_suite.hpp"

#include "ekfslam/benchmark/parallel_for.hpp"
#include "ekfslam/benchmark/rendered_sequences.hpp"
#include "ekfslam/core/error.hpp"
#include "ekfslam/io/dataset.hpp"
#include "ekfslam/sim/tof_camera.hpp"

namespace ekfslam::benchmark {

namespace fs = std::filesystem;

namespace {

io::TumSubsequenceOptions every(std::size_t step, double contrast = 1.0, double blur = 0.0) {
  io::TumSubsequenceOptions o;
  o.step = step;
  o.contrast = contrast;
  o.blur_sigma_px = blur;
  return o;
}

std::vector<Sequence> derive_sequences(const fs::path& data_dir, const fs::path& out_data_dir,
                                       const SimulatedSequences& simulation,
                                       std::size_t parallel_jobs) {
  if (io::detect_dataset_format(data_dir) != io::DatasetFormat::tum) {
    throw InputError("the stress suite derives its recorded sequences from a TUM folder: '" +
                     data_dir.string() + "' is not one (rgb.txt, depth.txt; docs/formats.md)");
  }
  const std::string base = folder_name(data_dir);
  const std::vector<DerivedStress>& derived = stress_derived_sequences();
  parallel_for(derived.size(), parallel_jobs, [&](std::size_t i) {
    const fs::path dir = out_data_dir / (base + "-" + derived[i].suffix);
    fs::remove_all(dir);
    io::TumSubsequenceOptions options = derived[i].options;
    options.max_frames = simulation.max_frames;
    (void)io::write_tum_subsequence(data_dir, dir, options);
  });
  std::vector<Sequence> sequences;
  const SequenceSearch search;
  for (const DerivedStress& d : derived) {
    const std::string name = base + "-" + d.suffix;
    const auto dataset = io::open_dataset(out_data_dir / name);
    sequences.push_back(describe_sequence(*dataset, name, search.loop_max_gap_ratio));
  }
  return sequences;
}

}  // namespace

const std::vector<SimulatedStress>& stress_simulated_sequences() {
  static const std::vector<SimulatedStress> all = {
      {"stress-indoor7-fps3", "paper-indoor-7", 3.0, 0.3, 1.0,
       "low frame rate: paper-indoor-7 at 3 frames/s (10 cm a frame)"},
      {"stress-indoor7-fps1.5", "paper-indoor-7", 1.5, 0.3, 1.0,
       "low frame rate: paper-indoor-7 at 1.5 frames/s (20 cm a frame)"},
      {"stress-outdoor2-fps3", "paper-outdoor-2", 3.0, 0.3, 1.0,
       "low frame rate: paper-outdoor-2 at 3 frames/s (10 cm a frame)"},
      {"stress-outdoor2-fps1.5", "paper-outdoor-2", 1.5, 0.3, 1.0,
       "low frame rate: paper-outdoor-2 at 1.5 frames/s (20 cm a frame)"},
      {"stress-lowtexture", "stress-lowtexture", 10.0, 0.3, 1.0,
       "low texture: paper-indoor-7's room, its far 40 % (floor, walls, boxes) at half the "
       "texture contrast"},
      {"stress-notexture", "stress-notexture", 10.0, 0.3, 1.0,
       "no texture: paper-indoor-7's room, its far 40 % (floor, walls, boxes) without texture"},
      {"stress-fastturn", "stress-fastturn", 10.0, 0.5, 1.0,
       "fast turns: a 12 m loop with tight corners at 0.5 m/s"},
      {"stress-indoor6-noise3", "paper-indoor-6", 10.0, 0.3, 3.0,
       "noisy sensor: paper-indoor-6 with the amplitude and range noise σ × 3 (keypoints "
       "σ ≈ 0.65 px against 0.26, range σ ≈ 3 cm at 1.5 m)"},
  };
  return all;
}

const std::vector<DerivedStress>& stress_derived_sequences() {
  static const std::vector<DerivedStress> all = {
      {"every10", every(10), "low frame rate: every 10th frame (3 frames/s from 30)"},
      {"every20", every(20), "low frame rate: every 20th frame (1.5 frames/s from 30)"},
      {"degraded", every(5, 0.4, 1.5),
       "degraded images: every 5th frame, colour contrast × 0.4, Gaussian blur σ 1.5 px"},
  };
  return all;
}

std::vector<std::string> stress_sequence_names(const fs::path& data_dir) {
  std::vector<std::string> names;
  for (const SimulatedStress& s : stress_simulated_sequences()) {
    names.push_back(s.name);
  }
  if (!data_dir.empty()) {
    for (const DerivedStress& d : stress_derived_sequences()) {
      names.push_back(folder_name(data_dir) + "-" + d.suffix);
    }
  }
  return names;
}

std::string stress_description(const std::string& name) {
  for (const SimulatedStress& s : stress_simulated_sequences()) {
    if (s.name == name) {
      return s.stresses;
    }
  }
  for (const DerivedStress& d : stress_derived_sequences()) {
    const std::string suffix = "-" + d.suffix;
    if (name.size() > suffix.size() && name.ends_with(suffix)) {
      return d.stresses;
    }
  }
  return "";
}

std::vector<Sequence> prepare_stress_sequences(const fs::path& data_dir,
                                               const fs::path& out_data_dir,
                                               const SimulatedSequences& simulation,
                                               std::size_t parallel_jobs,
                                               std::vector<std::string>& notes) {
  std::vector<Rendering> renderings;
  for (const SimulatedStress& s : stress_simulated_sequences()) {
    Rendering r{s.name, &sim::find_scenario(s.scenario), {}};
    r.options.fps = s.fps;
    r.options.speed_mps = s.speed_mps;
    r.options.camera = sim::with_sensor_noise_scaled(r.options.camera, s.sensor_noise_scale);
    r.options.seed = simulation.sensor_seed;
    r.options.max_frames = simulation.max_frames;
    renderings.push_back(std::move(r));
  }
  std::vector<Sequence> sequences = render_sequences(out_data_dir, renderings, parallel_jobs);
  if (data_dir.empty()) {
    notes.push_back(
        "no --data: the sequences derived from a recorded TUM folder (every 10th, every 20th "
        "frame, degraded images) are skipped");
    return sequences;
  }
  for (Sequence& s : derive_sequences(data_dir, out_data_dir, simulation, parallel_jobs)) {
    sequences.push_back(std::move(s));
  }
  return sequences;
}

}  // namespace ekfslam::benchmark
