#include <gtest/gtest.h>

#include "mesh_tools.h"
#include "projection.h"

#include <pipe/error.h>

#include <test_env.h>

#include <cmath>
#include <fstream>
#include <functional>

using namespace pipeline::glove;
using pipeline::TriangleMesh;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const pipeline::Error& e) {
    return e.what();
  }
  return "";
}

BottleGeometry bottle(const std::string& name) {
  return bottle_geometry(name, pipe_test::openbottle_dir() / "bottles.yaml");
}

void write_obj(const std::filesystem::path& p, const TriangleMesh& m) {
  std::ofstream out(p);
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v)
    out << "v " << m.vertices(v, 0) * 1000 << " " << m.vertices(v, 1) * 1000 << " " << m.vertices(v, 2) * 1000 << "\n";
  for (Eigen::Index f = 0; f < m.faces.rows(); ++f)
    out << "f " << m.faces(f, 0) + 1 << " " << m.faces(f, 1) + 1 << " " << m.faces(f, 2) + 1 << "\n";
}

void write_stl(const std::filesystem::path& p, const TriangleMesh& m) {
  std::ofstream out(p);
  out.precision(17);
  out << "solid lid\n";
  for (Eigen::Index f = 0; f < m.faces.rows(); ++f) {
    out << " facet normal 0 0 0\n  outer loop\n";
    for (int k = 0; k < 3; ++k)
      out << "   vertex " << m.vertices(m.faces(f, k), 0) << " " << m.vertices(m.faces(f, k), 1) << " "
          << m.vertices(m.faces(f, k), 2) << "\n";
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid lid\n";
}

void write_ply(const std::filesystem::path& p, const TriangleMesh& m) {
  std::ofstream out(p);
  out.precision(17);
  out << "ply\nformat ascii 1.0\nelement vertex " << m.vertices.rows()
      << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << m.faces.rows()
      << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v)
    out << m.vertices(v, 0) << " " << m.vertices(v, 1) << " " << m.vertices(v, 2) << "\n";
  for (Eigen::Index f = 0; f < m.faces.rows(); ++f) out << "3 " << m.faces(f, 0) << " " << m.faces(f, 1) << " " << m.faces(f, 2) << "\n";
}

}  // namespace

TEST(GloveMesh, ParametricLidsAreClosedOutwardCylindersOfTheCapSize) {
  for (const char* name : {"bottle1", "bottle2", "bottle3", "bottle4", "bottle5", "bottle76"}) {
    const BottleGeometry g = bottle(name);
    const TriangleMesh lid = lid_mesh(g, 32);
    EXPECT_NO_THROW(check_closed_mesh(lid, name));
    const TriangleMesh body = bottle_body_mesh(g, 32);
    EXPECT_NO_THROW(check_closed_mesh(body, name));
    // A 32-gon prism: area factor (n / 2pi) sin(2pi / n).
    const double polygon = 32 / (2 * kPi) * std::sin(2 * kPi / 32);
    EXPECT_NEAR(signed_volume(lid), polygon * kPi * g.cap_radius * g.cap_radius * g.cap_height, 1e-12) << name;
    EXPECT_NEAR(lid.vertices.col(2).maxCoeff(), g.cap_height, 1e-15);
  }
  // bottle1 is the robot's bottle64: cap 6.3 cm, grasped at 13.8 cm, so the body is 10.65 cm.
  EXPECT_DOUBLE_EQ(bottle("bottle1").cap_height, 0.063);
  EXPECT_NEAR(bottle("bottle1").body_height, 0.138 - 0.0315, 1e-12);
  EXPECT_NE(error_of([] { bottle("bottle9"); }).find("bottle9"), std::string::npos);
}

TEST(GloveMesh, ReadsObjStlAndPlyIntoTheSameClosedSurface) {
  pipe_test::TempDir dir;
  const TriangleMesh lid = lid_mesh(bottle("bottle2"), 24);
  write_obj(dir / "lid.obj", lid);
  write_stl(dir / "lid.stl", lid);
  write_ply(dir / "lid.ply", lid);
  const double volume = signed_volume(lid);
  const TriangleMesh obj = load_mesh(dir / "lid.obj", 0.001);  // millimetres
  EXPECT_EQ(obj.vertices.rows(), lid.vertices.rows());
  EXPECT_EQ(obj.faces.rows(), lid.faces.rows());
  EXPECT_NEAR(signed_volume(obj), volume, 1e-9);
  for (const char* f : {"lid.stl", "lid.ply"}) {
    const TriangleMesh m = load_mesh(dir / f);
    EXPECT_EQ(m.vertices.rows(), lid.vertices.rows()) << f;  // STL's per-face corners welded
    EXPECT_NEAR(signed_volume(m), volume, 1e-9) << f;
    EXPECT_NEAR(surface_area(m), surface_area(lid), 1e-9) << f;
  }
}

TEST(GloveMesh, OpenFlippedAndInvertedMeshesAreErrors) {
  pipe_test::TempDir dir;
  const TriangleMesh lid = lid_mesh(bottle("bottle1"), 16);
  TriangleMesh open = lid;
  open.faces.conservativeResize(lid.faces.rows() - 1, 3);
  EXPECT_NE(error_of([&] { check_closed_mesh(open, "open.obj"); }).find("not closed"), std::string::npos);
  write_obj(dir / "open.obj", open);
  const std::string msg = error_of([&] { load_mesh(dir / "open.obj"); });
  EXPECT_NE(msg.find("open.obj"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not closed"), std::string::npos) << msg;
  TriangleMesh flipped = lid;
  std::swap(flipped.faces(5, 1), flipped.faces(5, 2));
  EXPECT_NE(error_of([&] { check_closed_mesh(flipped, "m"); }).find("consistently oriented"), std::string::npos);
  TriangleMesh inverted = lid;
  inverted.faces.col(1).swap(inverted.faces.col(2));
  EXPECT_NE(error_of([&] { check_closed_mesh(inverted, "m"); }).find("counter-clockwise"), std::string::npos);
  TriangleMesh nan = lid;
  nan.vertices(3, 1) = std::nan("");
  EXPECT_NE(error_of([&] { check_closed_mesh(nan, "m"); }).find("vertex 3"), std::string::npos);
  TriangleMesh range = lid;
  range.faces(2, 0) = 100000;
  EXPECT_NE(error_of([&] { check_closed_mesh(range, "m"); }).find("face 2"), std::string::npos);
  std::ofstream(dir / "junk.stl") << "this is not a mesh";
  EXPECT_NE(error_of([&] { load_mesh(dir / "junk.stl"); }).find("junk.stl"), std::string::npos);
  EXPECT_NE(error_of([&] { load_mesh(dir / "none.ply"); }).find("no such file"), std::string::npos);
}

// fuzz_mesh_files found that assimp never returns from a PLY whose header has no end_header
// line (the input below, whatever its extension); load_mesh refuses it instead.
TEST(GloveMesh, PlyWithoutEndHeaderIsAnErrorNotAHang) {
  pipe_test::TempDir dir;
  const std::string unended =
      "ply\nformat ascii 1.0\nelement ve2tex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 0\n0 0 1\n3 0 2 1\n3 0 1 3\n4 0 3 2\n3 1 2 3\n";
  // The second, from a later run: the word inside another line (assimp hung on it too).
  const std::string inside_a_line =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 4\nsemtlippropeend_headert ucharipr";
  for (const std::string& text : {unended, inside_a_line}) {
    for (const char* name : {"cut.ply", "cut.mesh"}) {
      std::ofstream(dir / name) << text;
      const std::string msg = error_of([&] { load_mesh(dir / name); });
      EXPECT_NE(msg.find(name), std::string::npos) << msg;
      EXPECT_NE(msg.find("'end_header'"), std::string::npos) << msg;
    }
  }
  // On a line of its own, blanks and a CR around it are fine.
  std::ofstream(dir / "blanks.ply") << "ply\r\nformat ascii 1.0\r\nelement vertex 4\r\nproperty float x\r\n"
                                    << "property float y\r\nproperty float z\r\nelement face 4\r\n"
                                    << "property list uchar int vertex_indices\r\n  end_header \r\n"
                                    << "0 0 0\r\n1 0 0\r\n0 1 0\r\n0 0 1\r\n3 0 2 1\r\n3 0 1 3\r\n3 0 3 2\r\n3 1 2 3\r\n";
  EXPECT_EQ(load_mesh(dir / "blanks.ply").vertices.rows(), 4);
}

// fuzz_mesh_files found a PLY (a face line cut into a second header) on which assimp's
// triangulation aborted the whole process on an assertion; load_mesh refuses it.
TEST(GloveMesh, PlyWhoseFacesLoseTheirCornersIsAnErrorNotAnAbort) {
  pipe_test::TempDir dir;
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  std::ofstream(dir / "cut.ply") << header << "3 0 2 1\n3 0 1 3ndices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                                 << "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const std::string msg = error_of([&] { load_mesh(dir / "cut.ply"); });
  EXPECT_NE(msg.find("cut.ply: cannot read a mesh"), std::string::npos) << msg;
}

TEST(GloveProjection, SpreadsEachContactNearItAndConservesTheTotal) {
  const BottleGeometry g = bottle("bottle1");
  const TriangleMesh lid = lid_mesh(g, 32);
  // Three sensors: one pressing on the lid's top, one on its side, one 5 cm away in the air.
  Eigen::MatrixX3d sensors(3, 3);
  sensors << 0.01, 0.0, g.cap_height + 0.002,  //
      g.cap_radius + 0.003, 0.0, 0.03,          //
      0.0, 0.0, g.cap_height + 0.05;
  // Each facing the surface it is near: down onto the top, inward onto the side.
  Eigen::MatrixX3d normals(3, 3);
  normals << 0, 0, -1, -1, 0, 0, 0, 0, -1;
  Eigen::VectorXd f(3);
  f << 12.5, 4.0, 30.0;
  const FrameProjection p = project_frame(lid, f, sensors, normals, Eigen::Isometry3d::Identity(), {});
  EXPECT_EQ(p.contacts, 2);
  EXPECT_NEAR(p.contact_total, 16.5, 1e-12);
  EXPECT_NEAR(p.magnitude.sum(), 16.5, 1e-9);
  EXPECT_TRUE((p.magnitude.array() >= 0).all());
  // Mass lands near each contact: the top contact's share within 1.5 cm of it.
  double near_top = 0;
  for (Eigen::Index v = 0; v < lid.vertices.rows(); ++v)
    if ((lid.vertices.row(v) - Eigen::RowVector3d(0.01, 0, g.cap_height)).norm() <= 0.0150001) near_top += p.magnitude(v);
  EXPECT_NEAR(near_top, 12.5, 1e-9);
}

TEST(GloveProjection, ForcesPointAlongTheSensorsThatFaceTheSurface) {
  const BottleGeometry g = bottle("bottle1");
  const TriangleMesh lid = lid_mesh(g, 32);
  // Two sensors on the lid's top: one pressing down on it, one tilted 30 degrees; a third on the
  // side facing outward (the back of a finger against the lid) presses nothing.
  Eigen::MatrixX3d sensors(3, 3), normals(3, 3);
  sensors << 0.01, 0.0, g.cap_height + 0.002,  //
      -0.01, 0.0, g.cap_height + 0.002,         //
      g.cap_radius + 0.003, 0.0, 0.03;
  const double c = std::cos(kPi / 6), s = std::sin(kPi / 6);
  normals << 0, 0, -1, s, 0, -c, 1, 0, 0;
  Eigen::VectorXd f(3);
  f << 20.0, 10.0, 8.0;
  const FrameProjection p = project_frame(lid, f, sensors, normals, Eigen::Isometry3d::Identity(), {});
  EXPECT_EQ(p.contacts, 2);
  EXPECT_EQ(p.facing_away, 1);
  EXPECT_NEAR(p.contact_total, 30.0, 1e-12);
  // The vectors sum to the sensed forces along their normals: 20 N down, 10 N tilted.
  const Eigen::RowVector3d total = p.force.colwise().sum();
  EXPECT_NEAR(total(0), 10.0 * s, 1e-9);
  EXPECT_NEAR(total(1), 0.0, 1e-9);
  EXPECT_NEAR(total(2), -20.0 - 10.0 * c, 1e-9);
  // Split at the vertices by the mesh's normals: on the top the pressing part is the vertical one.
  const Eigen::MatrixX3d n = vertex_normals(lid);
  double pressing = 0, along = 0;
  for (Eigen::Index v = 0; v < lid.vertices.rows(); ++v) {
    if (lid.vertices(v, 2) < g.cap_height - 1e-9 || lid.vertices.row(v).head<2>().norm() > g.cap_radius - 1e-3) continue;
    EXPECT_NEAR(n(v, 2), 1.0, 1e-9) << v;
    pressing += -p.force.row(v).dot(n.row(v));
    along += p.force(v, 0);
  }
  EXPECT_NEAR(pressing, 20.0 + 10.0 * c, 1e-6);
  EXPECT_NEAR(along, 10.0 * s, 1e-6);
  // Tilted past min_facing (60 degrees from the inward normal), the second sensor presses nothing.
  ProjectionOptions strict;
  strict.min_facing = std::cos(kPi / 8);
  EXPECT_EQ(project_frame(lid, f, sensors, normals, Eigen::Isometry3d::Identity(), strict).contacts, 1);
}

TEST(GloveProjection, UsesTheObjectPose) {
  const TriangleMesh lid = lid_mesh(bottle("bottle1"), 32);
  // The lid sits 1 m along x and turned 90 degrees; a sensor at its top centre in the world.
  Eigen::Isometry3d object = Eigen::Isometry3d::Identity();
  object.translate(Eigen::Vector3d(1, 0, 0));
  object.rotate(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()));
  Eigen::Isometry3d wrist = Eigen::Isometry3d::Identity();
  wrist.translate(Eigen::Vector3d(1, 0, 0.5));
  Eigen::MatrixX3d sensors(1, 3), normals(1, 3);
  sensors << 0, 0, -0.5 + 0.063 + 0.001;
  normals << 0, 0, -1;
  const FrameProjection p =
      project_frame(lid, Eigen::VectorXd::Constant(1, 9.0), sensors, normals, object.inverse() * wrist, {});
  ASSERT_EQ(p.contacts, 1);
  Eigen::Index top = 0;
  p.magnitude.maxCoeff(&top);
  EXPECT_NEAR(lid.vertices(top, 2), 0.063, 1e-12);
  EXPECT_LT(lid.vertices.row(top).head<2>().norm(), 0.006);
}
