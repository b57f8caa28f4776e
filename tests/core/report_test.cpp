// The run report's pieces: escaping, Markdown and CSV tables as HTML, and the page a run leaves
// behind — also, and above all, when the run failed.
#include "engine/report.h"
#include "engine/report_graph.h"
#include "engine/report_html.h"
#include "test_env.h"
#include "test_stages.h"

#include <pipe/io.h>
#include <pipe/process.h>

#include <fmt/format.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <regex>

using namespace pipeline;
namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Markup that runs code, which the page must never contain. Escaped text has no '<', '>' or
// '"', so every tag found here is one the page really has, and its quoted values are text.
void expect_no_active_markup(const std::string& page) {
  const std::string l = lower(page);
  EXPECT_FALSE(contains(l, "<script")) << "a <script> element reached the page";
  EXPECT_FALSE(contains(l, "<img src=x")) << "an artifact's markup reached the page";
  for (size_t open = l.find('<'); open != std::string::npos; open = l.find('<', open + 1)) {
    std::string names;  // the tag without its quoted values
    bool in_value = false;
    for (size_t i = open; i < l.size() && (in_value || l[i] != '>'); ++i) {
      if (l[i] == '"') in_value = !in_value;
      else if (!in_value) names += l[i];
    }
    EXPECT_FALSE(std::regex_search(names, std::regex("\\son[a-z]+\\s*="))) << "an event handler: " << names;
  }
}

}  // namespace

TEST(ReportHtml, EscapesEveryCharacterWithMeaningInHtml) {
  EXPECT_EQ(html_escape(R"(<a href="x" title='y'>&amp;</a>)"),
            "&lt;a href=&quot;x&quot; title=&#39;y&#39;&gt;&amp;amp;&lt;/a&gt;");
  EXPECT_EQ(html_escape("plain text, ünïcode"), "plain text, ünïcode");
}

TEST(ReportHtml, Base64FollowsRfc4648) {
  // The test vectors of RFC 4648, section 10.
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foob"), "Zm9vYg==");
  EXPECT_EQ(base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64(std::string("\xff\x00\xfe", 3)), "/wD+");
  EXPECT_EQ(data_uri("image/png", "foo"), "data:image/png;base64,Zm9v");
}

TEST(ReportHtml, UrlPathKeepsSlashesAndEncodesTheRest) {
  EXPECT_EQ(url_path("plots/loss_curve-2.svg"), "plots/loss_curve-2.svg");
  EXPECT_EQ(url_path("a <b>&\"c\".svg"), "a%20%3Cb%3E%26%22c%22.svg");
}

TEST(ReportHtml, DurationsReadNaturally) {
  EXPECT_EQ(duration_text(0.0123), "12 ms");
  EXPECT_EQ(duration_text(2.414), "2.41 s");
  EXPECT_EQ(duration_text(185.2), "3 min 05 s");
}

TEST(ReportMarkdown, PipeTableBecomesATableWithItsAlignment) {
  const std::string html = markdown_to_html("| | left | centre | right |\n|---|:--|:-:|--:|\n| a | 1 | 2 | 3 |\n|b|4|5|6|\n");
  EXPECT_EQ(html,
            "<table>\n<thead><tr><th></th><th class=\"l\">left</th><th class=\"c\">centre</th><th class=\"r\">right</th></tr>"
            "\n</thead>\n<tbody>\n"
            "<tr><td>a</td><td class=\"l\">1</td><td class=\"c\">2</td><td class=\"r\">3</td></tr>\n"
            "<tr><td>b</td><td class=\"l\">4</td><td class=\"c\">5</td><td class=\"r\">6</td></tr>\n"
            "</tbody>\n</table>\n");
}

TEST(ReportMarkdown, ShortAndLongRowsTakeTheHeadersWidthAndEscapedPipesStayInTheCell) {
  const std::string html = markdown_to_html("a | b\n--- | ---\nonly\n1 | 2 | 3\nx \\| y | z\n");
  EXPECT_TRUE(contains(html, "<tr><td>only</td><td></td></tr>")) << html;
  EXPECT_TRUE(contains(html, "<tr><td>1</td><td>2</td></tr>")) << html;
  EXPECT_TRUE(contains(html, "<tr><td>x | y</td><td>z</td></tr>")) << html;
}

TEST(ReportMarkdown, CellsHeadingsAndTextAreEscaped) {
  const std::string html = markdown_to_html(
      "# <script>alert(1)</script>\n\n| <b>h</b> |\n|---|\n| <img src=x onerror=alert(1)> |\n\nA <i>paragraph</i> & more.\n");
  expect_no_active_markup(html);
  EXPECT_TRUE(contains(html, "<h4>&lt;script&gt;alert(1)&lt;/script&gt;</h4>")) << html;
  EXPECT_TRUE(contains(html, "<th>&lt;b&gt;h&lt;/b&gt;</th>")) << html;
  EXPECT_TRUE(contains(html, "<td>&lt;img src=x onerror=alert(1)&gt;</td>")) << html;
  EXPECT_TRUE(contains(html, "<p>A &lt;i&gt;paragraph&lt;/i&gt; &amp; more.</p>")) << html;
}

TEST(ReportMarkdown, TextAroundTablesIsKeptAsHeadingsParagraphsAndLists) {
  const std::string html = markdown_to_html("### Method scripted\n\nfirst line\nsecond line\n\n- one\n- two\n\nno | table here\n");
  EXPECT_EQ(html,
            "<h6>Method scripted</h6>\n<p>first line\nsecond line</p>\n<ul>\n<li>one</li>\n<li>two</li>\n</ul>\n"
            "<p>no | table here</p>\n");
}

TEST(ReportTables, TableColumnsBecomeCellsNumbersRightAligned) {
  Table t;
  t.add("name", std::vector<std::string>{"<b>a</b>", "b"}).add("value", std::vector<double>{0.5, 1.0 / 3});
  EXPECT_EQ(table_to_html(t),
            "<table>\n<thead><tr><th>name</th><th class=\"r\">value</th></tr></thead>\n<tbody>\n"
            "<tr><td>&lt;b&gt;a&lt;/b&gt;</td><td class=\"r\">0.5</td></tr>\n"
            "<tr><td>b</td><td class=\"r\">0.333333</td></tr>\n</tbody>\n</table>\n");
}

TEST(Report, AFailedRunStillWritesTheReportWithTheError) {
  auto registry = pipe_test::make_test_registry();
  Graph g = pipe_test::graph_from_text(*registry, R"(pipeline: broken-run
stages:
  x: {use: test.source}
  bad: {use: test.fail, in: {in: x.out}}
  after: {use: test.count, in: {in: bad.out}}
)");
  pipe_test::TempDir dir;
  RunReport r = pipe_test::run_quietly(g, *registry, dir.path());
  ASSERT_EQ(r.exit_code, 1);
  ASSERT_EQ(r.report, r.run_dir / "report.html");
  const std::string page = io::read_file(r.report);
  EXPECT_TRUE(contains(page, "<h2>The run failed</h2>"));
  EXPECT_TRUE(contains(page, "Stage <a href=\"#stage-bad\">bad</a> (test.fail) failed:</p>\n<pre>recording.csv row 3: NaN in column Fz</pre>"))
      << page;
  EXPECT_TRUE(contains(page, "3 stages: 1 ran, 0 cached, 1 failed, 1 skipped"));
  EXPECT_TRUE(contains(page, "<details class=\"stage s-ran\" id=\"stage-x\">"));
  EXPECT_TRUE(contains(page, "<details class=\"stage s-failed\" id=\"stage-bad\" open>"));
  EXPECT_TRUE(contains(page, "<details class=\"stage s-skipped\" id=\"stage-after\">"));
  // The stages appear in the graph's order, and the run record and configuration follow.
  EXPECT_LT(page.find("id=\"stage-x\""), page.find("id=\"stage-bad\""));
  EXPECT_LT(page.find("id=\"stage-bad\""), page.find("id=\"stage-after\""));
  EXPECT_TRUE(contains(page, "<dt>pipe version</dt><dd>" PIPE_VERSION "</dd>"));
  EXPECT_TRUE(contains(page, "&quot;use&quot;: &quot;test.fail&quot;")) << "the configuration of run.json";
  expect_no_active_markup(page);

  // The graph beside it is the one inlined, and marks the failed stage.
  const std::string svg = io::read_file(r.run_dir / "pipeline.svg");
  EXPECT_TRUE(contains(svg, "<svg")) << svg;
  EXPECT_TRUE(contains(svg, "<title>bad</title>"));
  EXPECT_TRUE(contains(svg, "failed"));
  EXPECT_TRUE(contains(svg, "#c62828")) << "the failed stage's border";
  EXPECT_TRUE(contains(page, data_uri("image/svg+xml", svg)));
}

TEST(Report, CachedStagesAndTheirArtifactsAppearOnTheRerun) {
  auto registry = pipe_test::make_test_registry();
  Graph g = pipe_test::graph_from_text(*registry, "pipeline: twice\nstages:\n  x: {use: test.source}\n  y: {use: test.count, in: {in: x.out}}\n");
  pipe_test::TempDir dir;
  ASSERT_EQ(pipe_test::run_quietly(g, *registry, dir.path()).exit_code, 0);
  RunReport second = pipe_test::run_quietly(g, *registry, dir.path());
  ASSERT_EQ(second.exit_code, 0);
  const std::string page = io::read_file(second.report);
  EXPECT_TRUE(contains(page, "2 stages: 0 ran, 2 cached, 0 failed, 0 skipped")) << page;
  EXPECT_TRUE(contains(page, "<details class=\"stage s-cached\" id=\"stage-x\">"));
  EXPECT_TRUE(contains(page, "<td>x</td><td><code>test.source</code></td><td>cached</td>"));
  EXPECT_TRUE(contains(io::read_file(second.run_dir / "pipeline.svg"), "cached"));
}

// Issue 24, item 7: laying out a graph of a thousand stages was most of a run's time, for a
// drawing no one could read on the page.
TEST(Report, AGraphTooLargeToDrawIsSavedAsDotAndThePageSaysSo) {
  auto registry = pipe_test::make_test_registry();
  std::string yaml = "pipeline: large\nstages:\n  c0: {use: test.source, with: {n: 1}}\n";
  for (size_t i = 1; i <= kMaxDrawnStages; ++i)
    yaml += fmt::format("  c{}: {{use: test.count, in: {{in: c{}.out}}}}\n", i, i - 1);
  const Graph g = pipe_test::graph_from_text(*registry, yaml);
  pipe_test::TempDir dir;
  const RunReport r = pipe_test::run_quietly(g, *registry, dir.path());
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_FALSE(fs::exists(r.run_dir / "pipeline.svg"));
  const std::string page = io::read_file(r.report);
  EXPECT_TRUE(contains(page, fmt::format("{} stages are more than a drawing on this page shows legibly", kMaxDrawnStages + 1))) << page;
  EXPECT_TRUE(contains(page, "<a href=\"pipeline.dot\">pipeline.dot</a>"));
  EXPECT_TRUE(contains(page, "id=\"stage-c100\"")) << "every stage is still on the page";
  // The DOT is the drawing that was not made: Graphviz reads it, with every stage and arrow.
  const std::string dot = io::read_file(r.run_dir / "pipeline.dot");
  EXPECT_TRUE(contains(dot, "c100 [shape=box")) << dot.substr(0, 400);
  EXPECT_TRUE(contains(dot, "label=\"c1\\ntest.count\\nran · ")) << dot.substr(0, 400);
  if (!find_program("dot").empty()) {
    const ProcessResult drawn = run_process({"dot", "-Tsvg", "pipeline.dot"}, r.run_dir, std::chrono::seconds(120));
    ASSERT_TRUE(drawn.succeeded()) << drawn.output.substr(0, 400);
    size_t boxes = 0;
    for (size_t at = drawn.output.find("class=\"node\""); at != std::string::npos; at = drawn.output.find("class=\"node\"", at + 1)) ++boxes;
    EXPECT_EQ(boxes, kMaxDrawnStages + 1);
    EXPECT_TRUE(contains(drawn.output, "out → in"));
  }
  // One stage fewer is drawn, as before.
  yaml.resize(yaml.rfind("  c100:"));
  const RunReport drawn = pipe_test::run_quietly(pipe_test::graph_from_text(*registry, yaml), *registry, dir.path());
  EXPECT_TRUE(fs::exists(drawn.run_dir / "pipeline.svg"));
  EXPECT_FALSE(fs::exists(drawn.run_dir / "pipeline.dot"));
}

TEST(Report, ArtifactsAreInlinedOrListedAndTheirNamesCannotInjectMarkup) {
  auto registry = pipe_test::make_test_registry();
  // A graph file cannot name a stage so (stage ids are identifiers); a graph built in code can,
  // and the page must stay inert all the same.
  Graph g = pipe_test::graph_from_text(*registry, "pipeline: art\nstages:\n  x: {use: test.source}\n");
  g.nodes[0].id = "x<b>";
  pipe_test::TempDir dir;
  RunReport r = pipe_test::run_quietly(g, *registry, dir.path());
  ASSERT_EQ(r.exit_code, 0);
  // Artifacts as a plugin would leave them, written after the run so each kind is certain.
  const fs::path art = r.run_dir / "artifacts" / "x<b>";
  const std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"4\" height=\"4\"><script>alert(1)</script></svg>";
  io::write_file_atomic(art / "<img src=x onerror=alert(1)>.svg", svg);
  io::write_file_atomic(art / "summary.md", "| k | v |\n|---|--:|\n| <script>x</script> | 2 |\n");
  Table small;
  small.add("step", std::vector<double>{1, 2}).add("note", std::vector<std::string>{"<i>ok</i>", "fine"});
  io::write_csv(art / "small.csv", small);
  Table big;
  big.add("step", std::vector<double>(500, 1.0));
  io::write_csv(art / "long.csv", big);
  io::write_file_atomic(art / "sub" / "notes.txt", "text");
  write_report(g, r, io::read_json(r.run_dir / "run.json"));

  const std::string page = io::read_file(r.run_dir / "report.html");
  expect_no_active_markup(page);
  EXPECT_TRUE(contains(page, "<h3>x&lt;b&gt; ")) << "the stage id is escaped";
  EXPECT_TRUE(contains(page, "id=\"stage-x_b_-0\"")) << "and its fragment id is made plain";
  EXPECT_TRUE(contains(io::read_file(r.run_dir / "pipeline.svg"), ">x&lt;b&gt;</text>")) << "and escaped in the graph";
  // The SVG is inline as inert base64 data, captioned with its escaped name and a link to the file.
  EXPECT_TRUE(contains(page, "<img src=\"" + data_uri("image/svg+xml", svg) + "\" alt=\"&lt;img src=x onerror=alert(1)&gt;.svg\">"));
  EXPECT_TRUE(contains(page, "<a href=\"artifacts/x%3Cb%3E/%3Cimg%20src%3Dx%20onerror%3Dalert%281%29%3E.svg\">"
                             "&lt;img src=x onerror=alert(1)&gt;.svg</a>"))
      << page;
  EXPECT_TRUE(contains(page, "<td>&lt;script&gt;x&lt;/script&gt;</td><td class=\"r\">2</td>"));
  EXPECT_TRUE(contains(page, "<td>&lt;i&gt;ok&lt;/i&gt;</td>"));
  EXPECT_TRUE(contains(page, ">long.csv</a> <span class=\"facts\">(")) << "a long CSV is listed, not shown";
  EXPECT_TRUE(contains(page, ", 500 rows)"));
  EXPECT_TRUE(contains(page, ">sub/notes.txt</a>"));
  EXPECT_LT(page.find("alt=\"&lt;img"), page.find("summary.md</a>")) << "images come before tables";
}

// What a reader comes for first: files under a stage's results/ folder head the page, each
// under its stage's name, and every stage's own section is folded, except a failed one.
TEST(Report, ResultsComeFirstAndStageDetailsAreFolded) {
  auto registry = pipe_test::make_test_registry();
  Graph g = pipe_test::graph_from_text(*registry, "pipeline: results\nstages:\n  table: {use: test.source}\n  other: {use: test.source}\n");
  pipe_test::TempDir dir;
  RunReport r = pipe_test::run_quietly(g, *registry, dir.path());
  ASSERT_EQ(r.exit_code, 0);
  const fs::path art = r.run_dir / "artifacts" / "table";
  io::write_file_atomic(art / "results" / "figure.svg", "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"4\" height=\"4\"/>");
  io::write_file_atomic(r.run_dir / "artifacts" / "other" / "results" / "more.md", "| a |\n|---|\n| 1 |\n");
  io::write_file_atomic(art / "results" / "table1.md", "| | Bottle 1 |\n|---|---|\n| M | 69.2% |\n");
  io::write_file_atomic(art / "details.md", "| step | loss |\n|---|---|\n| 1 | 0.5 |\n");
  io::write_file_atomic(art / "resultsish" / "not_a_result.md", "| a |\n|---|\n| 1 |\n");
  write_report(g, r, io::read_json(r.run_dir / "run.json"));

  const std::string page = io::read_file(r.run_dir / "report.html");
  const size_t results = page.find("<section id=\"results\">"), graph = page.find("<section id=\"graph\">"),
               stages = page.find("<section id=\"stages\">");
  ASSERT_NE(results, std::string::npos) << page;
  EXPECT_LT(results, graph) << "results before the graph";
  EXPECT_TRUE(contains(page, "<li><a href=\"#results\">Results</a></li>")) << "and in the contents";
  const size_t headline = page.find("results/table1.md</a>");
  ASSERT_NE(headline, std::string::npos);
  EXPECT_LT(headline, graph) << "the result is shown in Results";
  EXPECT_EQ(page.find("results/table1.md</a>", headline + 1), std::string::npos) << "and only there";
  // The tables of every stage come before the figures, whatever the stages' order: the second
  // stage's table before the first stage's figure.
  const size_t figure = page.find("results/figure.svg</a>"), more = page.find("results/more.md</a>");
  ASSERT_NE(figure, std::string::npos);
  ASSERT_NE(more, std::string::npos);
  EXPECT_LT(headline, more);
  EXPECT_LT(more, figure);
  EXPECT_LT(figure, graph);
  EXPECT_GT(page.find(">details.md</a>"), stages) << "other files stay with their stage";
  EXPECT_GT(page.find(">resultsish/not_a_result.md</a>"), stages) << "only the folder named results is";
  EXPECT_TRUE(contains(page, "<details class=\"stage s-ran\" id=\"stage-table\">")) << "folded";
  EXPECT_TRUE(contains(page, "<details class=\"stage s-ran\" id=\"stage-other\">"));
}

TEST(Report, AFailedStagesSectionIsOpen) {
  auto registry = pipe_test::make_test_registry();
  Graph g = pipe_test::graph_from_text(*registry, "pipeline: fails\nstages:\n  bad: {use: test.fail}\n");
  pipe_test::TempDir dir;
  RunReport r = pipe_test::run_quietly(g, *registry, dir.path());
  ASSERT_NE(r.exit_code, 0);
  const std::string page = io::read_file(r.run_dir / "report.html");
  EXPECT_TRUE(contains(page, "<details class=\"stage s-failed\" id=\"stage-bad\" open>")) << page;
  EXPECT_EQ(page.find("<section id=\"results\">"), std::string::npos) << "no results, no empty section";
}
