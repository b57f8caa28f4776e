#include "primitives_stage.h"

#include "primitives.h"

#include <pipe/plot.h>
#include <pipe/yaml.h>

#include <yaml-cpp/yaml.h>

namespace pipeline::fem {

namespace {

double gripper_stroke(const std::filesystem::path& robot) {
  if (robot.empty()) return 0.085;
  try {
    YAML::Node root = io::read_yaml(robot);
    YAML::Node stroke = root["grippers"]["robotiq_2f85"]["stroke"];
    if (!stroke) throw Error(fmt::format("{}: no grippers.robotiq_2f85.stroke", robot.string()));
    return stroke.as<double>();
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("{}: {}", robot.string(), e.what()));
  }
}

}  // namespace

void SimulatePrimitivesStage::run(Context& ctx) const {
  const auto object = ctx.get(mesh);
  Eigen::MatrixX3i surface_faces;
  if (ctx.has(surface)) {
    const auto s = ctx.get(surface);
    if (s->vertices.rows() != object->surface_vertex_count ||
        (s->vertices.rows() > 0 && s->vertices != object->vertices.topRows(s->vertices.rows())))
      throw Error(fmt::format("input 'surface' ('{}') is not the surface mesh '{}' was made from", s->name, object->name));
    surface_faces = s->faces;
  }
  PrimitiveSetup setup;
  setup.gripper.stroke = gripper_stroke(ctx.param(robot));
  setup.gripper.pad_width = ctx.param(pad_width);
  setup.gripper.pad_length = ctx.param(pad_length);
  setup.gripper.pad_thickness = ctx.param(pad_thickness);
  setup.gripper.palm = ctx.param(palm);
  setup.young_modulus = ctx.param(young_modulus);
  setup.poisson_ratio = ctx.param(poisson_ratio);
  setup.density = ctx.param(density);
  setup.grip_height = ctx.param(grip_height);
  setup.squeeze = ctx.param(squeeze);
  setup.base_band = ctx.param(base_band);
  if (ctx.param(base) == "lid_mechanism") {
    if (!ctx.has(world))
      throw Error("base lid_mechanism needs input 'world' (baxter.world), which has the bottle's lid mechanism");
    const BottleSpec& b = ctx.get(world)->bottle(ctx.param(bottle));
    if (b.lock != LockType::PushAndTwist)
      throw Error(fmt::format("base lid_mechanism: bottle '{}' has no push-to-open lid (its lock is {})", b.id(),
                              lock_type_name(b.lock)));
    setup.lid_mechanism = LidMechanism{b.lid_stiffness, b.lid_travel, b.thread_torque};
  }
  setup.translation_step = ctx.param(translation_step);
  setup.rotation_step = ctx.param(rotation_step);
  setup.turns_from_press = ctx.param(turns_from_press);
  setup.gripper_step = ctx.param(gripper_step);
  setup.arm_stiffness = ctx.param(arm_stiffness);
  setup.compliance_tolerance = ctx.param(compliance_tolerance);
  setup.max_compliance_solves = ctx.param(max_compliance_solves);
  setup.steps = ctx.param(steps);
  setup.voxel_size = ctx.param(voxel_size);
  setup.contact.dhat = ctx.param(dhat);
  setup.contact.friction = ctx.param(friction);
  setup.contact.slip_threshold = ctx.param(slip_threshold);
  setup.contact.contact_spacing = ctx.param(contact_spacing);
  setup.contact.coulomb_tolerance = ctx.param(coulomb_tolerance);
  setup.contact.max_lagged_updates = ctx.param(max_lagged_updates);
  setup.contact.newton.relative_tolerance = ctx.param(relative_tolerance);
  setup.contact.newton.max_iterations = ctx.param(max_iterations);
  setup.contact.newton.krylov_iterations = ctx.param(krylov_iterations);
  setup.contact.newton.check_cancelled = [&ctx] { ctx.check_cancelled(); };
  setup.threads = ctx.threads();

  std::vector<PrimitiveStats> stats;
  PrimitiveForces result = simulate_primitives(
      *object, surface_faces, setup,
      [&ctx](size_t done, size_t total) {
        ctx.progress(static_cast<double>(done) / static_cast<double>(total), fmt::format("primitive {} of {}", done, total));
      },
      &stats);
  if (!stats.empty())
    ctx.log().info("grasp: total force ({:.3g}, {:.3g}, {:.3g}) N after the arm's spring let the gripper rise {:.3g} mm",
                   stats[0].grasp_force.x(), stats[0].grasp_force.y(), stats[0].grasp_force.z(), 1e3 * stats[0].grasp_lift);
  for (size_t i = 0; i < result.primitives.size(); ++i) {
    const PrimitiveForce& p = result.primitives[i];
    const StepStats& s = stats[i].contact;
    // A vertex carries load when its force is at least a millinewton.
    const auto loaded = (p.magnitude.array() >= 1e-3).count();
    ctx.log().info("{} ({}): total force ({:.3g}, {:.3g}, {:.3g}) N, torque ({:.3g}, {:.3g}, {:.3g}) N m; {} of {} "
                   "surface vertices loaded; {}; {} Newton iterations, {} friction solves in {} substeps, Coulomb excess "
                   "{:.2g} (tolerance {:.2g})",
                   p.primitive, p.description, p.total_force.x(), p.total_force.y(), p.total_force.z(), p.total_torque.x(),
                   p.total_torque.y(), p.total_torque.z(), loaded, p.magnitude.size(),
                   stats[i].compliant
                       ? fmt::format("the gripper moved {:.3g} mm of the commanded {:.3g} ({} marches to balance the arm's "
                                     "{:g} N/m)",
                                     1e3 * stats[i].travel, 1e3 * setup.translation_step, stats[i].compliance_solves,
                                     setup.arm_stiffness)
                       : std::string("displacement-controlled"),
                   p.iterations, s.lagged_solves, s.substeps, s.coulomb_excess, setup.contact.coulomb_tolerance);
    if (setup.lid_mechanism)
      ctx.log().info("{}: the lid's mount holds it with ({:.3g}, {:.3g}, {:.3g}) N and {:.3g} N m about its axis, its base "
                     "{:.3g} mm down (grasp: {:.3g} N, {:.3g} mm)",
                     p.primitive, stats[i].support.force.x(), stats[i].support.force.y(), stats[i].support.force.z(),
                     stats[i].support.torque, 1e3 * stats[i].support.drop, stats[i].grasp_support.force.z(),
                     1e3 * stats[i].grasp_support.drop);
    if (s.unconverged_friction > 0)
      ctx.log().warn("{}: friction did not meet the Coulomb tolerance in {} of {} substeps within {} solves each", p.primitive,
                     s.unconverged_friction, s.substeps, setup.contact.max_lagged_updates);
    plot::vertex_fields(ctx.artifacts() / (p.primitive + ".svg"),
                        fmt::format("{} ({}): force magnitude per surface vertex (N); total ({:.3g}, {:.3g}, {:.3g}) N",
                                    p.primitive, p.description, p.total_force.x(), p.total_force.y(), p.total_force.z()),
                        result.vertices, {{p.primitive, p.magnitude}}, "N");
  }
  ctx.set(forces, std::move(result));
}

}  // namespace pipeline::fem
