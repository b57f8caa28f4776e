// A page opened in headless Chromium (chromium.h), for the tests of the pages pipe writes (the
// run report): what an inspector found in it, the console messages, a screenshot. Skipping when
// Chromium is missing is the caller's (scripts/setup.sh installs it).
#pragma once

#include "chromium.h"
#include "test_env.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace pipe_test {

struct PageCheck {
  // What the inspector found: title, images, broken (alt of images that did not decode),
  // handlers (on* attributes), scripts, embedded (frames, objects, links, media), and the
  // legibility checks: empty (images of one colour), tiny (text drawn below 8 px, in the page or
  // inside an SVG image at the size it is shown), unlabelled (an SVG axis, class "axis", without
  // its label, class "axis-label" with the same data-axis) and unchecked (images whose pixels
  // could not be read), and overviews (figures wider than the page, scaled to fit, whose caption
  // links them at full size: their text is not held to 8 px). Every <details> is opened first,
  // so folded sections are checked too.
  nlohmann::json verdict;
  std::vector<std::string> console;  // console messages of the page, from both launches
  std::string output;                // everything Chromium printed, for failure messages
};

// Inspects `page` through the inspector, then screenshots the page itself at 1280 x 2000.
PageCheck check_in_browser(const std::filesystem::path& page, const std::filesystem::path& screenshot,
                           const std::filesystem::path& scratch);

// A screenshot is a PNG of the window's size with something on it: a blank 1280 x 2000 page
// compresses to a few kilobytes, a report to well over a hundred.
void expect_screenshot(const std::filesystem::path& png);

// The page is whole and legible: nothing broken, empty, tiny or unlabelled, no script, handler
// or console message.
void expect_legible(const PageCheck& check);

// A 1000 x 800 screenshot of a replay page (pipe/scene_page.h) opened at `#t=<time>` into `png`,
// expecting that size and a silent console; the PNG's bytes (empty when none was written).
std::string replay_screenshot(const std::filesystem::path& scratch, const std::filesystem::path& page, const std::string& time,
                              const std::filesystem::path& png);

// Where screenshots stay after a test, for a person to look at.
std::filesystem::path screenshot_dir();

}  // namespace pipe_test
