// A replay page (pipe/scene_page.h) opened from disk in headless Chromium: it renders the scene
// at the time its address asks for (#t=...), paused, plays from the start without one, a
// screenshot at another time differs, and the console stays silent (the page's policy turns any
// outside load into a console message).
// Skips only when Chromium is not installed (scripts/setup.sh installs it).
#include "browser_check.h"
#include "test_env.h"

#include <pipe/io.h>
#include <pipe/scene_page.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace fs = std::filesystem;
using namespace pipeline;

namespace {

// A lid turning and rising over a fixed bottle in 3 s, coloured by a value that grows, pushed
// by an arrow that grows, with two segments.
scene::Scene turning_lid() {
  const int frames = 91;
  scene::Scene s;
  s.title = "a turning lid";
  s.notes = {"synthetic scene of the replay page's browser test"};
  s.time = Eigen::VectorXd::LinSpaced(frames, 0, 3);
  const scene::Geometry bottle = scene::cylinder(0.03, -0.1, 0), lid = scene::cylinder(0.032, 0, 0.02), mark = scene::box(0.03, 0.006, 0.004);
  scene::Mesh b{"bottle", bottle.vertices, bottle.faces, "#8fb3d9", 0.8, scene::pose_row(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity()), {}};
  scene::Mesh l{"lid", lid.vertices, lid.faces, "#cccccc", 1, Eigen::MatrixXd(frames, 7), Eigen::MatrixXd(frames, lid.vertices.rows())};
  scene::Mesh m{"mark", mark.vertices, mark.faces, "#d62728", 1, Eigen::MatrixXd(frames, 7), {}};
  scene::Arrows a{"push", "#ff7f0e", Eigen::MatrixXd(frames, 3), Eigen::MatrixXd(frames, 3)};
  for (int f = 0; f < frames; ++f) {
    const double u = f / double(frames - 1);
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(2.5 * u, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    l.poses.row(f) = scene::pose_row(Eigen::Vector3d(0, 0, 0.03 * u), turn);
    m.poses.row(f) = scene::pose_row(Eigen::Vector3d(0, 0, 0.03 * u + 0.022) + turn * Eigen::Vector3d(0.015, 0, 0), turn);
    for (Eigen::Index v = 0; v < lid.vertices.rows(); ++v) l.values(f, v) = 10 * u * (1 + lid.vertices(v, 0) / 0.032);
    a.origins.row(f) << 0, 0, 0.1 + 0.03 * u;
    a.vectors.row(f) << 0, 0, -2 - 8 * u;
  }
  s.meshes = {b, l, m};
  s.arrows = {a};
  s.segments = {{"push", 0, 1.2}, {"twist", 1.2, 3}};
  s.value_label = "force on the lid";
  return s;
}

}  // namespace

TEST(ScenePageInBrowser, ReplaysTheSceneAtTheTimeItsAddressAsks) {
  if (!pipe_test::chromium_installed()) GTEST_SKIP() << "chromium is not installed (scripts/setup.sh installs it)";
  pipe_test::TempDir dir;
  const fs::path page = dir / "replay.html";
  scene::write_page(page, turning_lid());
  const std::string url = "file://" + fs::absolute(page).string();

  // The page at 2.5 s: frame 75 of 0..90 (30 frames a second), read back from its DOM.
  const auto dom = pipe_test::chromium(dir.path(), {"--virtual-time-budget=5000", "--dump-dom", url + "#t=2.5"});
  EXPECT_NE(dom.output.find("data-frame=\"75\""), std::string::npos) << dom.output.substr(0, 4000);
  EXPECT_NE(dom.output.find("data-ready=\"yes\""), std::string::npos);
  EXPECT_NE(dom.output.find("2.50 / 3.00 s  twist"), std::string::npos) << "the clock and the segment under the cursor";
  EXPECT_NE(dom.output.find("class=\"seg\""), std::string::npos) << "segments on the timeline";
  EXPECT_NE(dom.output.find("Arrows: 1 cm = 2.00 N"), std::string::npos) << "the arrow scale (0.005 m per N)";
  EXPECT_NE(dom.output.find(">Play</button>"), std::string::npos) << "a time in the address pauses the replay";

  // Without a time the page plays from the start: the clock has moved on when the page is read,
  // and the button offers to pause unless the replay already ran to its end.
  const auto playing = pipe_test::chromium(dir.path(), {"--virtual-time-budget=2000", "--dump-dom", url});
  const size_t at = playing.output.find("data-frame=\"");
  ASSERT_NE(at, std::string::npos) << playing.output.substr(0, 4000);
  const int frame = std::stoi(playing.output.substr(at + 12));
  EXPECT_GT(frame, 0) << "the replay did not play";
  if (frame < 90) {
    EXPECT_NE(playing.output.find(">Pause</button>"), std::string::npos) << "playing, yet the button offers to play";
  }
  EXPECT_TRUE(pipe_test::console_lines(playing.output).empty());

  std::vector<std::string> shots;
  for (const char* time : {"0", "2.5"}) {
    const fs::path png = dir / (std::string("t") + time + ".png");
    shots.push_back(pipe_test::replay_screenshot(dir.path(), page, time, png));
    EXPECT_GT(shots.back().size(), 15000u) << png << " looks blank";
  }
  EXPECT_TRUE(shots[0] != shots[1]) << "the scene at 0 s and at 2.5 s look the same";
  EXPECT_TRUE(pipe_test::console_lines(dom.output).empty()) << ::testing::PrintToString(pipe_test::console_lines(dom.output));
}
