// A replay page: one self-contained HTML file that plays an animated 3-D scene in a browser,
// opened from disk with no network (three.js from Debian's libjs-three is inlined with its
// licence). Stages fill a generic Scene (meshes with a pose per frame, optional per-vertex
// values per frame drawn as colour, arrows per frame, labelled segments on a timeline) and write
// it into their artifact directory (ctx.artifacts()); the run report links the page.
//
// The page has play/pause, a scrub slider with the current time, the segments coloured and
// labelled under it, orbit (left drag), zoom (wheel) and pan (right drag), and a legend of the
// value colour scale and the arrow scale. `page.html#t=2.5` opens it paused at 2.5 s.
#pragma once

#include <Eigen/Core>

#include <filesystem>
#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {
namespace scene {

// A rigid body's surface. `poses` holds one row per frame of the scene (or a single row for a
// body that does not move): x y z (m) qw qx qy qz (unit quaternion), body to world.
struct Mesh {
  std::string name;
  Eigen::MatrixX3d vertices;  // metres, the body's own frame
  Eigen::MatrixX3i faces;     // vertex indices, counter-clockwise seen from outside
  std::string colour = "#b0b0b0";
  double opacity = 1;
  Eigen::MatrixXd poses;
  // Empty, or frames x vertices: a value per vertex and frame (a force in N, say), drawn on the
  // scene's colour scale instead of `colour`. Negative values draw as zero.
  Eigen::MatrixXd values;
};

// Arrows of one kind (the glove's sensor forces, the wrist force): per frame n arrows, row f of
// `origins` holding x y z (m, world) of each and row f of `vectors` each one's vector in the
// scene's arrow unit. An arrow of zero length is hidden.
struct Arrows {
  std::string name;
  std::string colour = "#d62728";
  Eigen::MatrixXd origins, vectors;  // frames x 3n
};

struct Segment {
  std::string label;
  double begin = 0, end = 0;  // seconds on the scene's clock, begin < end
};

struct Scene {
  std::string title;
  std::vector<std::string> notes;  // short lines under the title (source, units, caveats)
  Eigen::VectorXd time;            // seconds, strictly increasing, one per frame
  std::vector<Mesh> meshes;
  std::vector<Arrows> arrows;
  std::vector<Segment> segments;
  std::string value_label = "force";  // what the vertex colours show, with its unit
  std::string value_unit = "N";
  double value_max = 0;               // top of the colour scale; 0: the largest value of the scene
  // Meshes (by name) the camera frames over the whole replay, with room around them; empty: all.
  std::vector<std::string> focus;
  std::string arrow_unit = "N";
  double arrow_scale = 0.005;         // metres of arrow per arrow unit
  // Frames kept per second at most: a page replays at screen rate, not at the recording's, and
  // stays small (every later frame within 1/max_rate s of a kept one is dropped).
  double max_rate = 30;
};

// Where the page's library comes from: Debian's libjs-three (scripts/setup.sh installs it).
struct Library {
  std::filesystem::path three = "/usr/share/javascript/three/three.min.js";
  std::filesystem::path orbit_controls = "/usr/share/javascript/three/examples/js/controls/OrbitControls.js";
  std::filesystem::path licence = "/usr/share/doc/libjs-three/copyright";
};

// Writes the page (atomically). Throws pipeline::Error naming the field of bad input (a mesh or
// arrow set whose frame count is not the scene's, a non-finite pose, time that does not
// increase, a face index out of range, an empty segment) and the file and package of a missing
// library.
void write_page(const std::filesystem::path& file, const Scene& scene, const Library& library = {});

// Geometry for scenes without meshes of their own: a box centred on the origin, and a closed
// cylinder along z from z0 to z1.
struct Geometry {
  Eigen::MatrixX3d vertices;
  Eigen::MatrixX3i faces;
};
Geometry box(double x, double y, double z);
Geometry cylinder(double radius, double z0, double z1, int segments = 24);

// A pose row (x y z qw qx qy qz) from a position and a rotation.
Eigen::Matrix<double, 1, 7> pose_row(const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation);

}  // namespace scene
}  // namespace v0
}  // namespace pipeline
