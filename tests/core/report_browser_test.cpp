// The report of a real `pipe run`, opened in headless Chromium: every image on the page decodes,
// the console stays silent (the page's Content-Security-Policy turns any script or outside load
// into a console message), no script element or event handler reached the DOM, and a screenshot
// shows the page. Skips only when Chromium is not installed (scripts/setup.sh installs it).
#include "browser_check.h"
#include "test_env.h"
#include "engine/report_html.h"

#include <pipe/io.h>
#include <pipe/plot.h>
#include <pipe/process.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sstream>

namespace fs = std::filesystem;
using pipe_test::chromium_installed;
using pipe_test::check_in_browser;
using pipe_test::expect_screenshot;
using pipe_test::PageCheck;
using pipe_test::run_pipe;
using pipe_test::screenshot_dir;

namespace {

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
std::string quoted(const fs::path& p) { return quoted(p.string()); }

const char* kPipeline = R"(pipeline: report-demo
seed: 3
stages:
  draw:   {use: example.random_matrix, with: {rows: 6, cols: 9}}
  scale:  {use: example.scale, in: {x: draw.matrix}}
  plot:   {use: artifacts.plot, in: {m: scale.y}}
  broken: {use: artifacts.fail, in: {m: draw.matrix}}
  after:  {use: example.scale, in: {x: broken.out}}
)";

}  // namespace

TEST(ReportInBrowser, TheInspectorNoticesBrokenImagesScriptsAndConsoleErrors) {
  if (!chromium_installed()) GTEST_SKIP() << "chromium is not installed (scripts/setup.sh installs it)";
  pipe_test::TempDir dir;
  // A page with one good image, one that does not decode, one the policy blocks, and a script.
  pipeline::io::write_file_atomic(dir / "bad.html", R"(<!DOCTYPE html><html><head><meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="default-src 'none'; img-src data:; style-src 'unsafe-inline'">
<title>bad</title></head><body>
<img alt="good" src="data:image/svg+xml;base64,PHN2ZyB4bWxucz0iaHR0cDovL3d3dy53My5vcmcvMjAwMC9zdmciIHdpZHRoPSI0IiBoZWlnaHQ9IjQiLz4=">
<img alt="truncated" src="data:image/png;base64,iVBORw0KGgo=">
<img alt="on disk" src="missing.png" onerror="this.title='x'">
<script>console.error('a script ran');</script>
</body></html>
)");
  // Chromium is started from an argument vector: shell syntax in its paths is only text.
  const fs::path scratch = dir / "scratch '$(touch injected)'";
  fs::create_directories(scratch);
  const PageCheck check = check_in_browser(dir / "bad.html", scratch / "bad.png", scratch);
  EXPECT_TRUE(fs::exists(scratch / "bad.png")) << check.output;
  for (const fs::path& where : {dir.path(), scratch, fs::current_path()}) EXPECT_FALSE(fs::exists(where / "injected")) << where;
  ASSERT_TRUE(check.verdict.is_object()) << check.output;
  EXPECT_EQ(check.verdict["images"], 3);
  EXPECT_EQ(check.verdict["broken"], nlohmann::json({"truncated", "on disk"})) << check.verdict;
  EXPECT_EQ(check.verdict["scripts"], 1);
  EXPECT_EQ(check.verdict["handlers"], nlohmann::json({"IMG onerror"}));
  EXPECT_FALSE(check.console.empty()) << "the blocked image and script must show on the console\n" << check.output;
}

// The legibility checks can fail: an image of one colour, text that the page shrinks below 8 px
// (unless the image is an overview linked at full size) and an axis without its label are each
// reported, and a chart from pipe/plot.h passes.
TEST(ReportInBrowser, TheInspectorNoticesEmptyImagesTinyTextAndUnlabelledAxes) {
  if (!chromium_installed()) GTEST_SKIP() << "chromium is not installed (scripts/setup.sh installs it)";
  pipe_test::TempDir dir;
  const auto svg = [](const std::string& body) {
    return pipeline::data_uri("image/svg+xml", "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"400\" height=\"100\" "
                                               "viewBox=\"0 0 400 100\" font-size=\"12\">" + body + "</svg>");
  };
  pipeline::plot::line_chart(dir / "chart.svg", "a chart", "time (s)", "force (N)",
                             {{"noisy", {0, 1, 2, 3, 4, 5}, {1, 3, 2, 4, 3, 5}, "", 1.5, pipeline::plot::Series::Style::line, 3}});
  const std::string page = "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>legibility</title></head><body>\n"
      "<img alt=\"blank\" src=\"" + svg("<rect width=\"100%\" height=\"100%\" fill=\"white\"/>") + "\">\n"
      "<img alt=\"shrunk\" style=\"width: 100px\" src=\"" + svg("<text x=\"10\" y=\"50\">legible at 12 px, not at 3</text>") + "\">\n"
      "<img alt=\"axis\" src=\"" + svg("<line class=\"axis\" data-axis=\"x\" x1=\"0\" y1=\"90\" x2=\"400\" y2=\"90\" stroke=\"black\"/>"
                                           "<text class=\"axis-label\" data-axis=\"y\" x=\"10\" y=\"20\">only y</text>") + "\">\n"
      "<img alt=\"chart\" src=\"" + pipeline::data_uri("image/svg+xml", pipeline::io::read_file(dir / "chart.svg")) + "\">\n"
      "<figure class=\"overview\"><img alt=\"overview\" style=\"width: 100px\" src=\"" + svg("<text x=\"10\" y=\"50\">a wide graph</text>") +
      "\"><figcaption><a href=\"graph.svg\">graph.svg</a></figcaption></figure>\n"
      "<figure class=\"overview\"><img alt=\"unlinked\" style=\"width: 100px\" src=\"" + svg("<text x=\"10\" y=\"50\">no link</text>") +
      "\"></figure>\n"
      "<p style=\"font-size: 6px\">small print</p>\n"
      "<details><summary>folded</summary><p style=\"font-size: 7px\">folded small print</p></details>\n</body></html>\n";
  pipeline::io::write_file_atomic(dir / "legibility.html", page);
  const PageCheck check = check_in_browser(dir / "legibility.html", dir / "legibility.png", dir.path());
  ASSERT_TRUE(check.verdict.is_object()) << check.output;
  EXPECT_EQ(check.verdict["images"], 6);
  EXPECT_EQ(check.verdict["overviews"], nlohmann::json({"overview"})) << "scaled to fit, linked at full size";
  EXPECT_EQ(check.verdict["broken"], nlohmann::json::array()) << check.verdict;
  EXPECT_EQ(check.verdict["unchecked"], nlohmann::json::array()) << check.verdict;
  EXPECT_EQ(check.verdict["empty"], nlohmann::json({"blank"})) << check.verdict;
  EXPECT_EQ(check.verdict["unlabelled"], nlohmann::json({"axis x"})) << check.verdict;
  const std::string tiny = check.verdict["tiny"].dump();
  EXPECT_EQ(check.verdict["tiny"].size(), 4u) << tiny;
  EXPECT_NE(tiny.find("unlinked: "), std::string::npos) << "an overview without its full-size link is held to 8 px: " << tiny;
  EXPECT_NE(tiny.find("shrunk: \\\"legible at 12 px, not at 3\\\" 3.0 px"), std::string::npos) << tiny;
  EXPECT_NE(tiny.find("small print\\\" 6.0 px"), std::string::npos) << tiny;
  EXPECT_NE(tiny.find("folded small print\\\" 7.0 px"), std::string::npos) << "folded text is checked too: " << tiny;
  EXPECT_EQ(tiny.find("chart"), std::string::npos) << tiny;
}

TEST(ReportInBrowser, AFailedRunAndItsCachedRerunShowEveryArtifact) {
  if (!chromium_installed()) GTEST_SKIP() << "chromium is not installed (scripts/setup.sh installs it)";
  pipe_test::TempDir dir;
  pipeline::io::write_file_atomic(dir / "demo.yaml", kPipeline);
  const std::string plugins = "--plugin-path " + quoted(fs::path(PIPE_TEST_PLUGIN_DIR) / "artifacts") + " ";

  const auto first = run_pipe(plugins + "run demo.yaml --out first -j 1", dir.path());
  ASSERT_EQ(first.exit_code, 1) << first.output;
  EXPECT_NE(first.output.find("report: first/report.html"), std::string::npos) << first.output;
  const std::string page = pipeline::io::read_file(dir / "first" / "report.html");
  EXPECT_NE(page.find("<h2>The run failed</h2>"), std::string::npos);
  EXPECT_EQ(page.find("<script"), std::string::npos) << "no markup from a plugin reaches the page";
  EXPECT_NE(page.find("&lt;script&gt;alert(&#39;error&#39;)&lt;/script&gt; solver diverged at step 3 &amp; gave up"),
            std::string::npos);
  EXPECT_NE(page.find("5 stages: 3 ran, 0 cached, 1 failed, 1 skipped"), std::string::npos);
  for (const char* caption : {">heatmap.svg</a>", ">gradient.png</a>", ">rows.md</a>", ">first_column.csv</a>",
                              ">nested/shape.json</a>", ">a &lt;b&gt;&amp;&quot;odd&quot;&lt;/b&gt; name.svg</a>",
                              ">before_failing.svg</a>", ">pipeline.svg</a>"})
    EXPECT_NE(page.find(caption), std::string::npos) << caption;
  EXPECT_NE(page.find("<td class=\"r\">&lt;img src=x onerror=alert(1)&gt;</td>"), std::string::npos) << "a Markdown cell, escaped";
  EXPECT_NE(page.find("<td>&lt;i&gt;row 0&lt;/i&gt;</td>"), std::string::npos) << "a CSV cell, escaped";
  EXPECT_NE(page.find("run demo.yaml --out first -j 1"), std::string::npos) << "the command line";
  EXPECT_NE(page.find("<td>artifacts</td><td>0.3.0</td>"), std::string::npos) << "the plugin and its version";
  EXPECT_TRUE(fs::exists(dir / "first" / "artifacts" / "plot" / "heatmap.svg")) << "plots stay files beside the report";

  const fs::path shot = screenshot_dir() / "report_failed_run.png";
  const PageCheck check = check_in_browser(dir / "first" / "report.html", shot, dir.path());
  ASSERT_TRUE(check.verdict.is_object()) << check.output;
  EXPECT_EQ(check.verdict["title"], "report-demo — pipe run report");
  EXPECT_EQ(check.verdict["images"], 5) << "the graph, three plots of 'plot' and one of 'broken'";
  EXPECT_EQ(check.verdict["broken"], nlohmann::json::array()) << check.verdict;
  EXPECT_EQ(check.verdict["scripts"], 0);
  EXPECT_EQ(check.verdict["handlers"], nlohmann::json::array());
  EXPECT_EQ(check.verdict["embedded"], 0);
  EXPECT_TRUE(check.console.empty()) << ::testing::PrintToString(check.console);
  expect_screenshot(shot);
  std::printf("screenshot: %s\n", shot.string().c_str());

  // The rerun takes draw, scale and plot from the cache, artifacts included, and fails again.
  const auto second = run_pipe(plugins + "run demo.yaml --out second -j 1", dir.path());
  ASSERT_EQ(second.exit_code, 1) << second.output;
  EXPECT_NE(pipeline::io::read_file(dir / "second" / "report.html").find("5 stages: 0 ran, 3 cached, 1 failed, 1 skipped"),
            std::string::npos);
  const fs::path shot2 = screenshot_dir() / "report_cached_rerun.png";
  const PageCheck rerun = check_in_browser(dir / "second" / "report.html", shot2, dir.path());
  ASSERT_TRUE(rerun.verdict.is_object()) << rerun.output;
  EXPECT_EQ(rerun.verdict["images"], 5);
  EXPECT_EQ(rerun.verdict["broken"], nlohmann::json::array()) << rerun.verdict;
  EXPECT_TRUE(rerun.console.empty()) << ::testing::PrintToString(rerun.console);
  expect_screenshot(shot2);
}
