#pragma once
// Text helpers shared by the SVG plots and the HTML report.

#include <string>
#include <string_view>

namespace ekfslam::report {

/// `text` with & < > " ' replaced by their entities: safe as XML/HTML text and inside
/// quoted attribute values.
std::string escape_xml(std::string_view text);

/// `value` with `decimals` decimals ("%.*f"); `missing` for NaN or ±∞.
std::string format_fixed(double value, int decimals, std::string_view missing = "–");

/// A table cell holding `html` as is.
std::string cell(const std::string& html);

/// A small square of `colour` (a CSS colour) before a run's name.
std::string swatch(const std::string& colour);

/// <figure> holding an inline <svg> and its caption (`caption_html` is inserted as is).
std::string html_figure(const std::string& svg, const std::string& caption_html);

}  // namespace ekfslam::report
