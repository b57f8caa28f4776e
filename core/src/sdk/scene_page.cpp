#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/plot.h>
#include <pipe/scene_page.h>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace pipeline {
inline namespace v0 {
namespace scene {

namespace fs = std::filesystem;

namespace {

// The page's code; the data and the library are put in at write time.
#include "scene_page_js.inc"

std::string read_library(const fs::path& file) {
  if (!fs::is_regular_file(file))
    throw Error(fmt::format("replay page: {} not found: it comes from the Debian package libjs-three "
                            "(scripts/setup.sh installs it)",
                            file.string()));
  return io::read_file(file);
}

// The licence goes into a /* */ comment: nothing in it may end the comment or the script.
std::string comment_safe(std::string text) {
  for (const std::string& bad : {std::string("*/"), std::string("</")})
    for (size_t at = text.find(bad); at != std::string::npos; at = text.find(bad, at + 2)) text.insert(at + 1, " ");
  return text;
}

// Library code goes in verbatim; code that would end its <script> element early is refused.
const std::string& script_safe(const std::string& code, const fs::path& file) {
  std::string lower = code;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower.find("</script") != std::string::npos)
    throw Error(fmt::format("replay page: {} contains \"</script\" and cannot be inlined", file.string()));
  return code;
}

// A number rounded to `decimals` places, as JSON (shortest form; -0 as 0).
double rounded(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  const double r = std::round(v * scale) / scale;
  return r == 0 ? 0.0 : r;
}

// Frames kept: the first, then each one at least 1/max_rate s after the last kept, and the last.
std::vector<Eigen::Index> kept_frames(const Eigen::VectorXd& time, double max_rate) {
  std::vector<Eigen::Index> kept;
  const double step = max_rate > 0 ? 1.0 / max_rate : 0.0;
  for (Eigen::Index f = 0; f < time.size(); ++f)
    if (kept.empty() || time(f) - time(kept.back()) >= step - 1e-9) kept.push_back(f);
  if (kept.back() != time.size() - 1) kept.push_back(time.size() - 1);
  return kept;
}

void check_finite(const Eigen::MatrixXd& m, const std::string& field) {
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      if (!std::isfinite(m(r, c))) throw Error(fmt::format("{}: frame {} column {} is not finite ({})", field, r, c, m(r, c)));
}

void check_frames(const Eigen::MatrixXd& m, Eigen::Index frames, Eigen::Index cols, const std::string& field,
                  bool one_row_allowed) {
  if (m.rows() != frames && !(one_row_allowed && m.rows() == 1))
    throw Error(fmt::format("{}: {} rows, the scene has {} frames{}", field, m.rows(), frames, one_row_allowed ? " (or 1 for a fixed body)" : ""));
  if (cols >= 0 && m.cols() != cols) throw Error(fmt::format("{}: {} columns, expected {}", field, m.cols(), cols));
  check_finite(m, field);
}

void check_scene(const Scene& s) {
  const Eigen::Index n = s.time.size();
  if (n == 0) throw Error("scene 'time': no frames");
  check_finite(s.time, "scene 'time'");
  for (Eigen::Index f = 1; f < n; ++f)
    if (!(s.time(f) > s.time(f - 1)))
      throw Error(fmt::format("scene 'time': frame {} ({} s) does not come after frame {} ({} s)", f, s.time(f), f - 1, s.time(f - 1)));
  for (const Mesh& m : s.meshes) {
    const std::string field = fmt::format("mesh '{}'", m.name);
    if (m.vertices.rows() == 0 || m.faces.rows() == 0) throw Error(field + ": no vertices or no faces");
    check_finite(m.vertices, field + " vertices");
    if (m.faces.minCoeff() < 0 || m.faces.maxCoeff() >= m.vertices.rows())
      throw Error(fmt::format("{} faces: an index outside 0..{}", field, m.vertices.rows() - 1));
    check_frames(m.poses, n, 7, field + " poses", true);
    for (Eigen::Index f = 0; f < m.poses.rows(); ++f)
      if (std::abs(m.poses.row(f).tail<4>().norm() - 1) > 1e-3)
        throw Error(fmt::format("{} poses: frame {} has no unit quaternion (norm {})", field, f, m.poses.row(f).tail<4>().norm()));
    if (m.values.size()) check_frames(m.values, n, m.vertices.rows(), field + " values", false);
    if (!(m.opacity > 0 && m.opacity <= 1)) throw Error(fmt::format("{} opacity: {} is not in (0, 1]", field, m.opacity));
  }
  for (const Arrows& a : s.arrows) {
    const std::string field = fmt::format("arrows '{}'", a.name);
    check_frames(a.origins, n, -1, field + " origins", false);
    check_frames(a.vectors, n, a.origins.cols(), field + " vectors", false);
    if (a.origins.cols() % 3) throw Error(fmt::format("{} origins: {} columns is not 3 per arrow", field, a.origins.cols()));
  }
  for (const Segment& g : s.segments)
    if (!(std::isfinite(g.begin) && std::isfinite(g.end) && g.begin < g.end))
      throw Error(fmt::format("segment '{}': begins at {} s, ends at {} s", g.label, g.begin, g.end));
  for (const std::string& name : s.focus)
    if (std::none_of(s.meshes.begin(), s.meshes.end(), [&](const Mesh& m) { return m.name == name; }))
      throw Error(fmt::format("scene 'focus': no mesh '{}'", name));
  if (!(s.arrow_scale > 0 && std::isfinite(s.arrow_scale))) throw Error(fmt::format("scene 'arrow_scale': {} is not positive", s.arrow_scale));
  if (!(s.value_max >= 0 && std::isfinite(s.value_max))) throw Error(fmt::format("scene 'value_max': {} is negative", s.value_max));
}

nlohmann::json rows(const Eigen::MatrixXd& m, const std::vector<Eigen::Index>& frames, int decimals) {
  nlohmann::json out = nlohmann::json::array();
  for (const Eigen::Index f : frames)
    for (Eigen::Index c = 0; c < m.cols(); ++c) out.push_back(rounded(m(f, c), decimals));
  return out;
}

// Vertex values as one character a value, 64 levels of the scale (A = 0 ... / = the top, the
// base64 alphabet): a lid of 800 vertices costs 800 bytes a frame, and 64 steps of the colour
// ramp are finer than the eye tells apart.
constexpr char kLevels[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

// The scene as the page reads it: flat arrays of the kept frames. Positions to 0.1 mm,
// quaternions to 1e-4, arrow vectors to 1e-3 of their unit, vertex values to 1/63 of the scale.
nlohmann::json scene_json(const Scene& s) {
  const std::vector<Eigen::Index> frames = kept_frames(s.time, s.max_rate);
  double top = s.value_max;
  if (top == 0)
    for (const Mesh& m : s.meshes)
      if (m.values.size()) top = std::max(top, m.values.maxCoeff());
  nlohmann::json j;
  j["title"] = s.title;
  j["notes"] = s.notes;
  nlohmann::json time = nlohmann::json::array();
  for (const Eigen::Index f : frames) time.push_back(rounded(s.time(f), 3));
  j["time"] = time;
  j["value"] = {{"label", s.value_label}, {"unit", s.value_unit}, {"max", top}};
  j["arrow"] = {{"unit", s.arrow_unit}, {"scale", s.arrow_scale}};
  j["focus"] = s.focus;
  j["meshes"] = nlohmann::json::array();
  for (const Mesh& m : s.meshes) {
    nlohmann::json jm;
    jm["name"] = m.name;
    jm["colour"] = m.colour;
    jm["opacity"] = m.opacity;
    nlohmann::json vertices = nlohmann::json::array();
    for (Eigen::Index r = 0; r < m.vertices.rows(); ++r)
      for (int c = 0; c < 3; ++c) vertices.push_back(rounded(m.vertices(r, c), 5));
    jm["vertices"] = vertices;
    nlohmann::json faces = nlohmann::json::array();
    for (Eigen::Index r = 0; r < m.faces.rows(); ++r)
      for (int c = 0; c < 3; ++c) faces.push_back(m.faces(r, c));
    jm["faces"] = faces;
    jm["poses"] = m.poses.rows() == 1 ? rows(m.poses, {0}, 4) : rows(m.poses, frames, 4);
    if (m.values.size()) {
      std::string levels;
      levels.reserve(frames.size() * static_cast<size_t>(m.values.cols()));
      for (const Eigen::Index f : frames)
        for (Eigen::Index c = 0; c < m.values.cols(); ++c)
          levels += kLevels[top > 0 ? std::lround(std::clamp(m.values(f, c) / top, 0.0, 1.0) * 63) : 0];
      jm["values"] = levels;
    }
    j["meshes"].push_back(jm);
  }
  j["arrows"] = nlohmann::json::array();
  for (const Arrows& a : s.arrows) {
    // A hidden arrow (a sensor that reads nothing) needs no origin: 0 is the shortest number.
    Eigen::MatrixXd origins = a.origins;
    for (Eigen::Index f = 0; f < origins.rows(); ++f)
      for (Eigen::Index k = 0; k < origins.cols(); k += 3)
        if (a.vectors.row(f).segment<3>(k).cwiseAbs().maxCoeff() < 5e-4) origins.row(f).segment<3>(k).setZero();
    j["arrows"].push_back({{"name", a.name}, {"colour", a.colour}, {"count", a.origins.cols() / 3},
                           {"origins", rows(origins, frames, 4)}, {"vectors", rows(a.vectors, frames, 3)}});
  }
  j["segments"] = nlohmann::json::array();
  for (size_t i = 0; i < s.segments.size(); ++i) {
    const Segment& g = s.segments[i];
    j["segments"].push_back({{"label", g.label}, {"begin", g.begin}, {"end", g.end}, {"colour", plot::palette(i)}});
  }
  return j;
}

}  // namespace

void write_page(const fs::path& file, const Scene& scene, const Library& library) {
  check_scene(scene);
  const std::string three = read_library(library.three), controls = read_library(library.orbit_controls);
  const std::string licence = read_library(library.licence);
  // JSON inside <script>: no "</" may end the element early.
  std::string data = scene_json(scene).dump();
  for (size_t at = data.find('<'); at != std::string::npos; at = data.find('<', at)) data.replace(at, 1, "\\u003c");
  std::string page;
  page.reserve(three.size() + controls.size() + data.size() + 20000);
  page += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n";
  page += "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; script-src 'unsafe-inline'; "
          "style-src 'unsafe-inline'; img-src data: blob:\">\n";
  page += fmt::format("<title>{}</title>\n<style>{}</style>\n</head><body>\n", plot::xml_escape(scene.title), kStyle);
  page += kBody;
  page += "<script type=\"application/json\" id=\"scene\">" + data + "</script>\n";
  page += "<script>\n/* three.js r111 and its OrbitControls, from Debian's libjs-three (" + library.three.string() + ", " +
          library.orbit_controls.string() + "), inlined so the page needs no network.\n" + comment_safe(licence) + "\n*/\n";
  page += "/* pipe: library begins */\n" + script_safe(three, library.three) + "\n" + script_safe(controls, library.orbit_controls) +
          "\n/* pipe: library ends */\n</script>\n";
  page += std::string("<script>\n") + kScript + "</script>\n</body></html>\n";
  io::write_file_atomic(file, page);
}

Geometry box(double x, double y, double z) {
  Geometry g;
  g.vertices.resize(8, 3);
  for (int i = 0; i < 8; ++i) g.vertices.row(i) << (i & 1 ? 0.5 : -0.5) * x, (i & 2 ? 0.5 : -0.5) * y, (i & 4 ? 0.5 : -0.5) * z;
  g.faces.resize(12, 3);
  g.faces << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5;
  return g;
}

Geometry cylinder(double radius, double z0, double z1, int segments) {
  if (segments < 3) throw Error(fmt::format("cylinder: {} segments, at least 3", segments));
  Geometry g;
  g.vertices.resize(2 * segments + 2, 3);
  for (int i = 0; i < segments; ++i) {
    const double a = 2 * M_PI * i / segments;
    g.vertices.row(i) << radius * std::cos(a), radius * std::sin(a), z0;
    g.vertices.row(segments + i) << radius * std::cos(a), radius * std::sin(a), z1;
  }
  const int bottom = 2 * segments, top = bottom + 1;
  g.vertices.row(bottom) << 0, 0, z0;
  g.vertices.row(top) << 0, 0, z1;
  g.faces.resize(4 * segments, 3);
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    g.faces.row(4 * i) << i, j, segments + j;
    g.faces.row(4 * i + 1) << i, segments + j, segments + i;
    g.faces.row(4 * i + 2) << bottom, j, i;
    g.faces.row(4 * i + 3) << top, segments + i, segments + j;
  }
  return g;
}

Eigen::Matrix<double, 1, 7> pose_row(const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation) {
  const Eigen::Quaterniond q(rotation);
  Eigen::Matrix<double, 1, 7> row;
  row << position.x(), position.y(), position.z(), q.w(), q.x(), q.y(), q.z();
  return row;
}

}  // namespace scene
}  // namespace v0
}  // namespace pipeline
