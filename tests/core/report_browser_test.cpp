// The report of a real `pipe run`, opened in headless Chromium: every image on the page decodes,
// the console stays silent (the page's Content-Security-Policy turns any script or outside load
// into a console message), no script element or event handler reached the DOM, and a screenshot
// shows the page. Skips only when Chromium is not installed (scripts/setup.sh installs it).
#include "chromium.h"
#include "test_env.h"

#include <pipe/io.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;
using pipe_test::chromium;
using pipe_test::chromium_installed;
using pipe_test::console_lines;
using pipe_test::run_pipe;

namespace {

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
std::string quoted(const fs::path& p) { return quoted(p.string()); }

// A page that loads the report in a frame and, once it has loaded (images included), writes
// what it found into its own DOM for --dump-dom. It is not part of the report.
const char* kInspector = R"(<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>inspector</title></head><body>
<iframe id="page" src="REPORT_URL" width="1280" height="2000"></iframe>
<pre id="verdict">the report did not load</pre>
<script>
document.getElementById('page').addEventListener('load', function () {
  var doc = this.contentDocument, broken = [], handlers = [];
  for (var img of doc.images) if (!img.complete || img.naturalWidth === 0) broken.push(img.alt);
  for (var el of doc.querySelectorAll('*'))
    for (var a of el.attributes) if (/^on/i.test(a.name)) handlers.push(el.tagName + ' ' + a.name);
  var verdict = JSON.stringify({title: doc.title, images: doc.images.length, broken: broken, handlers: handlers,
      scripts: doc.querySelectorAll('script').length, embedded: doc.querySelectorAll('iframe,object,embed,link,video,audio').length});
  document.getElementById('verdict').textContent =
      'VERDICT ' + verdict.replace(/[<>&]/g, function (c) { return '\\u' + c.charCodeAt(0).toString(16).padStart(4, '0'); });
});
</script></body></html>
)";

struct PageCheck {
  nlohmann::json verdict;            // what the inspector found
  std::vector<std::string> console;  // console messages of the report, from both launches
  std::string output;                // everything Chromium printed, for failure messages
};

// Inspects `page` through the inspector, then screenshots the page itself at 1280 x 2000.
PageCheck check_in_browser(const fs::path& page, const fs::path& screenshot, const fs::path& scratch) {
  PageCheck check;
  std::string inspector = kInspector;
  inspector.replace(inspector.find("REPORT_URL"), 10, "file://" + fs::absolute(page).string());
  pipeline::io::write_file_atomic(scratch / "inspector.html", inspector);
  const auto dom = chromium(scratch, {"--allow-file-access-from-files", "--virtual-time-budget=10000", "--dump-dom",
                                      "file://" + (scratch / "inspector.html").string()});
  const auto shot = chromium(scratch, {"--window-size=1280,2000", "--screenshot=" + screenshot.string(),
                                       "file://" + fs::absolute(page).string()});
  check.output = "inspector (exit " + std::to_string(dom.exit_code) + "):\n" + dom.output + "\nscreenshot (exit " +
                 std::to_string(shot.exit_code) + "):\n" + shot.output;
  for (const auto* run : {&dom, &shot})
    for (auto& line : console_lines(run->output)) check.console.push_back(line);
  const size_t at = dom.output.find("VERDICT ");
  if (at != std::string::npos) {
    const size_t end = dom.output.find("</pre>", at);
    check.verdict = nlohmann::json::parse(dom.output.substr(at + 8, end - at - 8), nullptr, false);
  }
  return check;
}

// A screenshot is a PNG of the window's size with something on it: a blank 1280 x 2000 page
// compresses to a few kilobytes, the report to well over a hundred.
void expect_screenshot(const fs::path& png) {
  ASSERT_TRUE(fs::exists(png)) << png;
  const std::string bytes = pipeline::io::read_file(png);
  ASSERT_GT(bytes.size(), 24u);
  EXPECT_EQ(pipe_test::png_size(bytes), std::make_pair(1280u, 2000u));
  EXPECT_GT(bytes.size(), 30000u) << png << " looks blank";
}

// Where screenshots stay after the test, for a person to look at.
fs::path screenshot_dir() {
  const fs::path dir = fs::current_path() / "test-output";
  fs::create_directories(dir);
  return dir;
}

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
