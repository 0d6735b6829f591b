#include "ekfslam/report/markup.hpp"

#include <cmath>
#include <cstdio>

namespace ekfslam::report {

std::string escape_xml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string format_fixed(double value, int decimals, std::string_view missing) {
  if (!std::isfinite(value)) {
    return std::string(missing);
  }
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

std::string cell(const std::string& html) {
  return "<td>" + html + "</td>";
}

std::string swatch(const std::string& colour) {
  return "<span class=\"swatch\" style=\"background:" + escape_xml(colour) + "\"></span>";
}

std::string html_figure(const std::string& svg, const std::string& caption_html) {
  return "<figure>\n" + svg + "<figcaption>" + caption_html + "</figcaption>\n</figure>\n";
}

}  // namespace ekfslam::report
