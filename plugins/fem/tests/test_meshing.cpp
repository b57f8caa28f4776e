// TetGen meshing through the subprocess, the .node/.ele/.face files, the cache, and the errors
// a bad surface must produce.
#include <gtest/gtest.h>

#include "shapes.h"
#include "surface_check.h"
#include "tetgen_files.h"
#include "tetgen_mesher.h"

#include <pipe/error.h>
#include <pipe/process.h>

#include <test_env.h>

#include <Eigen/Dense>

#include <fstream>

namespace pipeline::fem {
namespace {

// Options that run `script`, written as DIR/tetgen, in TetGen's place (no quality switch, so the
// switches are -pzY).
TetgenOptions stand_in_tetgen(const std::filesystem::path& dir, const std::string& script) {
  const auto stand_in = dir / "tetgen";
  std::ofstream(stand_in) << script;
  std::filesystem::permissions(stand_in, std::filesystem::perms::owner_all);
  TetgenOptions options;
  options.max_radius_edge_ratio = 0;
  options.executable = stand_in.string();
  return options;
}

double mesh_volume(const TetMesh& m) {
  double v = 0;
  for (Eigen::Index t = 0; t < m.tets.rows(); ++t) {
    Eigen::Matrix3d d;
    for (int k = 0; k < 3; ++k) d.col(k) = (m.vertices.row(m.tets(t, k + 1)) - m.vertices.row(m.tets(t, 0))).transpose();
    v += d.determinant() / 6;
  }
  return v;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(FemMeshing, BoxKeepsSurfaceAndVolume) {
  Surface box = box_surface({0, 0, 0}, {0.02, 0.02, 0.06}, {3, 3, 9});
  TetgenOptions options;
  options.max_volume = 1e-7;
  TetgenResult r = tetrahedralize(box.vertices, box.faces, box.markers, "box", options);
  const TetMesh& m = r.mesh;
  EXPECT_FALSE(r.from_cache);
  EXPECT_EQ(m.surface_vertex_count, box.vertices.rows());
  EXPECT_GT(m.vertices.rows(), box.vertices.rows());  // interior points were added
  EXPECT_NEAR(mesh_volume(m), 0.02 * 0.02 * 0.06, 1e-15);
  // With -Y the boundary is exactly the input triangles, each with its marker.
  EXPECT_EQ(m.boundary_faces.rows(), box.faces.rows());
  for (Eigen::Index f = 0; f < m.boundary_faces.rows(); ++f) {
    const int tri = m.face_triangles(f);
    ASSERT_GE(tri, 0);
    EXPECT_EQ(m.face_markers(f), box.markers(tri));
    // Outward: the face normal points away from the box centre.
    Eigen::Vector3d a = m.vertices.row(m.boundary_faces(f, 0)), b = m.vertices.row(m.boundary_faces(f, 1)),
                    c = m.vertices.row(m.boundary_faces(f, 2));
    EXPECT_GT((b - a).cross(c - a).dot((a + b + c) / 3 - Eigen::Vector3d(0.01, 0.01, 0.03)), 0);
  }
  for (Eigen::Index t = 0; t < m.tets.rows(); ++t) {
    Eigen::Matrix3d d;
    for (int k = 0; k < 3; ++k) d.col(k) = (m.vertices.row(m.tets(t, k + 1)) - m.vertices.row(m.tets(t, 0))).transpose();
    ASSERT_GT(d.determinant(), 0) << "tet " << t;
    ASSERT_LE(d.determinant() / 6, 1e-7 * 1.0001);
  }
}

TEST(FemMeshing, CacheReturnsTheSameMesh) {
  pipe_test::TempDir dir;
  Surface cyl = cylinder_surface(0.015, 0.02, 24, 4, 3);
  TetgenOptions options;
  options.cache_dir = dir.path();
  options.max_volume = 1e-7;
  TetgenResult first = tetrahedralize(cyl.vertices, cyl.faces, cyl.markers, "cylinder", options);
  TetgenResult second = tetrahedralize(cyl.vertices, cyl.faces, cyl.markers, "cylinder", options);
  EXPECT_FALSE(first.from_cache);
  EXPECT_TRUE(second.from_cache);
  EXPECT_EQ(first.mesh.vertices, second.mesh.vertices);
  EXPECT_EQ(first.mesh.tets, second.mesh.tets);
  EXPECT_EQ(first.mesh.face_triangles, second.mesh.face_triangles);
  // Other switches are another cache entry.
  options.max_volume = 5e-8;
  EXPECT_FALSE(tetrahedralize(cyl.vertices, cyl.faces, cyl.markers, "cylinder", options).from_cache);
}

TEST(FemMeshing, NodeEleFaceRoundTrip) {
  pipe_test::TempDir dir;
  Surface box = box_surface({0, 0, 0}, {1, 1, 1}, {4, 4, 4});
  TetgenOptions options;
  options.max_volume = 0.01;
  TetMesh m = tetrahedralize(box.vertices, box.faces, box.markers, "box", options).mesh;
  write_tetgen(dir / "cube", m);
  TetMesh back = read_tetgen(dir / "cube");
  EXPECT_EQ(back.vertices, m.vertices);
  EXPECT_EQ(back.tets, m.tets);
  EXPECT_EQ(back.boundary_faces, m.boundary_faces);
  EXPECT_EQ(back.face_markers, m.face_markers);
}

TEST(FemMeshing, ReadsOneBasedFilesAndReorientsTets) {
  pipe_test::TempDir dir;
  std::ofstream(dir / "t.node") << "# one tet\n4 3 0 1\n1 0 0 0 1\n2 1 0 0 1\n3 0 1 0 1\n4 0 0 1 1\n";
  std::ofstream(dir / "t.ele") << "1 4 0\n1 1 2 4 3\n";  // negatively oriented
  std::ofstream(dir / "t.face") << "4 1\n1 1 2 3 7\n2 1 2 4 0\n3 1 3 4 0\n4 2 3 4 0\n";
  TetMesh m = read_tetgen(dir / "t");
  ASSERT_EQ(m.tets.rows(), 1);
  EXPECT_EQ(m.boundary_faces.rows(), 4);
  Eigen::Matrix3d d;
  for (int k = 0; k < 3; ++k) d.col(k) = (m.vertices.row(m.tets(0, k + 1)) - m.vertices.row(m.tets(0, 0))).transpose();
  EXPECT_GT(d.determinant(), 0);
  EXPECT_EQ(m.face_markers.sum(), 7);  // the z=0 face kept its marker
}

TEST(FemMeshing, BadFilesNameFileAndLine) {
  pipe_test::TempDir dir;
  std::ofstream(dir / "a.node") << "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 zero\n3 0 0 1\n";
  std::ofstream(dir / "a.ele") << "1 4 0\n0 0 1 2 3\n";
  EXPECT_NE(error_of([&] { read_tetgen(dir / "a"); }).find("a.node:4: 'zero' is not a number"), std::string::npos);
  std::ofstream(dir / "b.node") << "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n";
  std::ofstream(dir / "b.ele") << "1 4 0\n0 0 1 2 9\n";
  EXPECT_NE(error_of([&] { read_tetgen(dir / "b"); }).find("b.ele:2: node 9 is not a point"), std::string::npos);
  std::ofstream(dir / "c.node") << "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n";
  std::ofstream(dir / "c.ele") << "1 10 0\n0 0 1 2 3 0 0 0 0 0 0\n";
  EXPECT_NE(error_of([&] { read_tetgen(dir / "c"); }).find("only linear tetrahedra"), std::string::npos);
  EXPECT_NE(error_of([&] { read_tetgen(dir / "missing"); }).find("missing.node: cannot open"), std::string::npos);
  // fuzz_tetgen_files: an index beyond long long was cast before its range was checked (undefined
  // behaviour, which the sanitizer build of this test reports).
  std::ofstream(dir / "d.node") << "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n";
  std::ofstream(dir / "d.ele") << "1 4 0\n0 0 1 2 7777777777777777777777777.\n";
  EXPECT_NE(error_of([&] { read_tetgen(dir / "d"); }).find("d.ele:2:"), std::string::npos) << error_of([&] { read_tetgen(dir / "d"); });
  EXPECT_NE(error_of([&] { read_tetgen(dir / "d"); }).find("must be an integer"), std::string::npos);
  std::ofstream(dir / "e.node") << "nan 3 0 0\n";
  EXPECT_NE(error_of([&] { read_tetgen(dir / "e"); }).find("e.node:1:"), std::string::npos) << error_of([&] { read_tetgen(dir / "e"); });
  // fuzz_tetgen_files: a 10-byte file announcing 777555555 points was allocated for before its
  // lines were counted.
  std::ofstream(dir / "f.node") << "777555555\v";
  EXPECT_NE(error_of([&] { read_tetgen(dir / "f"); }).find("f.node:1: the number of points is 777555555, but only 0 lines follow"),
            std::string::npos)
      << error_of([&] { read_tetgen(dir / "f"); });
  std::ofstream(dir / "g.node") << "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n";
  std::ofstream(dir / "g.ele") << "5 4 0\n0 0 1 2 3\n";
  EXPECT_NE(error_of([&] { read_tetgen(dir / "g"); }).find("g.ele:1: the number of tetrahedra is 5, but only 1 lines follow"),
            std::string::npos)
      << error_of([&] { read_tetgen(dir / "g"); });
}

TEST(FemMeshing, OpenSurfaceIsAnError) {
  Surface box = box_surface({0, 0, 0}, {1, 1, 1}, {2, 2, 2});
  Eigen::MatrixX3i open = box.faces.topRows(box.faces.rows() - 1);
  Eigen::VectorXi markers = box.markers.head(open.rows());
  std::string e = error_of([&] { tetrahedralize(box.vertices, open, markers, "open box", {}); });
  EXPECT_NE(e.find("surface 'open box' is not closed"), std::string::npos) << e;
}

TEST(FemMeshing, InwardSurfaceIsAnError) {
  Surface box = box_surface({0, 0, 0}, {1, 1, 1}, {2, 2, 2});
  Eigen::MatrixX3i flipped = box.faces;
  flipped.col(1).swap(flipped.col(2));
  std::string e = error_of([&] { tetrahedralize(box.vertices, flipped, box.markers, "inside out", {}); });
  EXPECT_NE(e.find("faces inward"), std::string::npos) << e;
}

TEST(FemMeshing, SelfIntersectionIsAnError) {
  // Two closed boxes that overlap: every edge is manifold, but the surfaces cross.
  Surface a = box_surface({0, 0, 0}, {1, 1, 1}, {1, 1, 1});
  Surface b = box_surface({0.3, 0.4, 0.45}, {1.3, 1.4, 1.45}, {1, 1, 1});
  Eigen::MatrixX3d v(a.vertices.rows() + b.vertices.rows(), 3);
  v << a.vertices, b.vertices;
  Eigen::MatrixX3i f(a.faces.rows() + b.faces.rows(), 3);
  f << a.faces, (b.faces.array() + static_cast<int>(a.vertices.rows())).matrix();
  Eigen::VectorXi markers = Eigen::VectorXi::Ones(f.rows());
  std::string e = error_of([&] { tetrahedralize(v, f, markers, "two boxes", {}); });
  EXPECT_NE(e.find("surface 'two boxes' intersects itself: triangles"), std::string::npos) << e;
}

TEST(FemMeshing, PreservedCoarseSurfaceTrapIsAnError) {
  // Twelve triangles on a cube: with -Y TetGen adds no interior point at all.
  Surface box = box_surface({0, 0, 0}, {1, 1, 1}, {1, 1, 1});
  TetgenOptions options;
  options.max_volume = 0.01;
  std::string e = error_of([&] { tetrahedralize(box.vertices, box.faces, box.markers, "coarse", options); });
  EXPECT_NE(e.find("with its surface preserved (-Y)"), std::string::npos) << e;
  // Without -Y TetGen may refine the surface, and the mesh is fine.
  options.preserve_surface = false;
  TetMesh m = tetrahedralize(box.vertices, box.faces, box.markers, "coarse", options).mesh;
  EXPECT_GT(m.tets.rows(), 100);
  EXPECT_NEAR(mesh_volume(m), 1.0, 1e-12);
  for (Eigen::Index f = 0; f < m.face_triangles.size(); ++f) EXPECT_GE(m.face_triangles(f), 0);
}

TEST(FemMeshing, TetgenFailureCarriesItsMessage) {
  // Debian's tetgen prints its diagnosis on block-buffered stdout and then aborts, which loses
  // the text on a pipe. A stand-in doing the same (a C program's printf, then abort) must still
  // have its diagnosis, without the progress lines, reach the user.
  pipe_test::TempDir dir;
  TetgenOptions options = stand_in_tetgen(dir.path(),
                                          "#!/usr/bin/python3\nimport os, sys\n"
                                          "sys.stdout.write('Opening mesh.smesh.\\nDelaunizing vertices...\\n"
                                          "Error:  Invalid PLC.\\n  Two segments (6, 5) and (2, 1) intersect.\\n')\n"
                                          "os.abort()\n");
  Surface a = box_surface({0, 0, 0}, {1, 1, 1}, {2, 2, 2});
  std::string e = error_of([&] { tetrahedralize(a.vertices, a.faces, a.markers, "box", options); });
  EXPECT_NE(e.find("TetGen (-pzY) failed on 'box': Invalid PLC. Two segments (6, 5) and (2, 1) intersect."),
            std::string::npos)
      << e;
  EXPECT_EQ(e.find("Delaunizing"), std::string::npos) << e;
  options.executable = "no-such-tetgen";
  e = error_of([&] { tetrahedralize(a.vertices, a.faces, a.markers, "box", options); });
  EXPECT_NE(e.find("is not on PATH"), std::string::npos) << e;
}

TEST(FemMeshing, TetgenPathWithShellSyntaxIsOnlyAPath) {
  // TetGen starts from an argument vector: a path full of shell syntax names the program, no more.
  pipe_test::TempDir dir;
  const std::filesystem::path tetgen = pipeline::find_program("tetgen");
  ASSERT_FALSE(tetgen.empty()) << "tetgen is not on PATH (Debian package 'tetgen')";
  const auto hostile = dir / "tet'$(touch injected)'gen";
  std::filesystem::create_symlink(tetgen, hostile);
  Surface a = box_surface({0, 0, 0}, {1, 1, 1}, {2, 2, 2});
  TetgenOptions options;
  options.executable = hostile.string();
  const TetMesh m = tetrahedralize(a.vertices, a.faces, a.markers, "box", options).mesh;
  EXPECT_GT(m.tets.rows(), 0);
  for (const auto& where : {dir.path(), std::filesystem::current_path()}) EXPECT_FALSE(std::filesystem::exists(where / "injected")) << where;
}

TEST(FemMeshing, SilentTetgenFailureGivesItsExitStatusAndLastLines) {
  // A TetGen that fails without a diagnosis used to be reported as "no message".
  pipe_test::TempDir dir;
  const TetgenOptions options =
      stand_in_tetgen(dir.path(), "#!/bin/sh\necho 'Opening mesh.smesh.'\necho 'Delaunizing vertices...'\nexit 3\n");
  Surface a = box_surface({0, 0, 0}, {1, 1, 1}, {2, 2, 2});
  const std::string e = error_of([&] { tetrahedralize(a.vertices, a.faces, a.markers, "box", options); });
  EXPECT_NE(e.find("TetGen (-pzY) failed on 'box': Opening mesh.smesh.\nDelaunizing vertices... (exit status 3)"), std::string::npos)
      << e;
  EXPECT_EQ(e.find("no message"), std::string::npos) << e;
}

}  // namespace
}  // namespace pipeline::fem
