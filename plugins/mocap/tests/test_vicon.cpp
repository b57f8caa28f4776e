#include "vicon_csv.h"
#include "error_of.h"

#include <pipe/error.h>

#include <gtest/gtest.h>

#include <test_env.h>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include <fstream>

using namespace pipeline::mocap;
using mocap_test::error_of;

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

TEST(MocapVicon, QuaternionColumnsOnTheViconClock) {
  pipe_test::TempDir dir;
  const auto p = dir / "q.vicon.csv";
  std::ofstream(p) << "Objects\n50\n,,lid,,,,,,\nFrame,Sub Frame,RX,RY,RZ,RW,TX,TY,TZ\n,,,,,,m,m,m\n"
                   << "7,0,0,0,0.7071067811865476,0.7071067811865476,0.1,0.2,0.3\n8,0,0,0,0,1,0.1,0.2,0.3\n";
  // A side file is not a Vicon export: the clock is the file's own, frame 1 at 0 s.
  std::ofstream(dir / "q.vicon.json") << R"({"start_time": 12.5})";
  const pipeline::MocapRecording r = read_vicon_csv(p);
  EXPECT_DOUBLE_EQ(r.time(0), 0.12);
  EXPECT_DOUBLE_EQ(r.time(1), 0.14);
  EXPECT_NEAR(r.bodies[0].orientation(0, 3), 0.7071067811865476, 1e-12);
  EXPECT_DOUBLE_EQ(r.bodies[0].position(1, 1), 0.2);
}

// A Nexus 2 export as Nexus writes it: CRLF, every line padded with commas to the widest
// section, Devices first (1000 Hz, ten sub frames a frame), then Model Outputs, Segments (one
// block per subject:segment), Joints and Trajectories (markers), blank lines between sections,
// empty cells where a segment or marker was not reconstructed.
const char* kNexus =
    "Devices,,,,,,,,,,,,,,\r\n1000,,,,,,,,,,,,,,\r\n,,Imported Delsys EMG - Voltage,,,,,,,,,,,,\r\n"
    "Frame,Sub Frame,EMG1,EMG2,,,,,,,,,,,\r\n,,V,V,,,,,,,,,,,\r\n"
    "41,0,0.1,0.2,,,,,,,,,,,\r\n41,1,0.1,0.2,,,,,,,,,,,\r\n41,2,0.1,0.2,,,,,,,,,,,\r\n,,,,,,,,,,,,,,\r\n"
    "Model Outputs,,,,,,,,,,,,,,\r\n120,,,,,,,,,,,,,,\r\n,,Hand:RWristAngles,,,,,,,,,,,,\r\n"
    "Frame,Sub Frame,X,Y,Z,,,,,,,,,,\r\n,,deg,deg,deg,,,,,,,,,,\r\n41,0,1,2,3,,,,,,,,,,\r\n42,0,,,,,,,,,,,,,\r\n"
    "43,0,1,2,3,,,,,,,,,,\r\n,,,,,,,,,,,,,,\r\n"
    "Segments,,,,,,,,,,,,,,\r\n120,,,,,,,,,,,,,,\r\n,,Hand:wrist,,,,,,Bottle:lid,,,,,,\r\n"
    "Frame,Sub Frame,RX,RY,RZ,TX,TY,TZ,RX,RY,RZ,TX,TY,TZ\r\n,,deg,deg,deg,mm,mm,mm,deg,deg,deg,mm,mm,mm\r\n"
    "41,0,0,0,90,100,200,300,0,0,0,10,20,30\r\n42,0,,,,,,,0,0,180,10,20,31\r\n43,0,0,0,90,101,200,300,0,0,0,10,20,32\r\n"
    ",,,,,,,,,,,,,,\r\n"
    "Joints,,,,,,,,,,,,,,\r\n120,,,,,,,,,,,,,,\r\n,,Hand:wrist_joint,,,,,,,,,,,,\r\n"
    "Frame,Sub Frame,RX,RY,RZ,TX,TY,TZ,,,,,,,\r\n,,deg,deg,deg,mm,mm,mm,,,,,,,\r\n41,0,5,5,5,0,0,0,,,,,,,\r\n"
    "42,0,5,5,5,0,0,0,,,,,,,\r\n43,0,5,5,5,0,0,0,,,,,,,\r\n,,,,,,,,,,,,,,\r\n"
    "Trajectories,,,,,,,,,,,,,,\r\n120,,,,,,,,,,,,,,\r\n,,Hand:WRA,,,Hand:WRB,,,,,,,,,\r\n"
    "Frame,Sub Frame,X,Y,Z,X,Y,Z,,,,,,,\r\n,,mm,mm,mm,mm,mm,mm,,,,,,,\r\n41,0,1,2,3,4,5,6,,,,,,,\r\n"
    "42,0,,,,4,5,6,,,,,,,\r\n43,0,1,2,3,4,5,6,,,,,,,\r\n";

TEST(MocapVicon, ReadsTheSegmentsOfANexusExport) {
  pipe_test::TempDir dir;
  const auto p = dir / "nexus.vicon.csv";
  std::ofstream(p, std::ios::binary) << kNexus;
  const pipeline::MocapRecording r = read_vicon_csv(p, {"wrist", "lid"});
  EXPECT_EQ(r.id, "nexus");
  ASSERT_EQ(r.time.size(), 3);  // the Segments section's frames, not the Devices' sub frames
  EXPECT_NEAR(r.time(0), 40.0 / 120, 1e-12);  // the rate from the Segments section, frame 1 at 0 s
  EXPECT_NEAR(r.time(2) - r.time(0), 2.0 / 120, 1e-12);
  const pipeline::RigidBodyTrack& wrist = r.body("wrist");
  EXPECT_EQ(wrist.valid, (std::vector<bool>{true, false, true}));
  EXPECT_NEAR(wrist.position(2, 0), 0.101, 1e-12);
  EXPECT_NEAR(wrist.orientation(0, 3), std::sin(kPi / 4), 1e-12);
  EXPECT_NEAR(std::abs(r.body("lid").orientation(1, 3)), 1.0, 1e-9);
  EXPECT_NEAR(r.body("lid").position(2, 2), 0.032, 1e-12);

  // All pose blocks of the sections asked for: Joints holds one too, when asked.
  EXPECT_EQ(read_vicon_csv(p).bodies.size(), 2u);
  EXPECT_EQ(read_vicon_csv(p, {}, {"Joints"}).bodies[0].name, "Hand:wrist_joint");
  // A marker is not a rigid body; the error says where the name is.
  const std::string marker = error_of([&] { read_vicon_csv(p, {"WRA"}); });
  EXPECT_NE(marker.find("no rigid body 'WRA' in section Segments, Objects (its bodies: Hand:wrist, Bottle:lid; nor "
                        "markers 'WRA:*')"),
            std::string::npos) << marker;
  EXPECT_NE(marker.find("section 'Trajectories'"), std::string::npos) << marker;
  EXPECT_NE(marker.find("X,Y,Z, not a pose"), std::string::npos) << marker;
  const std::string absent = error_of([&] { read_vicon_csv(p, {"wrist"}, {"Objects"}); });
  EXPECT_NE(absent.find("nexus.vicon.csv: no section Objects (the file has: Devices, Model Outputs, Segments, Joints, "
                        "Trajectories)"), std::string::npos) << absent;
  // Model Outputs are read when asked for, but this one is an angle triple, not a pose.
  const std::string angles = error_of([&] { read_vicon_csv(p, {"wrist", "RWristAngles"}, {"Segments", "Model Outputs"}); });
  EXPECT_NE(angles.find("no rigid body 'RWristAngles'"), std::string::npos) << angles;
}

TEST(MocapVicon, ReadsATrackerExportWithCrlf) {
  // Tracker's Objects export: one section, CRLF, an object lost for a frame.
  pipe_test::TempDir dir;
  const auto p = dir / "tracker.vicon.csv";
  std::ofstream(p, std::ios::binary) << "Objects\r\n100\r\n,,wrist,,,,,,bottle,,,,,\r\n"
                                        "Frame,Sub Frame,RX,RY,RZ,TX,TY,TZ,RX,RY,RZ,TX,TY,TZ\r\n"
                                        ",,rad,rad,rad,m,m,m,deg,deg,deg,mm,mm,mm\r\n"
                                        "1,0,0,0,0,1,2,3,0,0,0,600,100,750\r\n2,0,0,0,0.1,1,2,3,,,,,,\r\n"
                                        "3,0,0,0,0.2,1,2,3.5,0,0,0,600,100,750\r\n\r\n";
  const pipeline::MocapRecording r = read_vicon_csv(p, {"wrist", "bottle"});
  ASSERT_EQ(r.time.size(), 3);
  EXPECT_DOUBLE_EQ(r.time(0), 0.0);
  EXPECT_DOUBLE_EQ(r.time(2), 0.02);
  EXPECT_DOUBLE_EQ(r.body("wrist").position(2, 2), 3.5);
  EXPECT_NEAR(r.body("wrist").orientation(1, 3), std::sin(0.05), 1e-12);
  EXPECT_EQ(r.body("bottle").valid, (std::vector<bool>{true, false, true}));
  EXPECT_NEAR(r.body("bottle").position(0, 0), 0.6, 1e-12);
}

TEST(MocapVicon, ABodyFromItsMarkersInTrajectories) {
  // Four markers of subject "Cap" (mm), turned 30 degrees about z and moved in the second and
  // third frames; one is lost in the third (three still fix the pose), two in the fourth.
  const Eigen::Matrix<double, 3, 4> reference = (Eigen::Matrix<double, 3, 4>() << 0, 40, 0, 10, 0, 0, 30, 10, 0, 0, 0, 25).finished();
  const Eigen::Vector3d centroid = reference.rowwise().mean() * 1e-3;
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  motion.rotate(Eigen::AngleAxisd(kPi / 6, Eigen::Vector3d::UnitZ()));
  motion.pretranslate(Eigen::Vector3d(0.1, 0.2, 0.05));
  std::string rows;
  for (int f = 0; f < 4; ++f) {
    rows += std::to_string(f + 1) + ",0";
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d p = f == 0 ? Eigen::Vector3d(reference.col(k)) : Eigen::Vector3d(1e3 * (motion * (1e-3 * reference.col(k))));
      const bool lost = (f == 2 && k == 3) || (f == 3 && k < 2);
      rows += lost ? ",,," : fmt::format(",{:.9f},{:.9f},{:.9f}", p.x(), p.y(), p.z());
    }
    rows += ",7,8,9\r\n";
  }
  pipe_test::TempDir dir;
  const auto p = dir / "markers.vicon.csv";
  std::ofstream(p, std::ios::binary) << "Trajectories\r\n100\r\n,,Cap:C1,,,Cap:C2,,,Cap:C3,,,Cap:C4,,,Table:T1,,\r\n"
                                        "Frame,Sub Frame,X,Y,Z,X,Y,Z,X,Y,Z,X,Y,Z,X,Y,Z\r\n"
                                        ",,mm,mm,mm,mm,mm,mm,mm,mm,mm,mm,mm,mm,mm,mm,mm\r\n" << rows;
  const pipeline::RigidBodyTrack cap = read_vicon_csv(p, {"Cap"}, {"Trajectories"}).body("Cap");
  EXPECT_EQ(cap.valid, (std::vector<bool>{true, true, true, false}));
  EXPECT_LT((cap.position.row(0).transpose() - centroid).norm(), 1e-12);  // origin at the reference's centroid
  EXPECT_NEAR(cap.orientation(0, 0), 1.0, 1e-12);                          // axes the world's there
  for (int f : {1, 2}) {
    EXPECT_LT((cap.position.row(f).transpose() - motion * centroid).norm(), 1e-9) << f;
    const Eigen::Quaterniond q(cap.orientation(f, 0), cap.orientation(f, 1), cap.orientation(f, 2), cap.orientation(f, 3));
    EXPECT_NEAR(q.angularDistance(Eigen::Quaterniond(motion.linear())), 0.0, 1e-9) << f;
  }
  // One marker is not a body; a subject whose markers are never all seen has no reference.
  EXPECT_EQ(read_vicon_csv(p, {"Table"}, {"Trajectories"}).body("Table").valid, (std::vector<bool>(4, false)));
  std::ofstream(dir / "lost.vicon.csv") << "Trajectories\n100\n,,Cap:C1,,,Cap:C2,,\nFrame,Sub Frame,X,Y,Z,X,Y,Z\n"
                                           ",,mm,mm,mm,mm,mm,mm\n1,0,1,2,3,,,\n2,0,,,,1,2,3\n";
  EXPECT_NE(error_of([&] { read_vicon_csv(dir / "lost.vicon.csv", {"Cap"}, {"Trajectories"}); })
                .find("lost.vicon.csv:1: no frame of section 'Trajectories' sees all 2 markers of 'Cap'"),
            std::string::npos);
}

TEST(MocapVicon, SectionsOfOtherFramesAreRefused) {
  pipe_test::TempDir dir;
  const auto p = dir / "two.vicon.csv";
  std::ofstream(p) << "Segments\n100\n,,Hand:wrist,,,,,\nFrame,Sub Frame,RX,RY,RZ,TX,TY,TZ\n,,deg,deg,deg,mm,mm,mm\n"
                      "1,0,0,0,0,0,0,0\n2,0,0,0,0,0,0,0\n\n"
                      "Objects\n50\n,,lid,,,,,\nFrame,Sub Frame,RX,RY,RZ,TX,TY,TZ\n,,deg,deg,deg,mm,mm,mm\n"
                      "1,0,0,0,0,0,0,0\n2,0,0,0,0,0,0,0\n";
  const std::string msg = error_of([&] { read_vicon_csv(p, {"wrist", "lid"}); });
  EXPECT_NE(msg.find("two.vicon.csv:15: body 'lid' of section 'Objects' is not captured at the frames of the other bodies"),
            std::string::npos) << msg;
  std::ofstream(dir / "cut.vicon.csv") << "Segments\n100\n,,Hand:wrist,,,,,\nFrame,Sub Frame,RX,RY,RZ,TX,TY,TZ\n";
  EXPECT_NE(error_of([&] { read_vicon_csv(dir / "cut.vicon.csv"); }).find("cut.vicon.csv:1: section 'Segments' ends inside"),
            std::string::npos);
  std::ofstream(dir / "rate.vicon.csv") << "Segments\nfast\n,,Hand:wrist,,,,,\nFrame,Sub Frame,RX,RY,RZ,TX,TY,TZ\n,,deg,deg,deg,mm,mm,mm\n";
  EXPECT_NE(error_of([&] { read_vicon_csv(dir / "rate.vicon.csv"); }).find("rate.vicon.csv:2: expected the capture rate"),
            std::string::npos);
}

TEST(MocapVicon, BadInputIsAnErrorNamingTheLineOrBody) {
  pipe_test::TempDir dir;
  const std::string ok = "1,0,0,0,0,0,0,0,0,0,0,0,0,0\n";
  struct Case {
    std::string rows;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {ok + "2,0,0,0,0,0,0\n", "t.vicon.csv:7: 7 cells, section 'Objects' has 14 columns"},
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
  EXPECT_NE(unknown.find("t.vicon.csv:3: no rigid body 'bottle'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("t.vicon.csv"), std::string::npos) << unknown;
  std::ofstream(dir / "u.vicon.csv") << "Objects\n100\n,,wrist,,,,,\nFrame,Sub Frame,RX,RY,RZ,TX,TY,TZ\n,,grad,grad,grad,mm,mm,mm\n1,0,0,0,0,0,0,0\n";
  EXPECT_NE(error_of([&] { read_vicon_csv(dir / "u.vicon.csv"); }).find("'grad'"), std::string::npos);
  std::ofstream(dir / "e.vicon.csv") << "Objects\n100\n,,wrist,,,,,\nFrame,Sub Frame,RX,RY,RZ,TX,TY,TZ\n,,deg,deg,deg,mm,mm,mm\n1,0,10,0,0,0,0,0\n";
  std::ofstream(dir / "e2.vicon.csv") << "Objects\n100\n,,wrist,,,,,\nFrame,Sub Frame,EX,EY,EZ,TX,TY,TZ\n,,deg,deg,deg,mm,mm,mm\n";
  EXPECT_NE(error_of([&] { read_vicon_csv(dir / "e2.vicon.csv"); }).find("no rigid-body pose blocks"), std::string::npos);
  EXPECT_NE(error_of([&] { read_vicon_csv(dir / "e2.vicon.csv", {"wrist"}); }).find("columns EX,EY,EZ,TX,TY,TZ, not a pose"), std::string::npos);
  std::ofstream(dir / "trunc.vicon.csv") << "Objects\n100\n";
  EXPECT_NE(error_of([&] { read_vicon_csv(dir / "trunc.vicon.csv"); }).find("trunc.vicon.csv"), std::string::npos);
}
