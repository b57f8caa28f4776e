// The replay page writer (pipe/scene_page.h): bad input is an Error naming the field, a missing
// library names its file and Debian package, and the page holds everything it needs: the library
// inlined with its licence, the scene subsampled to the frame rate cap, no network address.
#include "test_env.h"

#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/scene_page.h>

#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>

namespace fs = std::filesystem;
using namespace pipeline;
using ::testing::HasSubstr;

namespace {

// A cube sliding 10 cm along x in 4 s at 100 Hz, with one arrow and a value per vertex.
scene::Scene sliding_cube(int frames = 401) {
  scene::Scene s;
  s.title = "a sliding cube";
  s.time = Eigen::VectorXd::LinSpaced(frames, 0, 0.01 * (frames - 1));
  scene::Mesh m;
  m.name = "cube";
  const scene::Geometry g = scene::box(0.02, 0.02, 0.02);
  m.vertices = g.vertices;
  m.faces = g.faces;
  m.poses.resize(frames, 7);
  m.values.resize(frames, g.vertices.rows());
  scene::Arrows a;
  a.name = "push";
  a.origins.resize(frames, 3);
  a.vectors.resize(frames, 3);
  for (int f = 0; f < frames; ++f) {
    const double x = 0.1 * f / (frames - 1);
    m.poses.row(f) << x, 0, 0, 1, 0, 0, 0;
    m.values.row(f).setConstant(2.0 * f / (frames - 1));
    a.origins.row(f) << x - 0.01, 0, 0;
    a.vectors.row(f) << 1.23456, 0, 0;
  }
  s.meshes.push_back(m);
  s.arrows.push_back(a);
  s.segments = {{"push", 0, 2}, {"slide", 2, 4}};
  return s;
}

std::string write_error(const scene::Scene& s, const scene::Library& library = {}) {
  pipe_test::TempDir dir;
  try {
    scene::write_page(dir / "page.html", s, library);
  } catch (const Error& e) {
    EXPECT_FALSE(fs::exists(dir / "page.html")) << "no page from bad input";
    return e.what();
  }
  return "";
}

nlohmann::json page_data(const std::string& page) {
  const std::string open = "<script type=\"application/json\" id=\"scene\">";
  const size_t at = page.find(open);
  if (at == std::string::npos) return nullptr;
  const size_t begin = at + open.size();
  return nlohmann::json::parse(page.substr(begin, page.find("</script>", begin) - begin));
}

}  // namespace

TEST(ScenePage, BadInputNamesTheField) {
  scene::Scene s = sliding_cube();
  s.meshes[0].poses.conservativeResize(400, 7);
  EXPECT_THAT(write_error(s), HasSubstr("mesh 'cube' poses: 400 rows, the scene has 401 frames"));

  s = sliding_cube();
  s.meshes[0].poses(17, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(write_error(s), HasSubstr("mesh 'cube' poses: frame 17 column 2 is not finite"));

  s = sliding_cube();
  s.meshes[0].poses(3, 3) = 2;
  EXPECT_THAT(write_error(s), HasSubstr("mesh 'cube' poses: frame 3 has no unit quaternion"));

  s = sliding_cube();
  s.meshes[0].values.conservativeResize(401, 7);
  EXPECT_THAT(write_error(s), HasSubstr("mesh 'cube' values: 7 columns, expected 8"));

  s = sliding_cube();
  s.meshes[0].faces(5, 1) = 8;
  EXPECT_THAT(write_error(s), HasSubstr("mesh 'cube' faces: an index outside 0..7"));

  s = sliding_cube();
  s.arrows[0].vectors.conservativeResize(401, 6);
  EXPECT_THAT(write_error(s), HasSubstr("arrows 'push' vectors: 6 columns, expected 3"));

  s = sliding_cube();
  s.arrows[0].origins(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THAT(write_error(s), HasSubstr("arrows 'push' origins: frame 0 column 0 is not finite"));

  s = sliding_cube();
  s.time(10) = s.time(9);
  EXPECT_THAT(write_error(s), HasSubstr("scene 'time': frame 10 (0.09 s) does not come after frame 9"));

  s = sliding_cube();
  s.segments.push_back({"twist", 3, 3});
  EXPECT_THAT(write_error(s), HasSubstr("segment 'twist': begins at 3 s, ends at 3 s"));

  s = sliding_cube();
  s.focus = {"lid"};
  EXPECT_THAT(write_error(s), HasSubstr("scene 'focus': no mesh 'lid'"));

  s = sliding_cube();
  s.time.resize(0);
  EXPECT_THAT(write_error(s), HasSubstr("scene 'time': no frames"));
}

TEST(ScenePage, AMissingLibraryNamesItsFileAndPackage) {
  scene::Library library;
  library.three = "/nonexistent/three.min.js";
  const std::string message = write_error(sliding_cube(), library);
  EXPECT_THAT(message, HasSubstr("/nonexistent/three.min.js not found"));
  EXPECT_THAT(message, HasSubstr("libjs-three"));
}

TEST(ScenePage, ThePageIsSelfContainedAndSubsampled) {
  pipe_test::TempDir dir;
  scene::write_page(dir / "page.html", sliding_cube());
  const std::string page = io::read_file(dir / "page.html");
  const scene::Library library;
  ASSERT_TRUE(fs::exists(library.three)) << "scripts/setup.sh installs libjs-three";
  // The library, verbatim (it has no "</" or "*/" to defuse), and its licence.
  EXPECT_NE(page.find(io::read_file(library.three)), std::string::npos);
  EXPECT_NE(page.find(io::read_file(library.orbit_controls)), std::string::npos);
  EXPECT_NE(page.find("License: Expat"), std::string::npos);
  EXPECT_NE(page.find("default-src 'none'"), std::string::npos) << "a policy that blocks every load";
  // Outside the library and its licence the page names no address at all, and nothing on the
  // page is loaded from a src or href.
  const size_t licence = page.find("/* three.js r111"), library_end = page.find("/* pipe: library ends */");
  ASSERT_NE(licence, std::string::npos);
  ASSERT_NE(library_end, std::string::npos);
  const std::string own = page.substr(0, licence) + page.substr(library_end);
  for (const char* address : {"http:", "https:", "//cdn", "file:"}) EXPECT_EQ(own.find(address), std::string::npos) << address;
  for (const char* load : {" src=", " href=", "@import", "url("}) EXPECT_EQ(page.find(load), std::string::npos) << load;

  const nlohmann::json data = page_data(page);
  ASSERT_TRUE(data.is_object());
  // 4 s at 100 Hz kept at 30 frames a second at most: every 4th frame (0.04 s), and the last.
  ASSERT_EQ(data["time"].size(), 101u);
  EXPECT_DOUBLE_EQ(data["time"][1].get<double>(), 0.04);
  EXPECT_DOUBLE_EQ(data["time"].back().get<double>(), 4.0);
  const nlohmann::json& cube = data["meshes"][0];
  EXPECT_EQ(cube["poses"].size(), 7u * 101);
  EXPECT_DOUBLE_EQ(cube["poses"][7 * 50].get<double>(), 0.05) << "frame 200 of 400, 5 cm along";
  // Values in 64 levels of the scene's top (2 N here), one character each: the first frame is
  // zero (A), frame 200 half (1 N: level 32, g), the last the top (level 63, /).
  const std::string levels = cube["values"].get<std::string>();
  ASSERT_EQ(levels.size(), 8u * 101);
  EXPECT_EQ(levels.substr(0, 8), "AAAAAAAA");
  EXPECT_EQ(levels.substr(8 * 50, 8), "gggggggg");
  EXPECT_EQ(levels.substr(8 * 100, 8), "////////");
  EXPECT_DOUBLE_EQ(data["value"]["max"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(data["arrows"][0]["vectors"][0].get<double>(), 1.235) << "arrow vectors to 1e-3";
  EXPECT_EQ(data["segments"].size(), 2u);
  EXPECT_EQ(data["segments"][1]["label"], "slide");
}

TEST(ScenePage, AHiddenArrowKeepsNoOrigin) {
  scene::Scene s = sliding_cube(5);
  s.max_rate = 1000;  // every frame
  s.arrows[0].vectors.row(1).setZero();
  pipe_test::TempDir dir;
  scene::write_page(dir / "page.html", s);
  const nlohmann::json origins = page_data(io::read_file(dir / "page.html"))["arrows"][0]["origins"];
  ASSERT_EQ(origins.size(), 3u * 5);
  EXPECT_DOUBLE_EQ(origins[0].get<double>(), -0.01) << "a drawn arrow keeps its origin";
  EXPECT_EQ(origins[3], 0);
  EXPECT_DOUBLE_EQ(origins[6].get<double>(), 0.1 * 2 / 4 - 0.01);
}

TEST(ScenePage, TextCannotEndTheScriptThatHoldsIt) {
  scene::Scene s = sliding_cube(5);
  s.title = "</script><script>alert(1)</script>";
  s.segments = {{"</script>", 0, 0.04}};
  pipe_test::TempDir dir;
  scene::write_page(dir / "page.html", s);
  const std::string page = io::read_file(dir / "page.html");
  EXPECT_EQ(page.find("<script>alert(1)"), std::string::npos);
  EXPECT_EQ(page_data(page)["title"], s.title) << "the data reads back unchanged";
}

TEST(ScenePage, GeometryIsClosedAndOutward) {
  // Outward faces: the divergence theorem gives the enclosed volume a positive sign.
  auto volume = [](const scene::Geometry& g) {
    double v = 0;
    for (Eigen::Index f = 0; f < g.faces.rows(); ++f) {
      const Eigen::Vector3d a = g.vertices.row(g.faces(f, 0)), b = g.vertices.row(g.faces(f, 1)), c = g.vertices.row(g.faces(f, 2));
      v += a.dot(b.cross(c)) / 6;
    }
    return v;
  };
  EXPECT_NEAR(volume(scene::box(0.1, 0.2, 0.3)), 0.006, 1e-12);
  const double cylinder = volume(scene::cylinder(0.02, 0.01, 0.05, 64));
  EXPECT_NEAR(cylinder, M_PI * 0.02 * 0.02 * 0.04, 0.002 * M_PI * 0.02 * 0.02 * 0.04);
  EXPECT_GT(cylinder, 0);
  EXPECT_THROW(scene::cylinder(0.02, 0, 1, 2), Error);
}
