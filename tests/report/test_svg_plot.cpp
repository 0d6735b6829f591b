#include "ekfslam/report/svg_plot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include "ekfslam/report/markup.hpp"
#include "text_search.hpp"

namespace ekfslam::report {
namespace {

using test::count_occurrences;

// The pixel coordinates of every <polyline>, in order.
std::vector<std::vector<PlotPoint>> polylines(const std::string& svg) {
  std::vector<std::vector<PlotPoint>> out;
  const std::regex polyline(R"(<polyline[^>]* points="([^"]*)\")");
  const std::regex point(R"((-?[0-9.]+),(-?[0-9.]+))");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), polyline);
       it != std::sregex_iterator(); ++it) {
    const std::string points = (*it)[1];
    std::vector<PlotPoint> line;
    for (auto p = std::sregex_iterator(points.begin(), points.end(), point);
         p != std::sregex_iterator(); ++p) {
      line.push_back({std::stod((*p)[1]), std::stod((*p)[2])});
    }
    out.push_back(line);
  }
  return out;
}

TEST(Markup, EscapesTheFiveXmlCharacters) {
  EXPECT_EQ(escape_xml(R"(a<b & "c" > 'd')"), "a&lt;b &amp; &quot;c&quot; &gt; &#39;d&#39;");
  EXPECT_EQ(escape_xml("χ²(2) ε̄"), "χ²(2) ε̄");  // UTF-8 passes through
}

TEST(Markup, FormatsNumbersAndMarksMissingOnes) {
  EXPECT_EQ(format_fixed(0.04331, 4), "0.0433");
  EXPECT_EQ(format_fixed(std::nan(""), 2), "–");
  EXPECT_EQ(format_fixed(INFINITY, 2, "n/a"), "n/a");
}

TEST(SvgPlot, AxesCoverTheDataAtNiceTicks) {
  SvgPlot plot({.title = "t"});
  plot.add_line("a", {{0.0, 0.01}, {4.0, 0.2}, {9.6, 0.48}}, "#000");
  const auto [x, y] = plot.axes();
  EXPECT_DOUBLE_EQ(x.lo, 0.0);
  EXPECT_DOUBLE_EQ(x.hi, 10.0);
  EXPECT_DOUBLE_EQ(y.lo, 0.0);
  EXPECT_DOUBLE_EQ(y.hi, 0.5);
  const std::string svg = plot.render();
  for (const char* label : {">0<", ">2<", ">10<", ">0.1<", ">0.5<"}) {
    EXPECT_NE(svg.find(label), std::string::npos) << label;
  }
}

TEST(SvgPlot, FixedEndsOverrideTheData) {
  SvgPlot plot({.y_min = 0.0, .y_max = 1.0});
  plot.add_line("ratio", {{0.0, 0.5}, {1.0, 0.8}}, "#000");
  const auto [x, y] = plot.axes();
  EXPECT_DOUBLE_EQ(y.lo, 0.0);
  EXPECT_DOUBLE_EQ(y.hi, 1.0);
}

TEST(SvgPlot, VerticalLinesWidenOnlyTheXAxis) {
  SvgPlot plot({});
  plot.add_line("a", {{0.0, 1.0}, {1.0, 2.0}}, "#000");
  plot.add_vertical_lines("events", {3.0}, "#f00");
  const auto [x, y] = plot.axes();
  EXPECT_GE(x.hi, 3.0);
  EXPECT_DOUBLE_EQ(y.lo, 1.0);
  EXPECT_DOUBLE_EQ(y.hi, 2.0);
}

TEST(SvgPlot, EqualAspectDrawsAUnitAsLongOnBothAxes) {
  SvgPlot plot({.width = 600, .height = 400, .equal_aspect = true});
  plot.add_line("x", {{0.0, 0.0}, {1.0, 0.0}}, "#000");
  plot.add_line("y", {{0.0, 0.0}, {0.0, 1.0}}, "#000");
  plot.add_line("far", {{5.0, 0.2}}, "#000");  // a long x range, a short y range
  const auto lines = polylines(plot.render());
  ASSERT_EQ(lines.size(), 3u);
  const double unit_x = std::abs(lines[0][1].x - lines[0][0].x);
  const double unit_y = std::abs(lines[1][1].y - lines[1][0].y);
  EXPECT_GT(unit_x, 10.0);
  EXPECT_NEAR(unit_x, unit_y, 0.15);        // coordinates are written to 0.1 px
  EXPECT_LT(lines[1][1].y, lines[1][0].y);  // y grows upward
}

TEST(SvgPlot, TextIsEscaped) {
  SvgPlot plot({.title = "a<b & \"c\"", .x_label = "x<1", .y_label = "y&z"});
  plot.add_line("</svg><script>", {{0.0, 0.0}, {1.0, 1.0}}, "#000");
  const std::string svg = plot.render();
  EXPECT_NE(svg.find("a&lt;b &amp; &quot;c&quot;"), std::string::npos);
  EXPECT_NE(svg.find("x&lt;1"), std::string::npos);
  EXPECT_NE(svg.find("y&amp;z"), std::string::npos);
  EXPECT_EQ(svg.find("<script>"), std::string::npos);
  EXPECT_EQ(count_occurrences(svg, "</svg>"), 2u);  // the figure and its plot area only
}

TEST(SvgPlot, ANonFinitePointBreaksTheLine) {
  SvgPlot plot({});
  plot.add_line("a", {{0.0, 0.0}, {1.0, 1.0}, {2.0, std::nan("")}, {3.0, 1.0}, {4.0, 0.0}}, "#000");
  const auto lines = polylines(plot.render());
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].size(), 2u);
  EXPECT_EQ(lines[1].size(), 2u);
}

TEST(SvgPlot, LegendListsLabelledSeriesOnly) {
  SvgPlot plot({});
  plot.add_line("ground truth", {{0.0, 0.0}, {1.0, 1.0}}, "#222");
  plot.add_scatter("", {{0.5, 0.5}}, "#222");
  plot.add_bars("bins", {{0.0, 0.5, 0.0, 1.0}}, "#1f77b4");
  const std::string svg = plot.render();
  EXPECT_NE(svg.find(">ground truth</text>"), std::string::npos);
  EXPECT_NE(svg.find(">bins</text>"), std::string::npos);
  EXPECT_EQ(count_occurrences(svg, "<circle"),
            1u);  // the unlabelled scatter's dot, no legend sample
  EXPECT_EQ(svg.find("no data"), std::string::npos);
}

TEST(SvgPlot, BarsSpanTheirBinsInPixels) {
  SvgPlot plot(
      {.width = 500, .height = 300, .x_min = 0.0, .x_max = 4.0, .y_min = 0.0, .y_max = 2.0});
  plot.add_bars("", {{0.0, 1.0, 0.0, 2.0}, {1.0, 2.0, 0.0, 1.0}}, "#123456");
  const std::string svg = plot.render();
  const std::regex bar(
      R"re(<rect x="([0-9.]+)" y="([0-9.]+)" width="([0-9.]+)" height="([0-9.]+)" fill="#123456")re");
  std::vector<std::smatch> bars;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), bar); it != std::sregex_iterator();
       ++it) {
    bars.push_back(*it);
  }
  ASSERT_EQ(bars.size(), 2u);
  const double width0 = std::stod(bars[0][3]);
  const double height0 = std::stod(bars[0][4]);
  EXPECT_NEAR(std::stod(bars[1][3]), width0, 0.15);         // equal bins
  EXPECT_NEAR(std::stod(bars[1][4]), height0 / 2.0, 0.15);  // half as tall
  EXPECT_NEAR(std::stod(bars[1][1]), std::stod(bars[0][1]) + width0, 0.15);
}

TEST(SvgPlot, CategoriesReplaceTheNumericXTicks) {
  SvgPlot plot({});
  plot.add_bars("", {{-0.3, 0.3, 0.0, 1.0}, {0.7, 1.3, 0.0, 2.0}}, "#000");
  plot.set_x_categories({{0.0, "vro"}, {1.0, "ekf-fr"}});
  const std::string svg = plot.render();
  EXPECT_NE(svg.find(">vro</text>"), std::string::npos);
  EXPECT_NE(svg.find(">ekf-fr</text>"), std::string::npos);
  EXPECT_EQ(svg.find(">0.5</text>"), std::string::npos);
}

TEST(SvgPlot, APlotWithoutDataSaysSo) {
  SvgPlot plot({.title = "empty"});
  plot.add_line("nothing", {}, "#000");
  const std::string svg = plot.render();
  EXPECT_NE(svg.find("no data"), std::string::npos);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
}

}  // namespace
}  // namespace ekfslam::report
