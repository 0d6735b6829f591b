#pragma once
// Looking into the text the report tests produce (SVG, HTML, the browser's DOM).

#include <cstddef>
#include <string>
#include <vector>

#include "support/test_data.hpp"

namespace ekfslam::test {

inline bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

/// How often `needle` occurs in `haystack`, not overlapping.
inline std::size_t count_occurrences(const std::string& haystack, const std::string& needle) {
  std::size_t n = 0;
  for (auto pos = haystack.find(needle); pos != std::string::npos;
       pos = haystack.find(needle, pos + needle.size())) {
    ++n;
  }
  return n;
}

/// The text between each element that starts with `open_tag_start` (e.g. `<svg class="x"`)
/// and the first `close_tag` after it, in order. Plain searching: std::regex recurses per
/// character and overflows the stack on a browser's DOM under AddressSanitizer.
inline std::vector<std::string> element_contents(const std::string& text,
                                                 const std::string& open_tag_start,
                                                 const std::string& close_tag) {
  std::vector<std::string> contents;
  for (auto pos = text.find(open_tag_start); pos != std::string::npos;
       pos = text.find(open_tag_start, pos + open_tag_start.size())) {
    const auto body = text.find('>', pos);
    const auto end = body == std::string::npos ? body : text.find(close_tag, body);
    if (end == std::string::npos) {
      break;
    }
    contents.push_back(text.substr(body + 1, end - body - 1));
  }
  return contents;
}

}  // namespace ekfslam::test
