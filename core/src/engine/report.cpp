#include "report.h"

#include "confined_path.h"
#include "matrix.h"
#include "report_graph.h"
#include "report_html.h"

#include <pipe/context.h>
#include <pipe/error.h>
#include <pipe/io.h>

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <set>
#include <variant>

namespace pipeline {
inline namespace v0 {

namespace fs = std::filesystem;

const char* report_status(StageStatus status) {
  switch (status) {
    case StageStatus::Ran: return "ran";
    case StageStatus::Cached: return "cached";
    case StageStatus::Failed: return "failed";
    case StageStatus::Cancelled: return "cancelled";
    case StageStatus::NotRun: break;
  }
  return "skipped";
}

namespace {

// Larger files stay on disk, linked from the page, so the page opens quickly.
constexpr uintmax_t kMaxInlineImage = 8u << 20;
constexpr uintmax_t kMaxMarkdown = 256u << 10;
constexpr uintmax_t kMaxCsv = 256u << 10;
constexpr size_t kMaxCsvRows = 200;

const char* kStyle = R"(
:root { --line: #dde1e6; --muted: #5b6570; --ran: #2e7d32; --cached: #3367c0; --failed: #c62828;
        --skipped: #8a8f96; --cancelled: #b8660b; }
body { margin: 0; background: #f6f7f9; color: #1d2329;
       font: 15px/1.5 system-ui, "Segoe UI", Roboto, "DejaVu Sans", sans-serif; }
main { max-width: 1120px; margin: 0 auto; padding: 24px 32px 64px; }
h1 { font-size: 26px; margin: 0 0 4px; }
h2 { font-size: 20px; margin: 36px 0 12px; padding-bottom: 4px; border-bottom: 1px solid var(--line); }
h3 { font-size: 17px; margin: 24px 0 8px; }
.stage h3 { margin: 0; display: inline; }
.stage summary { cursor: pointer; }
.stage summary .facts { margin-left: 8px; }
.stage[open] summary { margin-bottom: 8px; }
h4, h5, h6 { font-size: 15px; margin: 12px 0 4px; }
a { color: #1f5fbf; }
code, pre, figcaption { font-family: "DejaVu Sans Mono", Menlo, Consolas, monospace; font-size: 13px; }
pre { background: #f0f2f5; border: 1px solid var(--line); border-radius: 4px; padding: 10px; overflow: auto;
      white-space: pre-wrap; word-break: break-word; }
.facts { color: var(--muted); margin: 0; }
.tag { display: inline-block; padding: 0 8px; border-radius: 10px; color: #fff; font-size: 12px; font-weight: 600;
       vertical-align: middle; }
.ran { background: var(--ran); } .cached { background: var(--cached); } .failed { background: var(--failed); }
.skipped { background: var(--skipped); } .cancelled { background: var(--cancelled); }
.alert { margin: 16px 0; padding: 12px 16px; border: 2px solid var(--failed); border-radius: 6px; background: #fdecec; }
.alert h2 { margin: 0 0 8px; border: 0; color: var(--failed); }
.alert pre { background: #fff; }
nav ol { margin: 4px 0; padding-left: 22px; }
.stage { margin: 16px 0; padding: 14px 18px; background: #fff; border: 1px solid var(--line);
         border-left: 6px solid var(--ran); border-radius: 4px; }
.stage.s-cached { border-left-color: var(--cached); } .stage.s-failed { border-left-color: var(--failed); }
.stage.s-skipped { border-left-color: var(--skipped); } .stage.s-cancelled { border-left-color: var(--cancelled); }
dl { display: grid; grid-template-columns: max-content 1fr; gap: 2px 16px; margin: 8px 0; }
dt { color: var(--muted); } dd { margin: 0; }
figure { margin: 16px 0; }
figure img { display: block; box-sizing: border-box; max-width: none; background: #fff; border: 1px solid var(--line); }
.frame { overflow-x: auto; }
.overview img { max-width: 100%; height: auto; }
figcaption { color: var(--muted); margin-top: 4px; }
.scroll { overflow-x: auto; }
table { border-collapse: collapse; margin: 6px 0; font-size: 13px; background: #fff; }
th, td { border: 1px solid var(--line); padding: 3px 8px; vertical-align: top; }
th { background: #eef1f4; text-align: left; }
.r { text-align: right; font-variant-numeric: tabular-nums; } .c { text-align: center; } .l { text-align: left; }
.legend .tag { margin-right: 6px; }
footer { margin-top: 40px; color: var(--muted); font-size: 13px; }
)";

std::string tag(StageStatus status) {
  const char* s = report_status(status);
  return fmt::format("<span class=\"tag {}\">{}</span>", s, s);
}

// A fragment id for a stage: the id itself when it is plain, made unique otherwise.
std::string anchor(size_t index, const std::string& id) {
  std::string out = "stage-";
  bool plain = true;
  for (char c : id) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
    out += ok ? c : '_';
    plain &= ok;
  }
  return plain ? out : fmt::format("{}-{}", out, index);
}

std::string human_size(uintmax_t bytes) {
  if (bytes < 1024) return fmt::format("{} B", bytes);
  if (bytes < (1u << 20)) return fmt::format("{:.1f} KiB", bytes / 1024.0);
  return fmt::format("{:.1f} MiB", bytes / 1048576.0);
}

std::string lower_extension(const fs::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

const char* image_mime(const std::string& ext) {
  static const std::map<std::string, const char*> mimes = {{".svg", "image/svg+xml"}, {".png", "image/png"},
                                                           {".jpg", "image/jpeg"},    {".jpeg", "image/jpeg"},
                                                           {".gif", "image/gif"},     {".webp", "image/webp"}};
  const auto it = mimes.find(ext);
  return it == mimes.end() ? nullptr : it->second;
}

// An image as an <img> with a data: URI: an SVG inside <img> cannot run scripts or load
// anything, so plots from any plugin are inert on the page.
// The width (px) an image is drawn at by itself: an SVG's width attribute (px or pt), a PNG's
// header; 0 when unknown.
double natural_width(const std::string& mime, const std::string& bytes) {
  if (mime == std::string("image/png") && bytes.size() >= 24)
    return double(uint8_t(bytes[16])) * 16777216.0 + double(uint8_t(bytes[17])) * 65536.0 + double(uint8_t(bytes[18])) * 256.0 +
           double(uint8_t(bytes[19]));
  if (mime != std::string("image/svg+xml")) return 0;
  const size_t root = bytes.find("<svg");
  const size_t end = bytes.find('>', root);
  const size_t at = bytes.find(" width=\"", root);
  if (root == std::string::npos || at == std::string::npos || at > end) return 0;
  char* rest = nullptr;
  const double w = std::strtod(bytes.c_str() + at + 8, &rest);
  return rest && std::string_view(rest, 2) == "pt" ? w * 4 / 3 : w;
}

// Wider than a page holds, an image is shown scaled to fit as an overview, its caption linking
// it at full size (a grammar, a large pipeline graph); otherwise at its own size, never scaled,
// so its text stays as legible as its author made it.
constexpr double kPageWidth = 1000;
std::string image(const std::string& mime, const std::string& bytes, const std::string& alt, const std::string& caption) {
  const bool overview = natural_width(mime, bytes) > kPageWidth;
  return fmt::format("<figure{}><div class=\"frame\"><img src=\"{}\" alt=\"{}\"></div><figcaption>{}{}</figcaption></figure>\n",
                     overview ? " class=\"overview\"" : "", data_uri(mime, bytes), html_escape(alt),
                     overview ? "scaled to fit; full size: " : "", caption);
}

// What a stage left in its artifact directory, as HTML: the files under `results/` (the run's
// headline tables and figures, shown first on the page) and everything else (in the stage's
// folded section).
struct StageArtifacts {
  std::string result_tables, result_figures, details;
};

// Files in name order, as HTML: images, tables (Markdown and CSV), and a list of the other files
// (and of those too large to inline), linked relative to the page.
struct FilesHtml {
  std::string images, tables, others;
};
struct Listing {
  std::vector<fs::path> files, links;
};
FilesHtml files_html(const fs::path& dir, const std::string& stage_id, Listing listing);

// Only files that lie in the directory the engine made for the stage are read: a symbolic link
// (which could name any file on the machine) is listed, never followed.
StageArtifacts artifacts_html(const fs::path& run_dir, const std::string& stage_id) {
  fs::path dir;
  try {
    dir = confined_path(run_dir / "artifacts", stage_id);
  } catch (const Error&) {
    return {};
  }
  const auto is_result = [&](const fs::path& f) {
    const fs::path rel = f.lexically_relative(dir);
    return std::distance(rel.begin(), rel.end()) > 1 && *rel.begin() == Context::kResultsFolder;
  };
  Listing results, rest;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    std::error_code e;
    Listing& into = is_result(it->path()) ? results : rest;
    if (it->is_symlink(e)) into.links.push_back(it->path());
    else if (it->is_regular_file(e)) into.files.push_back(it->path());
  }
  const FilesHtml shown = files_html(dir, stage_id, results), details = files_html(dir, stage_id, rest);
  std::string figures = shown.images;
  if (!shown.others.empty()) figures += "<ul>\n" + shown.others + "</ul>\n";
  std::string rest_html = details.images + details.tables;
  if (!details.others.empty()) rest_html += "<p>Other files:</p>\n<ul>\n" + details.others + "</ul>\n";
  return {shown.tables, figures, rest_html};
}

FilesHtml files_html(const fs::path& dir, const std::string& stage_id, Listing listing) {
  std::sort(listing.files.begin(), listing.files.end());
  std::sort(listing.links.begin(), listing.links.end());
  const std::vector<fs::path>&files = listing.files, &links = listing.links;
  std::error_code ec;
  std::string images, tables, others;
  for (const fs::path& link : links) {
    const std::string name = link.lexically_relative(dir).generic_string();
    others += fmt::format("<li>{} <span class=\"facts\">(a symbolic link, not followed)</span></li>\n", html_escape(name));
  }
  for (const fs::path& file : files) {
    const std::string name = file.lexically_relative(dir).generic_string();
    const std::string href = "artifacts/" + url_path(stage_id) + "/" + url_path(name);
    const std::string caption = fmt::format("<a href=\"{}\">{}</a>", html_escape(href), html_escape(name));
    const std::string ext = lower_extension(file);
    const uintmax_t size = fs::file_size(file, ec);
    std::string note;
    try {
      if (const char* mime = image_mime(ext)) {
        if (size <= kMaxInlineImage) {
          images += image(mime, io::read_file(file), name, caption);
          continue;
        }
        note = "too large to show inline";
      } else if (ext == ".md" && size <= kMaxMarkdown) {
        tables += fmt::format("<figure><div class=\"scroll\">{}</div><figcaption>{}</figcaption></figure>\n",
                              markdown_to_html(io::read_file(file)), caption);
        continue;
      } else if (ext == ".csv" && size <= kMaxCsv) {
        const Table table = io::read_csv(file);
        if (table.rows() < kMaxCsvRows) {
          tables += fmt::format("<figure><div class=\"scroll\">{}</div><figcaption>{}</figcaption></figure>\n",
                                table_to_html(table), caption);
          continue;
        }
        note = fmt::format("{} rows", table.rows());
      }
    } catch (const std::exception& e) {
      note = std::string("not shown: ") + e.what();
    }
    others += fmt::format("<li>{} <span class=\"facts\">({}{}{})</span></li>\n", caption, human_size(size),
                          note.empty() ? "" : ", ", html_escape(note));
  }
  return {images, tables, others};
}

std::string summary_html(const Graph& graph, const RunReport& run, const nlohmann::json& record, const std::string& toc) {
  std::map<StageStatus, int> count;
  for (const auto& s : run.stages) ++count[s.status];
  const char* outcome = run.exit_code == 0 ? "ran" : run.exit_code == 130 ? "cancelled" : "failed";
  std::string out = fmt::format("<header>\n<h1>{} <span class=\"tag {}\">{}</span></h1>\n", html_escape(graph.name), outcome,
                                run.exit_code == 0 ? "succeeded" : outcome);
  out += fmt::format("<p class=\"facts\">{} · total {} · {} stages: {} ran, {} cached, {} failed, {} skipped{}</p>\n",
                     html_escape(record.value("started", "")), duration_text(run.seconds), run.stages.size(), count[StageStatus::Ran],
                     count[StageStatus::Cached], count[StageStatus::Failed], count[StageStatus::NotRun],
                     count[StageStatus::Cancelled] ? fmt::format(", {} cancelled", count[StageStatus::Cancelled]) : "");
  if (run.exit_code != 0) {
    out += "<div class=\"alert\" role=\"alert\">\n";
    out += run.exit_code == 130 ? "<h2>The run was cancelled</h2>\n" : "<h2>The run failed</h2>\n";
    for (size_t i = 0; i < run.stages.size(); ++i) {
      const StageReport& s = run.stages[i];
      if (s.status != StageStatus::Failed) continue;
      out += fmt::format("<p>Stage <a href=\"#{}\">{}</a> ({}) failed:</p>\n<pre>{}</pre>\n", anchor(i, s.id), html_escape(s.id),
                         html_escape(s.use), html_escape(s.error));
    }
    out += "<p>Stages that finished keep their outputs and artifacts; the ones after the failure did not start.</p>\n</div>\n";
  }
  return out + "</header>\n" + toc;
}

std::string toc_html(const RunReport& run, bool has_results) {
  std::string out = fmt::format("<nav>\n<h2>Contents</h2>\n<ol>\n{}<li><a href=\"#graph\">Pipeline graph</a></li>\n"
                                "<li><details class=\"toc\"><summary><a href=\"#stages\">Stages</a> ({})</summary>\n<ol>\n",
                                has_results ? "<li><a href=\"#results\">Results</a></li>\n" : "", run.stages.size());
  for (size_t i = 0; i < run.stages.size(); ++i)
    out += fmt::format("<li><a href=\"#{}\">{}</a> {}</li>\n", anchor(i, run.stages[i].id), html_escape(run.stages[i].id),
                       tag(run.stages[i].status));
  return out + "</ol>\n</details></li>\n<li><a href=\"#record\">Run record</a></li>\n</ol>\n</nav>\n";
}

// The stages that left an artifact directory (a real one, not a link): one listing for the
// whole page, not a look-up per stage, most of which leave none.
std::set<std::string> stages_with_artifacts(const fs::path& run_dir) {
  std::set<std::string> out;
  std::error_code ec;
  for (auto it = fs::directory_iterator(run_dir / "artifacts", ec); !ec && it != fs::directory_iterator(); it.increment(ec))
    if (std::error_code e; !it->is_symlink(e) && it->is_directory(e)) out.insert(it->path().filename().string());
  return out;
}

std::string graph_html(const std::string& svg, const std::string& error, size_t stages) {
  std::string out = "<section id=\"graph\">\n<h2>Pipeline graph</h2>\n";
  if (!error.empty()) return out + fmt::format("<p>The graph could not be drawn:</p>\n<pre>{}</pre>\n</section>\n", html_escape(error));
  if (svg.empty())
    return out + fmt::format("<p>{} stages are more than a drawing on this page shows legibly (it draws up to {}); the graph, "
                             "coloured by status, is in <a href=\"pipeline.dot\">pipeline.dot</a> (<code>dot -Tsvg pipeline.dot "
                             "-o pipeline.svg</code> draws it). The stages are listed below in the order of the graph.</p>\n</section>\n",
                             stages, kMaxDrawnStages);
  out += image("image/svg+xml", svg, "the pipeline graph", "<a href=\"pipeline.svg\">pipeline.svg</a>");
  out += "<p class=\"legend\">";
  for (StageStatus s : {StageStatus::Ran, StageStatus::Cached, StageStatus::Failed, StageStatus::NotRun}) out += tag(s);
  return out + "Arrows are labelled <code>output → input</code>.</p>\n</section>\n";
}

// A stage's section, folded unless it failed: the results above say what the run found, and a
// reader opens the stage whose details they want.
std::string stage_html(const Graph& graph, const RunReport& run, size_t i, const std::string& artifacts) {
  const Node& node = graph.nodes[i];
  const StageReport& s = run.stages[i];
  std::string out = fmt::format(
      "<details class=\"stage s-{}\" id=\"{}\"{}>\n<summary><h3>{} {}</h3> <span class=\"facts\"><code>{}</code> · {}{}</span>"
      "</summary>\n<dl>\n",
      report_status(s.status), anchor(i, s.id), s.status == StageStatus::Failed ? " open" : "", html_escape(s.id), tag(s.status),
      html_escape(s.use), duration_text(s.seconds),
      s.warnings.empty() ? "" : fmt::format(" · {} warning{}", s.warnings.size(), s.warnings.size() == 1 ? "" : "s"));
  out += fmt::format("<dt>type</dt><dd><code>{}</code> from plugin {} {}</dd>\n", html_escape(s.use), html_escape(node.type->plugin),
                     html_escape(node.type->version));
  out += fmt::format("<dt>time</dt><dd>{}</dd>\n", duration_text(s.seconds));
  if (!s.explanation.empty()) out += fmt::format("<dt>cache</dt><dd>{}</dd>\n", html_escape(s.explanation));
  out += "</dl>\n";
  if (s.status == StageStatus::Failed) out += fmt::format("<div class=\"alert\"><pre>{}</pre></div>\n", html_escape(s.error));
  if (!s.warnings.empty()) {
    out += "<p>Warnings:</p>\n<ul>\n";
    for (const auto& w : s.warnings) out += "<li>" + html_escape(w) + "</li>\n";
    out += "</ul>\n";
  }
  return out + artifacts + "</details>\n";
}

// "0.731 ± 0.0452 [0.692, 0.769]": a cell's mean, its standard deviation over the seeds and
// their range; "–" for the deviation of a single value, nothing where no seed had a number.
std::string spread_text(const Table& aggregate, const std::string& column, size_t row) {
  const double mean = aggregate.numbers(column + "_mean")[row], sd = aggregate.numbers(column + "_sd")[row];
  if (std::isnan(mean)) return "";
  const double low = aggregate.numbers(column + "_min")[row], high = aggregate.numbers(column + "_max")[row];
  return fmt::format("{:.4g} ± {} [{:.4g}, {:.4g}]", mean, std::isnan(sd) ? "–" : fmt::format("{:.3g}", sd), low, high);
}

// The tables aggregated over seeds: per set, one cell per numeric column with its mean, spread
// and range, and folded below it every seed's own table (its own intervals among its columns).
std::string seed_tables_html(const RunReport& run) {
  std::string out;
  for (const SeedTables& t : run.seed_tables) {
    const Table& a = t.aggregate;
    const size_t keys = a.names.size() - 4 * t.numeric.size();  // the text columns, the occurrence, "seeds"
    std::vector<std::string> seeds;
    for (uint64_t s : t.seeds) seeds.push_back(std::to_string(s));
    out += fmt::format("<h3>{} <span class=\"facts\">over {} seed{} ({})</span></h3>\n<div class=\"scroll\"><table>\n<thead><tr>",
                       html_escape(t.name), t.seeds.size(), t.seeds.size() == 1 ? "" : "s",
                       html_escape(fmt::format("{}", fmt::join(seeds, ", "))));
    for (size_t c = 0; c < keys; ++c) out += "<th>" + html_escape(a.names[c]) + "</th>";
    for (const auto& c : t.numeric) out += "<th>" + html_escape(c) + "</th>";
    out += "</tr></thead>\n<tbody>\n";
    for (size_t r = 0; r < a.rows(); ++r) {
      out += "<tr>";
      for (size_t c = 0; c < keys; ++c)
        out += std::holds_alternative<std::vector<double>>(a.columns[c])
                   ? fmt::format("<td class=\"r\">{}</td>", std::get<std::vector<double>>(a.columns[c])[r])
                   : "<td>" + html_escape(std::get<std::vector<std::string>>(a.columns[c])[r]) + "</td>";
      for (const auto& c : t.numeric) out += "<td class=\"r\">" + html_escape(spread_text(a, c, r)) + "</td>";
      out += "</tr>\n";
    }
    out += fmt::format("</tbody>\n</table></div>\n<p class=\"facts\">Each cell: mean ± standard deviation (n − 1) [min, max] over "
                       "the seeds that have the row (column <code>seeds</code>); <a href=\"seeds/{0}.csv\">seeds/{0}.csv</a>.</p>\n"
                       "<details><summary>Each seed's table</summary>\n<div class=\"scroll\">{1}</div>\n<p class=\"facts\">"
                       "<a href=\"seeds/{0}.per-seed.csv\">seeds/{0}.per-seed.csv</a></p></details>\n",
                       html_escape(url_path(t.name)), table_to_html(t.per_seed));
  }
  for (const std::string& e : run.seed_table_errors) out += fmt::format("<div class=\"alert\"><pre>{}</pre></div>\n", html_escape(e));
  return out.empty() ? "" : "<h3 id=\"seeds\">Across seeds</h3>\n" + out;
}

// The files stages wrote under their `results/` folder: the tables first (a paper's tables are
// its headline), then the figures, each in the graph's order under the stage that made it.
std::string results_html(const RunReport& run, const std::vector<StageArtifacts>& artifacts) {
  std::string out;
  for (auto part : {&StageArtifacts::result_tables, &StageArtifacts::result_figures})
    for (size_t i = 0; i < run.stages.size(); ++i)
      if (!(artifacts[i].*part).empty())
        out += fmt::format("<h3>{} <span class=\"facts\">from stage <a href=\"#{}\">{}</a></span></h3>\n{}",
                           html_escape(run.stages[i].id), anchor(i, run.stages[i].id), html_escape(run.stages[i].id),
                           artifacts[i].*part);
  out = seed_tables_html(run) + out;
  return out.empty() ? "" : "<section id=\"results\">\n<h2>Results</h2>\n" + out + "</section>\n";
}

std::string record_html(const nlohmann::json& record) {
  auto text = [](const nlohmann::json& j) {
    return html_escape(j.is_string() ? j.get<std::string>() : j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  };
  const nlohmann::json config = record.value("config", nlohmann::json::object());
  std::string out = "<section id=\"record\">\n<h2>Run record</h2>\n<dl>\n";
  out += fmt::format("<dt>command</dt><dd><code>{}</code></dd>\n", text(record.value("command", "")));
  out += fmt::format("<dt>started</dt><dd>{}</dd>\n", text(record.value("started", "")));
  out += fmt::format("<dt>pipe version</dt><dd>{}</dd>\n", text(record.value("pipe_version", "")));
  if (config.contains("seeds")) out += fmt::format("<dt>seeds</dt><dd>{} (a sweep: the stages of seed S are seedS/...)</dd>\n", text(config["seeds"]));
  else out += fmt::format("<dt>seed</dt><dd>{}</dd>\n", text(config.value("seed", nlohmann::json())));
  out += fmt::format("<dt>jobs</dt><dd>{}</dd>\n", text(record.value("jobs", nlohmann::json())));
  out += fmt::format("<dt>cache</dt><dd><code>{}</code></dd>\n", text(record.value("cache", "")));
  out += fmt::format("<dt>exit status</dt><dd>{}</dd>\n", text(record.value("exit_status", nlohmann::json())));
  for (const auto& file : config.value("files", nlohmann::json::array()))
    out += fmt::format("<dt>graph file</dt><dd><code>{}</code></dd>\n", text(file));
  const nlohmann::json matrices = config.value("matrices", nlohmann::json::object());
  for (const auto& [stage, m] : matrices.items()) {
    out += fmt::format("<dt>matrix</dt><dd><code>{}</code>: {}</dd>\n", text(m.value("summary", stage)),
                       text(elements_text(m.value("ids", std::vector<std::string>{}))));
  }
  out += "</dl>\n<h3>Stages</h3>\n<div class=\"scroll\"><table>\n<thead><tr><th>stage</th><th>type</th><th>status</th>"
         "<th class=\"r\">time (s)</th><th>cache hit</th><th>cache key</th></tr></thead>\n<tbody>\n";
  for (const auto& s : record.value("stages", nlohmann::json::array()))
    out += fmt::format("<tr><td>{}</td><td><code>{}</code></td><td>{}</td><td class=\"r\">{:.3f}</td><td>{}</td><td><code>{}</code></td></tr>\n",
                       text(s.value("id", "")), text(s.value("use", "")), text(s.value("status", "")), s.value("seconds", 0.0),
                       s.value("cached", false) ? "yes" : "no", text(s.value("key", "")));
  out += "</tbody>\n</table></div>\n<h3>Plugins</h3>\n<div class=\"scroll\"><table>\n<thead><tr><th>plugin</th><th>version</th>"
         "<th>file</th></tr></thead>\n<tbody>\n";
  for (const auto& p : record.value("plugins", nlohmann::json::array()))
    out += fmt::format("<tr><td>{}</td><td>{}</td><td><code>{}</code></td></tr>\n", text(p.value("name", "")),
                       text(p.value("version", "")), text(p.value("file", "")));
  out += "</tbody>\n</table></div>\n<h3>Configuration</h3>\n<p>Every parameter, defaults filled in, as in <a href=\"run.json\">run.json</a>.</p>\n";
  return out + "<pre>" + html_escape(config.dump(2, ' ', false, nlohmann::json::error_handler_t::replace)) + "</pre>\n</section>\n";
}

}  // namespace

fs::path write_report(const Graph& graph, const RunReport& run, const nlohmann::json& record) {
  std::string svg, graph_error;
  try {
    if (graph.nodes.size() <= kMaxDrawnStages) {
      svg = render_graph_svg(graph, run);
      io::write_file_atomic(run.run_dir / "pipeline.svg", svg);
    } else {
      io::write_file_atomic(run.run_dir / "pipeline.dot", graph_dot(graph, run));
    }
  } catch (const std::exception& e) {
    graph_error = e.what();
  }

  std::string page = fmt::format(R"(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="default-src 'none'; img-src data:; style-src 'unsafe-inline'">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{} — pipe run report</title>
<style>{}</style>
</head>
<body>
<main>
)",
                                 html_escape(graph.name), kStyle);
  const std::set<std::string> with_artifacts = stages_with_artifacts(run.run_dir);
  std::vector<StageArtifacts> artifacts(graph.nodes.size());
  for (size_t i = 0; i < graph.nodes.size(); ++i)
    // A sweep's stage seed7/x leaves artifacts/seed7/x: its first component is listed.
    if (with_artifacts.count(run.stages[i].id.substr(0, run.stages[i].id.find('/'))))
      artifacts[i] = artifacts_html(run.run_dir, run.stages[i].id);
  const std::string results = results_html(run, artifacts);
  page += summary_html(graph, run, record, toc_html(run, !results.empty()));
  page += results;
  page += graph_html(svg, graph_error, graph.nodes.size());
  page += "<section id=\"stages\">\n<h2>Stages</h2>\n<p class=\"facts\">In the order of the graph: every stage after the "
          "stages it reads from. Each opens to its details, warnings and figures.</p>\n";
  for (size_t i = 0; i < graph.nodes.size(); ++i) page += stage_html(graph, run, i, artifacts[i].details);
  page += "</section>\n" + record_html(record);
  page += fmt::format("<footer>Written by pipe {} beside <a href=\"run.json\">run.json</a>, <a href=\"log.txt\">log.txt</a> and "
                      "<a href=\"artifacts/\">artifacts/</a>. Everything on this page is inline; it needs no network.</footer>\n"
                      "</main>\n</body>\n</html>\n",
                      PIPE_VERSION);
  const fs::path file = run.run_dir / "report.html";
  io::write_file_atomic(file, page);
  return file;
}

}  // namespace v0
}  // namespace pipeline
