#include "ekfslam/report/html_report.hpp"

#include <fstream>
#include <system_error>

#include "ekfslam/core/error.hpp"
#include "ekfslam/report/markup.hpp"
#include "ekfslam/report/report_sections.hpp"

namespace ekfslam::report {
namespace {

// Every resource must be inline: the page cannot reach the network even by mistake.
constexpr const char* kContentSecurityPolicy =
    "default-src 'none'; style-src 'unsafe-inline'; script-src 'unsafe-inline'; img-src data:";

// Installed first: counts failures (script errors, blocked or missing resources, policy
// violations) on <html data-page-errors> and keeps the last message, for the browser test.
constexpr const char* kErrorMarkerScript = R"(<script>
(function () {
  var root = document.documentElement;
  function mark(message) {
    root.setAttribute('data-page-errors', String(Number(root.getAttribute('data-page-errors') || 0) + 1));
    root.setAttribute('data-page-error-message', String(message));
  }
  window.addEventListener('error', function (e) { mark(e.message || (e.target && e.target.outerHTML) || 'error'); }, true);
  window.addEventListener('unhandledrejection', function (e) { mark(e.reason); });
  document.addEventListener('securitypolicyviolation', function (e) { mark('blocked ' + e.blockedURI); });
})();
</script>
)";

constexpr const char* kStyle = R"(<style>
body { font-family: sans-serif; margin: 24px auto; max-width: 1320px; color: #222; padding: 0 16px; }
h1 { font-size: 22px; margin-bottom: 4px; }
h2 { font-size: 18px; border-bottom: 1px solid #ccc; padding-bottom: 4px; margin-top: 32px; }
table { border-collapse: collapse; font-size: 13px; margin: 8px 0; }
th, td { border: 1px solid #ddd; padding: 4px 8px; text-align: right; }
th { background: #f4f4f4; }
td:first-child, th:first-child { text-align: left; }
.swatch { display: inline-block; width: 10px; height: 10px; margin-right: 6px; border-radius: 2px; }
.figures { display: flex; flex-wrap: wrap; gap: 16px; }
figure { margin: 8px 0; }
figcaption { font-size: 12px; color: #555; max-width: 640px; margin-top: 4px; }
svg.plot { max-width: 100%; height: auto; border: 1px solid #eee; }
.note, .notes { font-size: 12px; color: #555; }
nav a { margin-right: 12px; font-size: 13px; }
</style>
)";

}  // namespace

std::string build_report(const std::vector<std::filesystem::path>& run_dirs,
                         const ReportOptions& options) {
  if (run_dirs.empty()) {
    throw InputError("no run folder given (give the folders that `ekfslam run --out` wrote)");
  }
  std::vector<RunRecord> records;
  for (const auto& dir : run_dirs) {
    records.push_back(read_run(dir, options.ground_truth_file));
  }
  const ReportRuns runs = prepare_runs(std::move(records));

  std::string html = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta http-equiv=\"Content-Security-Policy\" content=\"" +
          std::string(kContentSecurityPolicy) + "\">\n";
  html += kErrorMarkerScript;
  html += "<title>" + escape_xml(options.title) + "</title>\n";
  html += kStyle;
  html += "</head>\n<body>\n<h1>" + escape_xml(options.title) + "</h1>\n<p class=\"note\">Runs: ";
  for (std::size_t i = 0; i < runs.runs.size(); ++i) {
    html += (i ? ", " : "") + std::string("<code>") + escape_xml(runs.runs[i].record.dir.string()) +
            "</code>";
  }
  html +=
      "</p>\n<nav><a href=\"#summary\">Summary</a><a href=\"#trajectories\">Trajectories</a>"
      "<a href=\"#error\">Error over time</a><a href=\"#nees\">NEES</a>"
      "<a href=\"#consistency\">Consistency test</a>"
      "<a href=\"#nis\">NIS</a><a href=\"#loops\">Loop closure</a>"
      "<a href=\"#timing\">Timing</a></nav>\n";
  html += summary_section(runs);
  html += trajectory_section(runs);
  html += error_section(runs);
  html += nees_section(runs);
  html += consistency_section(runs);
  html += nis_section(runs);
  html += loop_section(runs);
  html += timing_section(runs);
  return html + "</body>\n</html>\n";
}

void write_report(const std::vector<std::filesystem::path>& run_dirs,
                  const std::filesystem::path& out_file, const ReportOptions& options) {
  const std::string html = build_report(run_dirs, options);
  std::error_code ec;
  if (out_file.has_parent_path()) {
    std::filesystem::create_directories(out_file.parent_path(), ec);
  }
  std::ofstream out(out_file);
  out << html;
  if (!out) {
    throw InputError("cannot write the report '" + out_file.string() +
                     "' (give --out a file in a folder you can write)");
  }
}

}  // namespace ekfslam::report
