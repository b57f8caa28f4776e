#include "demo_scene.h"

#include "recording_lookup.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <array>
#include <optional>

namespace pipeline::glove {

namespace {

// Drawn thickness of a phalanx (the hand model has lengths only): about an adult's finger.
constexpr double kFingerRadius = 0.008;
// Arrow length per newton: the glove's readings reach about 20 N, drawn 8 cm long.
constexpr double kArrowScale = 0.004;

// The pose of `track` at frame f; an occluded frame holds the nearest tracked one before it (or
// after it, at the start). Throws when the body is never tracked.
class HeldTrack {
 public:
  HeldTrack(const RigidBodyTrack& track, const std::string& recording) : track_(track) {
    for (size_t f = 0; f < track.valid.size(); ++f)
      if (track.valid[f]) {
        first_ = static_cast<Eigen::Index>(f);
        break;
      }
    if (first_ < 0) throw Error(fmt::format("recording '{}': body '{}' is never tracked", recording, track.name));
  }
  Eigen::Isometry3d at(Eigen::Index f) {
    if (track_.valid[static_cast<size_t>(f)]) last_ = f;
    return pose_at(track_, last_ < 0 ? first_ : last_);
  }

 private:
  const RigidBodyTrack& track_;
  Eigen::Index first_ = -1, last_ = -1;
};

scene::Mesh posed_mesh(const std::string& name, const Eigen::MatrixX3d& v, const Eigen::MatrixX3i& faces, const std::string& colour,
                       Eigen::Index frames) {
  scene::Mesh m;
  m.name = name;
  m.vertices = v;
  m.faces = faces;
  m.colour = colour;
  m.poses.resize(frames, 7);
  return m;
}

Eigen::Vector3d link_origin(const HandPoseSeries& p, Eigen::Index frame, int link) {
  return p.link_poses.row(frame).segment<3>(7 * link).transpose();
}
Eigen::Vector3d sensor_position(const HandPoseSeries& p, Eigen::Index frame, int sensor) {
  return p.sensor_positions.row(frame).segment<3>(3 * sensor).transpose();
}

// Each chain's links in GloveLayout::kLinks order, and the sensor on its distal phalanx (the
// firmware's finger sensors: per finger proximal, then distal).
struct ChainLinks {
  std::vector<int> links;
  int distal_sensor;
};
const std::array<ChainLinks, 5> kChains = {{{{1, 2}, 1}, {{3, 4, 5}, 3}, {{6, 7, 8}, 5}, {{9, 10, 11}, 7}, {{12, 13, 14}, 9}}};

// A phalanx's segment in the palm frame: from its joint to the next one, the distal phalanx to
// its tip (its sensor sits at its middle, on its axis: hand_model.cpp).
std::pair<Eigen::Vector3d, Eigen::Vector3d> phalanx(const HandPoseSeries& p, Eigen::Index frame, const ChainLinks& c, size_t k) {
  const Eigen::Vector3d a = link_origin(p, frame, c.links[k]);
  if (k + 1 < c.links.size()) return {a, link_origin(p, frame, c.links[k + 1])};
  return {a, a + 2 * (sensor_position(p, frame, c.distal_sensor) - a)};
}

}  // namespace

scene::Scene demo_scene(const DemoSceneInputs& in) {
  const Demonstration& d = *in.demo;
  const HandPoseSeries& ps = *in.poses;
  const HandForceSeries& fs = *in.forces;
  const Eigen::Index n = d.glove.time.size();
  if (n == 0) throw Error(fmt::format("demonstration '{}' has no frames", d.id));
  const Eigen::Index po = offset_of(ps.time, d.glove.time(0), "poses", d.id);
  const Eigen::Index fo = offset_of(fs.time, d.glove.time(0), "forces", d.id);
  if (po + n > ps.time.size() || fo + n > fs.time.size())
    throw Error(fmt::format("recording '{}': forces or poses are shorter than the demonstration", d.id));
  const VertexForceSeries* projected = nullptr;
  if (in.lid_forces) {
    for (const VertexForceSeries& v : in.lid_forces->demos)
      if (v.demo_id == d.id) projected = &v;
    if (!projected) throw Error(fmt::format("input 'vertex_forces' has no demonstration '{}'", d.id));
    if (in.lid_forces->vertices.rows() != in.lid->vertices.rows())
      throw Error(fmt::format("input 'vertex_forces' is on mesh '{}' of {} vertices, input 'lid' has {}", in.lid_forces->mesh_name,
                              in.lid_forces->vertices.rows(), in.lid->vertices.rows()));
    if (projected->magnitude.rows() != n)
      throw Error(fmt::format("input 'vertex_forces': demonstration '{}' has {} frames, the demonstration {}", d.id,
                              projected->magnitude.rows(), n));
  }
  HeldTrack wrist(d.mocap.body(in.wrist), d.id), lid_track(d.mocap.body(in.lid_body), d.id);
  std::optional<HeldTrack> bottle;
  if (in.body) bottle.emplace(d.mocap.body(in.bottle_body), d.id);

  scene::Scene s;
  s.title = fmt::format("demonstration {}", d.id);
  s.notes.push_back(fmt::format("{}{}{}; the hand from glove.hand_pose placed by the '{}' body, the lid by '{}'{}.",
                                d.bottle.empty() ? "bottle unknown" : d.bottle, d.strategy.empty() ? "" : ", ", d.strategy,
                                in.wrist, in.lid_body, in.body ? fmt::format(", the bottle by '{}'", in.bottle_body) : ""));
  s.notes.push_back("Arrows: each glove sensor's force along its palmar normal. Lid colour: the forces projected onto "
                    "its vertices (mirroring paper, eq. 1). Occluded bodies hold their last tracked pose. Fingers "
                    "drawn 16 mm thick.");
  s.time = d.glove.time;
  s.value_label = "force on the lid";
  s.arrow_scale = kArrowScale;

  const HandModel& hand = *in.hand;
  const scene::Geometry palm_shape = scene::box(hand.palm_length, hand.palm_width, hand.palm_height);
  scene::Mesh palm = posed_mesh("hand", palm_shape.vertices, palm_shape.faces, "#e3b28f", n);
  std::vector<scene::Mesh> phalanges;
  for (const ChainLinks& c : kChains)
    for (size_t k = 0; k < c.links.size(); ++k) {
      const auto [a, b] = phalanx(ps, po, c, k);
      const scene::Geometry g = scene::cylinder(kFingerRadius, 0, (b - a).norm(), 12);
      phalanges.push_back(posed_mesh("hand", g.vertices, g.faces, "#e3b28f", n));
    }
  scene::Mesh lid = posed_mesh("lid", in.lid->vertices, in.lid->faces, "#dddddd", n);
  if (projected) lid.values = projected->magnitude;
  scene::Mesh body;
  if (in.body) {
    body = posed_mesh("bottle", in.body->vertices, in.body->faces, "#8fb3d9", n);
    body.opacity = 0.6;
  }
  scene::Arrows arrows{"glove sensor forces", "#d62728", Eigen::MatrixXd(n, 3 * GloveLayout::kForceSensors),
                       Eigen::MatrixXd(n, 3 * GloveLayout::kForceSensors)};

  const Eigen::Isometry3d body_from_palm = in.wrist_body_in_palm.inverse();
  for (Eigen::Index f = 0; f < n; ++f) {
    const Eigen::Isometry3d world_from_palm = wrist.at(f) * body_from_palm;
    const Eigen::Matrix3d r = world_from_palm.linear();
    palm.poses.row(f) = scene::pose_row(world_from_palm.translation(), r);
    size_t next = 0;
    for (const ChainLinks& c : kChains)
      for (size_t k = 0; k < c.links.size(); ++k) {
        const auto [a, b] = phalanx(ps, po + f, c, k);
        const Eigen::Matrix3d along = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), b - a).toRotationMatrix();
        phalanges[next++].poses.row(f) = scene::pose_row(world_from_palm * a, r * along);
      }
    for (int k = 0; k < GloveLayout::kForceSensors; ++k) {
      arrows.origins.row(f).segment<3>(3 * k) = (world_from_palm * sensor_position(ps, po + f, k)).transpose();
      arrows.vectors.row(f).segment<3>(3 * k) =
          (fs.force(fo + f, k) * (r * ps.sensor_normals.row(po + f).segment<3>(3 * k).transpose())).transpose();
    }
    const Eigen::Isometry3d world_from_lid = lid_track.at(f) * in.mesh_in_object;
    lid.poses.row(f) = scene::pose_row(world_from_lid.translation(), world_from_lid.linear());
    if (bottle) {
      const Eigen::Isometry3d b = bottle->at(f);
      body.poses.row(f) = scene::pose_row(b.translation(), b.linear());
    }
  }
  s.meshes.push_back(std::move(palm));
  for (scene::Mesh& m : phalanges) s.meshes.push_back(std::move(m));
  s.meshes.push_back(std::move(lid));
  if (in.body) s.meshes.push_back(std::move(body));
  s.arrows.push_back(std::move(arrows));
  // The hand travels far on its approach: the camera frames the bottle, with room for the hand.
  s.focus = {"lid"};
  if (in.body) s.focus.push_back("bottle");
  for (const ActionSegment& g : d.segments) s.segments.push_back({g.action, g.t_begin, g.t_end});
  return s;
}

}  // namespace pipeline::glove
