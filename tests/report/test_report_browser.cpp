// The report as a person sees it: rendered by headless Chromium, it must load without
// errors, keep every SVG plot through the browser's parser and paint them.
// Skipped (with a message) when Chromium is not installed; `make test` installs it.

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>

#include "ekfslam/report/html_report.hpp"
#include "report_fixtures.hpp"
#include "text_search.hpp"

namespace ekfslam::report {
namespace {

using test::count_occurrences;
using test::read_text_file;

namespace fs = std::filesystem;

// EKFSLAM_CHROMIUM, else `chromium` or `chromium-browser` on the PATH.
std::optional<fs::path> find_chromium() {
  if (const char* env = std::getenv("EKFSLAM_CHROMIUM")) {
    return fs::path(env);
  }
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "";
  for (std::size_t start = 0; start <= dirs.size();) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    for (const char* name : {"chromium", "chromium-browser"}) {
      const fs::path candidate = fs::path(dirs.substr(start, end - start)) / name;
      std::error_code ec;
      if (fs::is_regular_file(candidate, ec)) {
        return candidate;
      }
    }
    start = end + 1;
  }
  return std::nullopt;
}

// The report of the wall runs, written once for the suite.
class ReportInBrowser : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!find_chromium()) {
      return;
    }
    runs_ = new test::WallRuns(20);
    report_ = runs_->scratch() / "report.html";
    write_report(runs_->run_dirs(), report_);
  }
  static void TearDownTestSuite() {
    delete runs_;
    runs_ = nullptr;
  }

  void SetUp() override {
    const auto found = find_chromium();
    if (!found) {
      GTEST_SKIP() << "chromium not found (set EKFSLAM_CHROMIUM, or run "
                      "`scripts/install-deps.sh --test`, which `make test` does)";
    }
    chromium_ = *found;
  }

  // Runs Chromium headless on `page` with `action` (--dump-dom, --screenshot=...), its
  // stdout to `out` and stderr to `out`.stderr; returns the exit status.
  int chromium(const fs::path& page, const std::string& action, const fs::path& out) const {
    const fs::path profile = out.string() + ".profile";
    const std::string command =
        "timeout 120 '" + chromium_.string() +
        "' --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
        "--disable-background-networking --disable-component-update --disable-sync "
        "--disable-dev-shm-usage --user-data-dir='" +
        profile.string() + "' --window-size=1400,5200 " + action + " 'file://" + page.string() +
        "' > '" + out.string() + "' 2> '" + out.string() + ".stderr'";
    return std::system(command.c_str());
  }

  // The DOM of `page` after loading, as Chromium serializes it.
  std::string dump_dom(const fs::path& page, const std::string& name) const {
    const fs::path out = runs_->scratch() / name;
    EXPECT_EQ(chromium(page, "--dump-dom", out), 0) << read_text_file(out.string() + ".stderr");
    const std::string dom = read_text_file(out);
    EXPECT_FALSE(dom.empty()) << read_text_file(out.string() + ".stderr");
    return dom;
  }

  static std::optional<std::string> page_error(const std::string& dom) {
    const std::string attribute = "data-page-error-message=\"";
    const auto start = dom.find(attribute);
    if (start == std::string::npos) {
      return std::nullopt;
    }
    const auto value = start + attribute.size();
    return dom.substr(value, dom.find('"', value) - value);
  }

  fs::path chromium_;
  static test::WallRuns* runs_;
  static fs::path report_;
};
test::WallRuns* ReportInBrowser::runs_ = nullptr;
fs::path ReportInBrowser::report_;

TEST_F(ReportInBrowser, LoadsWithoutErrorsAndKeepsEveryPlot) {
  const std::string dom = dump_dom(report_, "dom.html");
  const auto error = page_error(dom);
  EXPECT_FALSE(error.has_value()) << "the page reported an error: " << error.value_or("");

  // Every plot survived parsing as SVG, with its drawing inside.
  const std::string source = read_text_file(report_);
  const std::size_t plots = count_occurrences(source, "<svg xmlns=");
  EXPECT_EQ(plots, 9u);
  EXPECT_EQ(count_occurrences(dom, "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\""),
            plots);
  const auto areas = test::element_contents(dom, "<svg class=\"plot-area\"", "</svg>");
  for (std::size_t i = 0; i < areas.size(); ++i) {
    EXPECT_TRUE(areas[i].find("<polyline") != std::string::npos ||
                areas[i].find("<rect") != std::string::npos)
        << "plot " << i << " is empty";
  }
  EXPECT_EQ(areas.size(), plots);
}

TEST_F(ReportInBrowser, TheErrorMarkerCatchesFailures) {
  // The check above can fail: a script error and a blocked network image are marked.
  const std::string html = read_text_file(report_);
  std::string broken_script = html;
  broken_script.insert(broken_script.find("</body>"), "<script>no_such_function();</script>");
  std::string network_image = html;
  network_image.insert(network_image.find("<h1>"), "<img src=\"http://192.0.2.1/x.png\">");
  for (const auto& [name, page] :
       {std::pair{"script", broken_script}, std::pair{"image", network_image}}) {
    const fs::path file = runs_->scratch() / (std::string(name) + ".html");
    std::ofstream(file) << page;
    EXPECT_TRUE(page_error(dump_dom(file, std::string(name) + "_dom.html")).has_value()) << name;
  }
}

TEST_F(ReportInBrowser, PaintsThePlots) {
  const fs::path png = runs_->scratch() / "report.png";
  const fs::path log = runs_->scratch() / "screenshot.txt";
  ASSERT_EQ(chromium(report_, "--screenshot='" + png.string() + "'", log), 0)
      << read_text_file(log.string() + ".stderr");
  const cv::Mat image = cv::imread(png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty()) << "no screenshot: " << read_text_file(log.string() + ".stderr");
  EXPECT_EQ(image.cols, 1400);
  // The runs' colours (Tableau blue, orange, green: vro, ekf, ekf-fr) are on the page.
  const auto pixels_near = [&](int r, int g, int b) {
    cv::Mat mask;
    cv::inRange(image, cv::Scalar(b - 12, g - 12, r - 12), cv::Scalar(b + 12, g + 12, r + 12),
                mask);
    return cv::countNonZero(mask);
  };
  EXPECT_GT(pixels_near(0x1f, 0x77, 0xb4), 200);
  EXPECT_GT(pixels_near(0xff, 0x7f, 0x0e), 200);
  EXPECT_GT(pixels_near(0x2c, 0xa0, 0x2c), 200);
  // And a good part of it is not background.
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(grey < 200), static_cast<int>(image.total() / 100));
}

}  // namespace
}  // namespace ekfslam::report
