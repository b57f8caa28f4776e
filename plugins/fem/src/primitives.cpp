#include "primitives.h"

#include "boundary.h"
#include "level_set.h"
#include "series_spring.h"
#include "shapes.h"

#include <pipe/blas_threads.h>
#include <pipe/error.h>
#include <pipe/parallel.h>

#include <fmt/format.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <set>

namespace pipeline::fem {

std::vector<PrimitiveMotion> primitive_dictionary(const PrimitiveSetup& s) {
  const double t = s.translation_step, r = s.rotation_step, g = s.gripper_step;
  const double mm = 1e3, deg = 180 / std::acos(-1.0);
  std::vector<PrimitiveMotion> out;
  const char* axes[] = {"x", "y", "z"};
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {+1, -1}) {
      PrimitiveMotion m;
      m.name = fmt::format("a{}", out.size() + 1);
      m.description = fmt::format("move {}{} {:g} mm", sign > 0 ? "+" : "-", axes[axis], t * mm);
      m.translation(axis) = sign * t;
      out.push_back(m);
    }
  // The press a turn starts from is part of the primitive, so its description says so.
  const std::string press = s.turns_from_press ? fmt::format("press {:g} mm, then ", t * mm) : "";
  out.push_back({"a7", fmt::format("{}rotate clockwise {:g} deg", press, r * deg), Eigen::Vector3d::Zero(), -r, 0});
  out.push_back({"a8", fmt::format("{}rotate counter-clockwise {:g} deg", press, r * deg), Eigen::Vector3d::Zero(), r, 0});
  out.push_back({"a9", fmt::format("open gripper {:g} mm", 2 * g * mm), Eigen::Vector3d::Zero(), 0, 2 * g});
  out.push_back({"a10", fmt::format("close gripper {:g} mm", 2 * g * mm), Eigen::Vector3d::Zero(), 0, -2 * g});
  return out;
}

namespace {

// The tool frame in the object frame and the opening define the poses of the pads and the palm.
struct GripperState {
  Eigen::Matrix3d rotation;    // object <- tool
  Eigen::Vector3d origin;      // tool origin: between the pads, at their centre height
  double opening = 0;          // m, between the pads' inner faces
  double palm_height = 0;      // m from the tool origin to the palm's centre, against tool z
};

std::vector<RigidPose> gripper_poses(const GripperState& g, const ParallelGripper& gripper) {
  std::vector<RigidPose> poses;
  for (int side : {+1, -1}) {
    RigidPose p;
    p.rotation = g.rotation;
    p.translation = g.origin + g.rotation * Eigen::Vector3d(side * (g.opening / 2 + gripper.pad_thickness / 2), 0, 0);
    poses.push_back(p);
  }
  if (gripper.palm) poses.push_back({g.rotation, g.origin + g.rotation * Eigen::Vector3d(0, 0, -g.palm_height)});
  return poses;
}

}  // namespace

Eigen::MatrixX3d surface_forces(const TetMesh& mesh, const Eigen::MatrixX3i& surface_faces,
                                const Eigen::VectorXd& forces) {
  const Eigen::Index n = mesh.surface_vertex_count;
  Eigen::MatrixX3d out = Eigen::MatrixX3d::Zero(n, 3);
  for (Eigen::Index v = 0; v < n; ++v) out.row(v) = forces.segment<3>(3 * v).transpose();
  std::set<Eigen::Index> done;
  for (Eigen::Index f = 0; f < mesh.boundary_faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Index v = mesh.boundary_faces(f, k);
      if (v < n || done.count(v)) continue;
      const int tri = mesh.face_triangles.size() > f ? mesh.face_triangles(f) : -1;
      if (tri < 0 || tri >= surface_faces.rows() || (surface_faces.row(tri).array() >= n).any())
        throw Error(fmt::format("mesh '{}': surface vertex {} added by the mesher lies on no known input triangle",
                                mesh.name, v));
      done.insert(v);
      const Eigen::Vector3d a = mesh.vertices.row(surface_faces(tri, 0)), b = mesh.vertices.row(surface_faces(tri, 1)),
                            c = mesh.vertices.row(surface_faces(tri, 2)), p = mesh.vertices.row(v);
      // Barycentric coordinates by areas.
      const Eigen::Vector3d normal = (b - a).cross(c - a);
      const double area = normal.squaredNorm();
      const double wa = (c - b).cross(p - b).dot(normal) / area, wb = (a - c).cross(p - c).dot(normal) / area;
      const double weights[3] = {wa, wb, 1 - wa - wb};
      for (int j = 0; j < 3; ++j) out.row(surface_faces(tri, j)) += weights[j] * forces.segment<3>(3 * v).transpose();
    }
  return out;
}

PrimitiveForces simulate_primitives(const TetMesh& mesh, const Eigen::MatrixX3i& surface_faces,
                                    const PrimitiveSetup& setup, const std::function<void(size_t, size_t)>& report,
                                    std::vector<PrimitiveStats>* stats) {
  if (mesh.surface_vertex_count <= 0)
    throw Error(fmt::format("mesh '{}' does not say which vertices are its surface's; tetrahedralize the surface "
                            "with fem.tetrahedralize",
                            mesh.name));
  if (setup.steps < 1) throw Error("steps must be at least 1");
  if (setup.arm_stiffness < 0) throw Error(fmt::format("arm_stiffness must be >= 0 N/m, got {}", setup.arm_stiffness));
  if (setup.turns_from_press && setup.arm_stiffness > 0)
    throw Error(fmt::format("turns_from_press needs a rigid arm (arm_stiffness 0, got {} N/m): the press the turns "
                            "start from would have to balance the arm's spring first",
                            setup.arm_stiffness));
  for (Eigen::Index f = 0; f < mesh.boundary_faces.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.boundary_faces(f, k) >= mesh.surface_vertex_count && surface_faces.rows() == 0)
        throw Error(fmt::format("mesh '{}' has surface vertices the mesher added; connect its input surface so their "
                                "forces can be mapped to the surface's vertices",
                                mesh.name));
  // One BLAS thread per solve whatever `setup.threads`: the primitives already run one solve per
  // core (OpenBLAS's own pool oversubscribed them: 69 s instead of 25 s on 2 cores), and the
  // forces then do not depend on the thread count.
  const BlasThreads blas(1);
  const ElasticBody body(mesh, NeoHookean::from_young_poisson(setup.young_modulus, setup.poisson_ratio));

  // The object: base fixed, extent at the grasp height.
  const Eigen::Vector3d lo = mesh.vertices.colwise().minCoeff(), hi = mesh.vertices.colwise().maxCoeff();
  const double height = hi.z() - lo.z();
  const double grip = setup.grip_height > 0 ? setup.grip_height : 0.6 * height;
  if (grip > height) throw Error(fmt::format("grip_height {} m exceeds the object's height {} m", grip, height));
  const Eigen::VectorXd weight = gravity_load(body, setup.density, setup.gravity);
  std::vector<Eigen::Index> base;
  for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v)
    if (mesh.vertices(v, 2) <= lo.z() + setup.base_band) base.push_back(v);
  if (base.size() < 3)
    throw Error(fmt::format("base_band {} m fixes only {} vertices of '{}'", setup.base_band, base.size(), mesh.name));
  // On the lid's mechanism the base faces ride its spring; the spring's preload carries the lid's
  // weight (it rests against the thread's lugs), and the bottle is as rigid as the pads' barrier
  // makes the gripper (kappa_q = E A_q / dhat).
  std::optional<LidMount> mount;
  std::vector<const Potential*> supports;
  if (setup.lid_mechanism) {
    LidMountOptions o;
    for (Eigen::Index v = 0; v < body.vertex_count(); ++v) o.preload -= weight(3 * v + 2);
    o.preload = std::max(0.0, o.preload);
    o.stop_stiffness = setup.young_modulus / setup.contact.dhat;
    o.slip_threshold = setup.contact.slip_threshold;
    mount.emplace(mesh, faces_on_plane(mesh, Eigen::Vector3d::UnitZ(), lo.z(), setup.base_band),
                  Eigen::Vector2d((lo.x() + hi.x()) / 2, (lo.y() + hi.y()) / 2), *setup.lid_mechanism, o);
    supports.push_back(&*mount);
  }
  // One solver per simulation running at a time: a solver holds its factorisation.
  auto make_solver = [&] {
    auto solver = std::make_unique<StaticSolver>(body);
    solver->set_external_force(weight);
    if (!mount)
      for (Eigen::Index v : base)
        for (int a = 0; a < 3; ++a) solver->prescribe(3 * v + a, mesh.vertices(v, a));
    return solver;
  };
  auto support_at = [&](const Eigen::VectorXd& x) { return mount ? mount->reaction(x) : LidMount::Reaction{}; };

  const ParallelGripper& gripper = setup.gripper;
  const double dhat = setup.contact.dhat;
  GripperState state;
  state.rotation = Eigen::Vector3d(1, -1, -1).asDiagonal();  // tool z down, tool x along object x
  const Eigen::Vector3d centre((lo.x() + hi.x()) / 2, (lo.y() + hi.y()) / 2, hi.z() - grip + gripper.pad_length / 2);
  state.origin = centre;
  double half_width = 0;
  for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v)
    if (mesh.vertices(v, 2) >= hi.z() - grip) half_width = std::max(half_width, std::abs(mesh.vertices(v, 0) - centre.x()));
  state.opening = 2 * (half_width + 0.8 * dhat);
  if (state.opening + 2 * setup.squeeze > gripper.stroke || state.opening > gripper.stroke)
    throw Error(fmt::format("'{}' is {:.1f} mm wide at the grasp, more than the gripper's {:.1f} mm stroke", mesh.name,
                            2e3 * half_width, 1e3 * gripper.stroke));

  // One level set serves both pads (same shape, different poses).
  const double band = std::max(4 * setup.voxel_size, 2 * dhat);
  Surface pad = box_surface({-gripper.pad_thickness / 2, -gripper.pad_width / 2, -gripper.pad_length / 2},
                            {gripper.pad_thickness / 2, gripper.pad_width / 2, gripper.pad_length / 2}, {1, 1, 1});
  const LevelSet pad_field(pad.vertices, pad.faces, setup.voxel_size, band);
  std::vector<const LevelSet*> fields = {&pad_field, &pad_field};
  // The palm spans the fingers and rests on the object's top.
  std::optional<LevelSet> palm_field;
  if (gripper.palm) {
    const double half_x = state.opening / 2 + gripper.pad_thickness;
    Surface palm = box_surface({-half_x, -gripper.pad_width / 2, -gripper.palm_thickness / 2},
                               {half_x, gripper.pad_width / 2, gripper.palm_thickness / 2}, {1, 1, 1});
    palm_field.emplace(palm.vertices, palm.faces, setup.voxel_size, band);
    // Just beyond the barrier's reach (dhat): touching, but without pressing before it moves.
    state.palm_height = hi.z() + 1.05 * dhat + gripper.palm_thickness / 2 - state.origin.z();
    fields.push_back(&*palm_field);
  }

  // Grasp: close onto the object by `squeeze` per pad, in `steps` steps.
  Eigen::VectorXd grasped = body.rest_positions();
  Eigen::Vector3d grasp_force = Eigen::Vector3d::Zero();  // the pads' and palm's total on the object
  double grasp_lift = 0;
  std::vector<RigidPose> poses = gripper_poses(state, gripper);
  auto total_of = [&](const Eigen::VectorXd& f) {
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    for (Eigen::Index v = 0; v < body.vertex_count(); ++v) t += f.segment<3>(3 * v);
    return t;
  };
  {
    const auto solver = make_solver();
    ContactSimulation sim(mesh, *solver, fields, poses, setup.contact, supports);
    sim.settle(grasped);
    for (int k = 1; k <= setup.steps; ++k) {
      GripperState next = state;
      next.opening = state.opening - 2 * setup.squeeze * k / setup.steps;
      sim.step(grasped, gripper_poses(next, gripper));
    }
    state.opening -= 2 * setup.squeeze;
    poses = sim.poses();
    grasp_force = total_of(sim.contact_forces(grasped));
  }
  // Squeezed, the object bulges against the palm and drags on the pads; a compliant arm does not
  // hold that down (at 450 N/m, tens of newtons would need centimetres of spring): the gripper
  // rises by h until the arm's spring, stretched by h, carries the object's push,
  // F(h) . z + k h = 0 (the recorded closings change the wrist's force by at most 2 N).
  if (setup.arm_stiffness > 0 && grasp_force.z() < 0) {
    const auto solver = make_solver();
    const Eigen::VectorXd squeezed = grasped;
    const GripperState closed = state;
    auto imbalance = [&](double lift) {
      grasped = squeezed;
      ContactSimulation sim(mesh, *solver, fields, poses, setup.contact, supports);
      GripperState next = closed;
      next.origin.z() += lift;
      sim.step(grasped, gripper_poses(next, gripper));
      grasp_force = total_of(sim.contact_forces(grasped));
      return grasp_force.z() + setup.arm_stiffness * lift;
    };
    const SpringBalance b = balance_series_spring(
        "the grasp", imbalance, grasp_force.z(), grip, setup.contact.dhat / 8,
        setup.compliance_tolerance * setup.arm_stiffness * std::max(setup.translation_step, setup.contact.dhat),
        setup.max_compliance_solves);
    grasp_lift = b.travel;
    state.origin.z() += grasp_lift;
    poses = gripper_poses(state, gripper);
  }
  const LidMount::Reaction grasp_support = support_at(grasped);

  PrimitiveForces out;
  out.mesh_name = mesh.name;
  out.vertices = mesh.vertices.topRows(mesh.surface_vertex_count);
  const auto dictionary = primitive_dictionary(setup);
  // The primitives start from the same grasp and do not interact: they run in parallel, each
  // with its own solver, and land in dictionary order.
  std::vector<PrimitiveForce> results(dictionary.size());
  std::vector<PrimitiveStats> totals(dictionary.size());
  std::mutex report_mutex;
  size_t done = 0;
  parallel_blocks(static_cast<std::ptrdiff_t>(dictionary.size()), 1, setup.threads, [&](const BlockRange& block) {
    const PrimitiveMotion& motion = dictionary[block.index];
    const auto solver = make_solver();
    PrimitiveStats& total = totals[block.index];
    // From the grasp through `steps` quasi-static steps to `travel` (m) along the translation,
    // the whole command unless the arm is compliant; x and the contact forces at the end.
    const double command = motion.translation.norm();
    // A turn from the press first moves down as a6 does, then turns holding it.
    const Eigen::Vector3d press = setup.turns_from_press && motion.rotation != 0
                                      ? Eigen::Vector3d(0, 0, -setup.translation_step)
                                      : Eigen::Vector3d::Zero();
    Eigen::VectorXd x, f;
    auto march = [&](double travel) {
      x = grasped;
      ContactSimulation sim(mesh, *solver, fields, poses, setup.contact, supports);
      const Eigen::Vector3d translation = command > 0 ? Eigen::Vector3d(motion.translation * (travel / command))
                                                      : Eigen::Vector3d::Zero();
      for (int k = 1; k <= setup.steps && press.norm() > 0; ++k) {
        GripperState next = state;
        next.origin += (static_cast<double>(k) / setup.steps) * press;
        total.contact.add(sim.step(x, gripper_poses(next, gripper)));
      }
      for (int k = 1; k <= setup.steps; ++k) {
        const double s = static_cast<double>(k) / setup.steps;
        GripperState next = state;
        next.origin += press + s * translation;
        next.rotation = Eigen::AngleAxisd(s * motion.rotation, Eigen::Vector3d::UnitZ()).toRotationMatrix() * state.rotation;
        next.opening += s * motion.opening_change;
        if (next.opening > gripper.stroke) throw Error(fmt::format("{} opens beyond the gripper's stroke", motion.name));
        total.contact.add(sim.step(x, gripper_poses(next, gripper)));
      }
      f = sim.contact_forces(x);
    };
    if (command > 0 && setup.arm_stiffness > 0) {
      const Eigen::Vector3d along = motion.translation / command;
      // The arm settled on the grasp before the primitive (its controller holds that pose, as the
      // recorded pushes read as a change from the wrist's force before them), so its spring
      // carries the change of the contact force from the grasp: (F - F_grasp) . u = k (t - s).
      auto imbalance = [&](double travel) {
        march(travel);
        Eigen::Vector3d pushed = -grasp_force;
        for (Eigen::Index v = 0; v < body.vertex_count(); ++v) pushed += f.segment<3>(3 * v);
        return pushed.dot(along) - setup.arm_stiffness * (command - travel);
      };
      // The first trial: a fraction of the barrier's range, over which a stiff object's contact
      // builds up (it only decides where the bracket starts, not where it ends).
      const SpringBalance b = balance_series_spring(
          fmt::format("{} ({})", motion.name, motion.description), imbalance,
          -setup.arm_stiffness * command, command, setup.contact.dhat / 8,
          setup.compliance_tolerance * setup.arm_stiffness * command, setup.max_compliance_solves);
      total.compliant = true;
      total.compliance_solves = b.solves;
      total.travel = b.travel;
    } else {
      march(command);
      total.compliance_solves = 1;
      total.travel = command > 0 ? command : motion.rotation != 0 ? std::abs(motion.rotation) : std::abs(motion.opening_change);
    }
    PrimitiveForce& p = results[block.index];
    p.primitive = motion.name;
    p.description = motion.description;
    for (Eigen::Index v = 0; v < body.vertex_count(); ++v) {
      const Eigen::Vector3d fv = f.segment<3>(3 * v);
      p.total_force += fv;
      p.total_torque += x.segment<3>(3 * v).cross(fv);
    }
    total.force_change = p.total_force - grasp_force;
    total.grasp_force = grasp_force;
    total.grasp_lift = grasp_lift;
    total.support = support_at(x);
    total.grasp_support = grasp_support;
    p.force = surface_forces(mesh, surface_faces, f);
    p.magnitude = p.force.rowwise().norm();
    p.iterations = total.contact.newton_iterations;
    p.relative_residual = total.contact.force_scale > 0 ? total.contact.residual / total.contact.force_scale
                                                        : total.contact.residual;
    std::lock_guard<std::mutex> lock(report_mutex);
    if (report) report(++done, dictionary.size());
  });
  out.primitives = std::move(results);
  if (stats) *stats = std::move(totals);
  return out;
}

}  // namespace pipeline::fem
