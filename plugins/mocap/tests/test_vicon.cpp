#include "vicon_csv.h"

#include <pipe/error.h>

#include <gtest/gtest.h>

#include <test_env.h>

#include <Eigen/Geometry>

#include <fstream>
#include <functional>

using namespace pipeline::mocap;

namespace {

constexpr double kPi = 3.14159265358979323846;

const char* kHeader =
    "Objects\n100\n,,wrist,,,,,,Bottle:lid,,,,,\nFrame,Sub Frame,RX,RY,RZ,TX,TY,TZ,RX,RY,RZ,TX,TY,TZ\n"
    ",,deg,deg,deg,mm,mm,mm,rad,rad,rad,mm,mm,mm\n";

std::filesystem::path write(const pipe_test::TempDir& dir, const std::string& body, const std::string& name = "t.vicon.csv") {
  const auto p = dir / name;
  std::ofstream(p) << kHeader << body;
  return p;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const pipeline::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(MocapVicon, ReadsHelicalRotationsAndMillimetres) {
  pipe_test::TempDir dir;
  const auto file = write(dir,
                          "1,0,0,0,90,1000,2000,3000,0,0,0,10,20,30\n"
                          "2,0,,,,,,,0,0,3.14159265358979,10,20,31\n"
                          "3,0,90,0,0,0,0,0,0,0,0,0,0,0\n");
  const pipeline::MocapRecording r = read_vicon_csv(file, {"wrist", "lid"});
  EXPECT_EQ(r.id, "t");
  ASSERT_EQ(r.time.size(), 3);
  EXPECT_NEAR(r.time(2) - r.time(0), 0.02, 1e-12);
  const pipeline::RigidBodyTrack& wrist = r.body("wrist");
  EXPECT_NEAR(wrist.position(0, 2), 3.0, 1e-12);
  EXPECT_EQ(wrist.valid, (std::vector<bool>{true, false, true}));
  // 90 degrees about z: w = cos 45, z = sin 45.
  EXPECT_NEAR(wrist.orientation(0, 0), std::cos(kPi / 4), 1e-12);
  EXPECT_NEAR(wrist.orientation(0, 3), std::sin(kPi / 4), 1e-12);
  const pipeline::RigidBodyTrack& lid = r.body("lid");  // "Bottle:lid" matched by its segment name
  EXPECT_NEAR(lid.position(1, 2), 0.031, 1e-12);
  EXPECT_NEAR(std::abs(lid.orientation(1, 3)), 1.0, 1e-9);  // pi about z in radians
}

TEST(MocapVicon, QuaternionColumnsAndStartTime) {
  pipe_test::TempDir dir;
  const auto p = dir / "q.vicon.csv";
  std::ofstream(p) << "Objects\n50\n,,lid,,,,,,\nFrame,Sub Frame,RX,RY,RZ,RW,TX,TY,TZ\n,,,,,,m,m,m\n"
                   << "7,0,0,0,0.7071067811865476,0.7071067811865476,0.1,0.2,0.3\n8,0,0,0,0,1,0.1,0.2,0.3\n";
  std::ofstream(dir / "q.vicon.json") << R"({"start_time": 12.5})";
  const pipeline::MocapRecording r = read_vicon_csv(p);
  EXPECT_DOUBLE_EQ(r.time(0), 12.5);
  EXPECT_DOUBLE_EQ(r.time(1), 12.52);
  EXPECT_NEAR(r.bodies[0].orientation(0, 3), 0.7071067811865476, 1e-12);
  EXPECT_DOUBLE_EQ(r.bodies[0].position(1, 1), 0.2);
}

TEST(MocapVicon, BadInputIsAnErrorNamingTheLineOrBody) {
  pipe_test::TempDir dir;
  const std::string ok = "1,0,0,0,0,0,0,0,0,0,0,0,0,0\n";
  struct Case {
    std::string rows;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {ok + "2,0,0,0,0,0,0\n", "t.vicon.csv:7: 7 cells"},
      {ok + "2,0,0,0,nan,0,0,0,0,0,0,0,0,0\n", "t.vicon.csv:7: column 5 (RZ of body 'wrist')"},
      {ok + "2,0,0,0,0,0,0,inf,0,0,0,0,0,0\n", "not a finite number"},
      {ok + "1,0,0,0,0,0,0,0,0,0,0,0,0,0\n", "t.vicon.csv:7: frame 1 does not follow"},
      {ok + "2,0,0,0,,0,0,0,0,0,0,0,0,0\n", "body 'wrist' has 1 empty cells"},
      {ok + "2,0,0,0,x,0,0,0,0,0,0,0,0,0\n", "holds 'x'"},
  };
  for (const Case& c : cases) {
    const auto file = write(dir, c.rows);
    const std::string msg = error_of([&] { read_vicon_csv(file); });
    EXPECT_NE(msg.find(c.expected), std::string::npos) << msg;
  }
  const auto file = write(dir, ok);
  const std::string unknown = error_of([&] { read_vicon_csv(file, {"wrist", "bottle"}); });
  EXPECT_NE(unknown.find("no rigid body 'bottle'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("t.vicon.csv"), std::string::npos) << unknown;
  std::ofstream(dir / "u.vicon.csv") << "Objects\n100\n,,wrist,,,,,\nFrame,Sub Frame,RX,RY,RZ,TX,TY,TZ\n,,grad,grad,grad,mm,mm,mm\n1,0,0,0,0,0,0,0\n";
  EXPECT_NE(error_of([&] { read_vicon_csv(dir / "u.vicon.csv"); }).find("'grad'"), std::string::npos);
  std::ofstream(dir / "e.vicon.csv") << "Objects\n100\n,,wrist,,,,,\nFrame,Sub Frame,RX,RY,RZ,TX,TY,TZ\n,,deg,deg,deg,mm,mm,mm\n1,0,10,0,0,0,0,0\n";
  std::ofstream(dir / "e2.vicon.csv") << "Objects\n100\n,,wrist,,,,,\nFrame,Sub Frame,EX,EY,EZ,TX,TY,TZ\n,,deg,deg,deg,mm,mm,mm\n";
  EXPECT_NE(error_of([&] { read_vicon_csv(dir / "e2.vicon.csv"); }).find("expected RX"), std::string::npos);
  std::ofstream(dir / "trunc.vicon.csv") << "Objects\n100\n";
  EXPECT_NE(error_of([&] { read_vicon_csv(dir / "trunc.vicon.csv"); }).find("trunc.vicon.csv"), std::string::npos);
}
