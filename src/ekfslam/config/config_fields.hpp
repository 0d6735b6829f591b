#pragma once
// Every configuration key, described once. The YAML reader and writer both walk this
// description, so the key list, the defaults and the checks cannot drift apart.
//
// A visitor provides:
//   section(name, body)            — a nested mapping; body() visits its keys
//   number(key, double&, lo, hi)   — a finite number in [lo, hi]
//   optional_number(key, std::optional<double>&, lo, hi)  — "auto" or a number
//   optional_format(key, std::optional<io::DatasetFormat>&) — "auto" or a format name

#include <limits>

#include "ekfslam/config/config.hpp"

namespace ekfslam::config {

template <class Visitor>
void visit_fields(Visitor& v, Config& c) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  v.section("dataset", [&] {
    v.optional_format("format", c.dataset.format);
    v.optional_number("depth_scale", c.dataset.depth_scale, 1e-9, kInf);
  });
}

}  // namespace ekfslam::config
