// Issue 23, item 3: pipelines/examples/viewer.yaml writes the replay page of a simulated
// demonstration and of a robot trial; the run report links both, and each, opened from disk in
// headless Chromium, renders another picture at another time with a silent console. Skips the
// browser part only when Chromium is not installed (scripts/setup.sh installs it).
#include <pipe/io.h>

#include <gtest/gtest.h>
#include <browser_check.h>
#include <test_env.h>

namespace fs = std::filesystem;

TEST(Viewer, ADemonstrationAndARobotTrialReplayFromDisk) {
  pipe_test::TempDir dir;
  const auto run = pipe_test::run_pipe("run " + (pipe_test::source_dir() / "pipelines" / "examples" / "viewer.yaml").string() +
                                       " --no-cache -q --out " + (dir / "run").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string report = pipeline::io::read_file(dir / "run" / "report.html");
  for (const char* page : {"artifacts/demo_viewer/viewer.html", "artifacts/trial_viewer/trial_viewer.html"}) {
    EXPECT_NE(report.find(std::string("href=\"") + page + "\""), std::string::npos) << "the report links " << page;
    ASSERT_TRUE(fs::exists(dir / "run" / page)) << page;
    // Nothing outside the inlined library (whose comments name its authors' sites) names an address.
    const std::string html = pipeline::io::read_file(dir / "run" / page);
    const size_t library = html.find("/* three.js r111"), end = html.find("/* pipe: library ends */");
    ASSERT_TRUE(library != std::string::npos && end != std::string::npos) << page;
    const std::string own = html.substr(0, library) + html.substr(end);
    for (const char* address : {"http:", "https:", "file:"}) EXPECT_EQ(own.find(address), std::string::npos) << page << ": " << address;
  }
  // The demonstration's page stays small: the library is most of it.
  EXPECT_LT(fs::file_size(dir / "run" / "artifacts/demo_viewer/viewer.html"), 3u << 20);

  if (!pipe_test::chromium_installed()) GTEST_SKIP() << "chromium is not installed (scripts/setup.sh installs it)";
  // Two times inside each replay: the hand reaching, then twisting; the arm approaching, then pulling.
  const std::vector<std::tuple<std::string, std::string, std::string>> pages = {
      {"artifacts/demo_viewer/viewer.html", "0.5", "6"}, {"artifacts/trial_viewer/trial_viewer.html", "3", "40"}};
  for (const auto& [page, early, late] : pages) {
    std::vector<std::string> shots;
    for (const std::string& time : {early, late})
      shots.push_back(pipe_test::replay_screenshot(dir.path(), dir / "run" / page, time,
                                                   dir / (fs::path(page).stem().string() + "-" + time + ".png")));
    EXPECT_TRUE(shots[0] != shots[1]) << page << " looks the same at " << early << " and " << late << " s";
  }
}
