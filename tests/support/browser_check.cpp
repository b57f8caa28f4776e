#include "browser_check.h"

#include <pipe/io.h>

#include <gtest/gtest.h>

#include <cstdio>

namespace fs = std::filesystem;

namespace pipe_test {

namespace {

// A page that loads the page under test in a frame and, once it has loaded (images included),
// writes what it found into its own DOM for --dump-dom. It is not part of the page.
const char* kInspector = R"(<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>inspector</title></head><body>
<iframe id="page" src="PAGE_URL" width="1280" height="2000"></iframe>
<pre id="verdict">the page did not load</pre>
<script>
function fontSize(e) {
  for (; e && e.getAttribute; e = e.parentNode) {
    var s = e.getAttribute('font-size') || ((e.getAttribute('style') || '').match(/font-size:\s*([\d.]+)/) || [])[1];
    if (s) return parseFloat(s);
  }
  return 16;  // SVG's initial 'medium'
}
function oneColour(img) {
  var w = Math.min(img.naturalWidth, 600), h = Math.max(1, Math.round(img.naturalHeight * w / img.naturalWidth));
  var c = document.createElement('canvas');
  c.width = w; c.height = h;
  var g = c.getContext('2d');
  g.drawImage(img, 0, 0, w, h);
  var p = new Uint32Array(g.getImageData(0, 0, w, h).data.buffer);
  for (var i = 1; i < p.length; ++i) if (p[i] !== p[0]) return false;
  return true;
}
document.getElementById('page').addEventListener('load', function () {
  var doc = this.contentDocument, win = this.contentWindow;
  var broken = [], handlers = [], tiny = [], unlabelled = [], empty = [], unchecked = [], overviews = [];
  for (var d of doc.querySelectorAll('details')) d.open = true;
  for (var img of doc.images) if (!img.complete || img.naturalWidth === 0) broken.push(img.alt);
  for (var el of doc.querySelectorAll('*'))
    for (var a of el.attributes) if (/^on/i.test(a.name)) handlers.push(el.tagName + ' ' + a.name);
  for (var el of doc.body.querySelectorAll('*')) {
    var own = false;
    for (var n of el.childNodes) if (n.nodeType === 3 && n.textContent.trim()) own = true;
    if (!own || el.getClientRects().length === 0) continue;
    var px = parseFloat(win.getComputedStyle(el).fontSize);
    if (px < 8) tiny.push(el.tagName + ' "' + el.textContent.trim().slice(0, 40) + '" ' + px.toFixed(1) + ' px');
  }
  for (var img of doc.images) {
    if (!img.complete || img.naturalWidth === 0) continue;
    try { if (oneColour(img)) empty.push(img.alt); } catch (e) { unchecked.push(img.alt + ': ' + e.message); }
    var m = /^data:image\/svg\+xml;base64,(.*)$/.exec(img.getAttribute('src') || '');
    if (!m) continue;
    var bytes = atob(m[1]);
    var text = new TextDecoder().decode(Uint8Array.from(bytes, function (ch) { return ch.charCodeAt(0); }));
    var svg = new DOMParser().parseFromString(text, 'image/svg+xml').documentElement;
    if (svg.nodeName !== 'svg') { unchecked.push(img.alt + ': not an SVG document'); continue; }
    var box = (svg.getAttribute('viewBox') || '').trim().split(/[\s,]+/).map(Number);
    var width = box.length === 4 && box[2] > 0 ? box[2] : parseFloat(svg.getAttribute('width'));
    var scale = img.clientWidth / width;
    // An overview (a figure wider than the page, scaled to fit) is exempt when its caption links
    // the image at full size.
    var figure = img.closest('.overview');
    if (figure && figure.querySelector('figcaption a[href]')) { overviews.push(img.alt); scale = Infinity; }
    for (var t of svg.getElementsByTagName('text')) {
      var size = fontSize(t) * scale;
      if (t.textContent.trim() && size < 8) tiny.push(img.alt + ': "' + t.textContent.trim().slice(0, 40) + '" ' + size.toFixed(1) + ' px');
    }
    var labels = {};
    for (var l of svg.querySelectorAll('.axis-label')) if (l.textContent.trim()) labels[l.getAttribute('data-axis')] = true;
    for (var a of svg.querySelectorAll('.axis'))
      for (var name of (a.getAttribute('data-axis') || '').split(/\s+/)) if (name && !labels[name]) unlabelled.push(img.alt + ' ' + name);
  }
  var verdict = JSON.stringify({title: doc.title, images: doc.images.length, broken: broken, handlers: handlers,
      scripts: doc.querySelectorAll('script').length, embedded: doc.querySelectorAll('iframe,object,embed,link,video,audio').length,
      empty: empty, tiny: tiny, unlabelled: unlabelled, unchecked: unchecked, overviews: overviews});
  document.getElementById('verdict').textContent =
      'VERDICT ' + verdict.replace(/[<>&]/g, function (c) { return '\\u' + c.charCodeAt(0).toString(16).padStart(4, '0'); });
});
</script></body></html>
)";

}  // namespace

PageCheck check_in_browser(const fs::path& page, const fs::path& screenshot, const fs::path& scratch) {
  PageCheck check;
  std::string inspector = kInspector;
  inspector.replace(inspector.find("PAGE_URL"), 8, "file://" + fs::absolute(page).string());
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

void expect_screenshot(const fs::path& png) {
  ASSERT_TRUE(fs::exists(png)) << png;
  const std::string bytes = pipeline::io::read_file(png);
  EXPECT_EQ(png_size(bytes), std::make_pair(1280u, 2000u)) << png;
  EXPECT_GT(bytes.size(), 30000u) << png << " looks blank";
}

void expect_legible(const PageCheck& check) {
  ASSERT_TRUE(check.verdict.is_object()) << check.output;
  for (const char* list : {"broken", "handlers", "empty", "tiny", "unlabelled", "unchecked"})
    EXPECT_EQ(check.verdict[list], nlohmann::json::array()) << list << ": " << check.verdict[list];
  EXPECT_EQ(check.verdict["scripts"], 0);
  EXPECT_EQ(check.verdict["embedded"], 0);
  EXPECT_TRUE(check.console.empty()) << ::testing::PrintToString(check.console);
}

std::string replay_screenshot(const fs::path& scratch, const fs::path& page, const std::string& time, const fs::path& png) {
  const auto shot = chromium(scratch, {"--window-size=1000,800", "--virtual-time-budget=5000", "--screenshot=" + png.string(),
                                       "file://" + fs::absolute(page).string() + "#t=" + time});
  if (!fs::exists(png)) {
    ADD_FAILURE() << page << " at " << time << " s: no screenshot\n" << shot.output;
    return "";
  }
  const std::string bytes = pipeline::io::read_file(png);
  EXPECT_EQ(png_size(bytes), std::make_pair(1000u, 800u)) << png;
  const auto console = console_lines(shot.output);
  EXPECT_TRUE(console.empty()) << page << " at " << time << " s: " << ::testing::PrintToString(console);
  return bytes;
}

fs::path screenshot_dir() {
  const fs::path dir = fs::current_path() / "test-output";
  fs::create_directories(dir);
  return dir;
}

}  // namespace pipe_test
