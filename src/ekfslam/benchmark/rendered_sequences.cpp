#include "ekfslam/benchmark/rendered_sequences.hpp"

#include "ekfslam/benchmark/parallel_for.hpp"
#include "ekfslam/io/dataset.hpp"

namespace ekfslam::benchmark {

namespace fs = std::filesystem;

std::vector<Sequence> render_sequences(const fs::path& data_dir,
                                       const std::vector<Rendering>& renderings,
                                       std::size_t parallel_jobs) {
  parallel_for(renderings.size(), parallel_jobs, [&](std::size_t i) {
    const fs::path dir = data_dir / renderings[i].name;
    fs::remove_all(dir);
    sim::simulate(*renderings[i].scenario, dir, renderings[i].options);
  });
  std::vector<Sequence> sequences;
  const SequenceSearch search;
  for (const Rendering& r : renderings) {
    const auto dataset = io::open_dataset(data_dir / r.name);
    sequences.push_back(describe_sequence(*dataset, r.name, search.loop_max_gap_ratio));
  }
  return sequences;
}

}  // namespace ekfslam::benchmark
