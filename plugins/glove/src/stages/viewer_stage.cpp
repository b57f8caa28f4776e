#include "stages/viewer_stage.h"

#include "demo_scene.h"
#include "pose_param.h"
#include "recording_lookup.h"

#include <pipe/scene_page.h>

#include <fmt/format.h>

namespace pipeline::glove {

void Viewer::run(Context& ctx) const {
  auto demos = ctx.get(demonstrations);
  if (demos->demos.empty()) throw Error("input 'demonstrations': no demonstrations");
  const Demonstration* d = &demos->demos.front();
  if (!ctx.param(demo).empty()) d = &find_series(demos->demos, ctx.param(demo), "demonstrations");
  auto hand_poses = ctx.get(poses);
  auto hand_forces = ctx.get(forces);
  auto lid_mesh = ctx.get(lid);
  std::shared_ptr<const TriangleMesh> body_mesh;
  if (ctx.has(body)) body_mesh = ctx.get(body);
  std::shared_ptr<const VertexForces> projected;
  if (ctx.has(vertex_forces)) projected = ctx.get(vertex_forces);
  const HandModel model = load_hand_model(ctx.param(hand));

  DemoSceneInputs in;
  in.demo = d;
  in.poses = &find_series(hand_poses->recordings, d->id, "poses");
  in.forces = &find_series(hand_forces->recordings, d->id, "forces");
  in.lid_forces = projected.get();
  in.lid = lid_mesh.get();
  in.body = body_mesh.get();
  in.hand = &model;
  in.wrist = ctx.param(wrist);
  in.lid_body = ctx.param(object);
  in.bottle_body = ctx.param(bottle);
  in.wrist_body_in_palm = pose_param(ctx.param(wrist_body_in_palm), "wrist_body_in_palm");
  in.mesh_in_object = pose_param(ctx.param(mesh_in_object), "mesh_in_object");
  const scene::Scene s = demo_scene(in);
  const auto file = ctx.artifacts() / "viewer.html";
  scene::write_page(file, s);
  ctx.log().info("replay of demonstration '{}': {} frames, {} segments -> {}", d->id, s.time.size(), s.segments.size(), file.string());
  ctx.set(page, Path(file));
}

}  // namespace pipeline::glove
