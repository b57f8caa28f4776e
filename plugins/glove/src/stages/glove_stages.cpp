#include "stages/glove_stages.h"

#include "calibration.h"
#include "hand_model.h"
#include "mat_windows.h"
#include "mesh_tools.h"
#include "pose_param.h"
#include "projection.h"
#include "recording_lookup.h"
#include "simulator.h"
#include "stream_format.h"
#include "stream_windows.h"
#include "svg_plot.h"
#include "vicon_writer.h"

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

namespace pipeline::glove {
namespace {

constexpr double kStandardGravity = 9.80665;

}  // namespace

void ReadWindows::run(Context& ctx) const {
  const std::filesystem::path p = ctx.param(path);
  HumanWindows w = std::filesystem::is_directory(p) ? read_window_files(list_window_files(p)) : read_window_file(p);
  ctx.log().info("{} window pairs from {}", w.pairs(), p.string());
  ctx.set(windows, std::move(w));
}

void StreamWindows::run(Context& ctx) const {
  StreamWindowOptions o;
  o.wrist = ctx.param(wrist);
  o.bottle = ctx.param(bottle);
  o.lid = ctx.param(lid);
  o.max_pose_gap = ctx.param(max_pose_gap);
  o.wrist_body_in_palm = pose_param(ctx.param(wrist_body_in_palm), "wrist_body_in_palm");
  HumanWindows w = stream_windows(*ctx.get(demonstrations), *ctx.get(poses), *ctx.get(forces), o);
  ctx.log().info("{} window pairs from {} demonstrations", w.pairs(), ctx.get(demonstrations)->demos.size());
  ctx.set(windows, std::move(w));
}

void ReadStream::run(Context& ctx) const {
  const std::filesystem::path p = ctx.has(directory) ? ctx.get(directory)->path : ctx.param(path);
  if (p.empty()) throw Error("glove.read_stream: give `path` or connect `directory`");
  GloveStreams out;
  for (const auto& file : list_glove_streams(p)) {
    ctx.check_cancelled();
    out.recordings.push_back(read_glove_stream(file));
  }
  ctx.log().info("{} glove recordings from {}", out.recordings.size(), p.string());
  ctx.set(streams, std::move(out));
}

void Calibrate::run(Context& ctx) const {
  const GloveCalibration cal = load_calibration(ctx.param(calibration));
  const Law l = parse_law(ctx.param(law));
  HandForces out;
  out.law = to_string(l);
  const bool refuse = ctx.param(outside_fit) == "refuse";
  GloveStreams as_driver;
  for (const GloveRecording& r : ctx.get(streams)->recordings) {
    if (r.force_unit == ForceUnit::firmware) {
      // The glove's ROS driver applied the firmware law (calibration.yaml's constants, wiring copy
      // included) before publishing; only the unit this stage gives that law's output remains.
      if (l != Law::Exponential)
        throw Error(fmt::format("recording '{}' is already calibrated (the glove driver applied the firmware law); "
                                "glove.calibrate does not calibrate it again with the {} law",
                                r.id, to_string(l)));
      ctx.log().info("recording '{}' already holds the firmware law's output (the glove driver's): not calibrated again",
                     r.id);
      out.recordings.push_back({r.id, r.time, firmware_to_newtons(r.voltages, cal)});
      as_driver.recordings.push_back(r);
      continue;
    }
    GloveRecording published = r;
    published.voltages = newtons_to_firmware(calibrate(r.voltages, cal, Law::Exponential, ctx.param(firmware_quirk)), cal);
    published.force_unit = ForceUnit::firmware;
    as_driver.recordings.push_back(std::move(published));
    Eigen::MatrixXd f = calibrate(r.voltages, cal, l, ctx.param(firmware_quirk));
    const std::vector<OutsideFit> outside = glove::outside_fit(f, cal, l);
    if (!outside.empty()) {
      const SensorLaw fitted = cal.sensor_law(outside.front().sensor, l);
      std::vector<std::string> sensors;
      for (const OutsideFit& o : outside)
        sensors.push_back(fmt::format("{} {} of {} frames (first: frame {}, t = {:.3f} s, {:.3g} N)",
                                      cal.sensors[o.sensor].name, o.frames, f.rows(), o.first_frame,
                                      r.time(o.first_frame), o.first_force));
      const std::string message = fmt::format(
          "recording '{}': the {} law was fitted on {:.3g}-{:.3g} N, and {} of {} sensors read outside it: {}", r.id,
          to_string(l), fitted.fitted_min, fitted.fitted_max, outside.size(), f.cols(), fmt::join(sensors, "; "));
      if (refuse) throw Error(message);
      ctx.log().warn("{}", message);
    }
    out.recordings.push_back({r.id, r.time, std::move(f)});
  }
  ctx.set(forces, std::move(out));
  ctx.set(firmware_streams, std::move(as_driver));
}

void FitCalibration::run(Context& ctx) const {
  const Table& t = *ctx.get(samples);
  if (!t.has("voltage")) throw Error("input 'samples': missing column 'voltage'");
  const std::vector<double>& v = t.numbers("voltage");
  std::vector<double> f;
  if (t.has("force")) {
    f = t.numbers("force");
  } else if (t.has("weight")) {
    for (double kg : t.numbers("weight")) f.push_back(kg * kStandardGravity);
  } else {
    throw Error("input 'samples': needs a column 'force' (N) or 'weight' (kg)");
  }
  const Eigen::Map<const Eigen::VectorXd> volts(v.data(), static_cast<Eigen::Index>(v.size()));
  const Eigen::Map<const Eigen::VectorXd> newtons(f.data(), static_cast<Eigen::Index>(f.size()));
  const Law l = parse_law(ctx.param(law));
  const LawFit r = fit_law(l, volts, newtons, ctx.param(bias), ctx.param(max_iterations));
  nlohmann::json coefficients;
  switch (l) {
    case Law::Exponential: coefficients = {{"bias", r.law.bias}, {"c1", r.law.c1}, {"c2", r.law.c2}}; break;
    case Law::Logarithmic: coefficients = {{"a", r.law.a}, {"b", r.law.b}}; break;
    case Law::Power: coefficients = {{"a", r.law.pa}, {"p", r.law.p}, {"c", r.law.pc}}; break;
  }
  ctx.log().info("{} law: R^2 = {:.4f}, rmse {:.3f} N", to_string(l), r.r_squared, r.rmse);
  ctx.set(fit, Json(nlohmann::json{{"law", to_string(l)},
                                    {"units", "force in newtons, voltage in volts"},
                                    {"coefficients", coefficients},
                                    {"r_squared", r.r_squared},
                                    {"rmse_newtons", r.rmse},
                                    {"iterations", r.iterations},
                                    {"points", v.size()}}));
  std::vector<double> fitted;
  for (double x : v) fitted.push_back(r.law.force(x));
  Table c;
  c.add("voltage", v).add("force", f).add("fitted", fitted);
  ctx.set(curve, std::move(c));
}

void HandPoseStage::run(Context& ctx) const {
  const HandModel model = load_hand_model(ctx.param(hand));
  const int calib = ctx.param(calibration_frames);
  HandPoses out;
  for (const GloveRecording& r : ctx.get(streams)->recordings) {
    ctx.check_cancelled();
    const Eigen::Index n = r.time.size();
    if (n < calib)
      throw Error(fmt::format("recording '{}' has {} frames, fewer than calibration_frames = {}", r.id, n, calib));
    // The calibration pose: the mean of the first frames' quaternions (sign-aligned), per IMU.
    Eigen::VectorXd reference = Eigen::VectorXd::Zero(4 * GloveLayout::kImus);
    for (int i = 0; i < GloveLayout::kImus; ++i) {
      Eigen::Vector4d sum = Eigen::Vector4d::Zero();
      const Eigen::Vector4d first = r.quaternions.row(0).segment<4>(4 * i).transpose();
      for (int f = 0; f < calib; ++f) {
        Eigen::Vector4d q = r.quaternions.row(f).segment<4>(4 * i).transpose();
        sum += q.dot(first) < 0 ? Eigen::Vector4d(-q) : q;
      }
      reference.segment<4>(4 * i) = sum.normalized();
    }
    HandPoseSeries s;
    s.id = r.id;
    s.time = r.time;
    s.joint_angles.resize(n, GloveLayout::kJoints);
    s.link_poses.resize(n, 7 * GloveLayout::kImus);
    s.sensor_positions.resize(n, 3 * GloveLayout::kForceSensors);
    s.sensor_normals.resize(n, 3 * GloveLayout::kForceSensors);
    size_t clamped = 0;
    for (Eigen::Index f = 0; f < n; ++f) {
      const Eigen::VectorXd raw = joint_angles(model, relative_orientations(r.quaternions.row(f).transpose(), reference));
      const Eigen::VectorXd q = clamp_joints(model, raw);
      clamped += static_cast<size_t>((raw - q).cwiseAbs().maxCoeff() > 0);
      const HandPose pose = forward_kinematics(model, q);
      s.joint_angles.row(f) = q.transpose();
      for (int l = 0; l < GloveLayout::kImus; ++l) {
        const Eigen::Isometry3d& link = pose.links[static_cast<size_t>(l)];
        const Eigen::Quaterniond rot(link.linear());
        s.link_poses.row(f).segment<7>(7 * l) << link.translation().transpose(), rot.w(), rot.x(), rot.y(), rot.z();
      }
      for (int k = 0; k < GloveLayout::kForceSensors; ++k) {
        s.sensor_positions.row(f).segment<3>(3 * k) = pose.sensor_position.row(k);
        s.sensor_normals.row(f).segment<3>(3 * k) = pose.sensor_normal.row(k);
      }
    }
    if (clamped) ctx.log().info("recording '{}': {} of {} frames had joint angles clamped to the limits", r.id, clamped, n);
    out.recordings.push_back(std::move(s));
  }
  ctx.set(poses, std::move(out));
}

void ProjectForces::run(Context& ctx) const {
  const auto hand_forces = ctx.get(forces);
  const auto hand_poses = ctx.get(poses);
  const auto demos = ctx.get(demonstrations);
  const auto m = ctx.get(mesh);
  check_closed_mesh(*m, "input 'mesh'");
  ProjectionOptions o;
  o.contact_distance = ctx.param(contact_distance);
  o.spread_sigma = ctx.param(spread_sigma);
  o.spread_radius = ctx.param(spread_radius);
  o.min_force = ctx.param(min_force);
  o.min_facing = ctx.param(min_facing);
  // The sensors are in the palm frame and the vertices in the mesh's; motion capture tracks two
  // bodies, which may sit elsewhere on the hand and the lid: these fixed transforms close the gap.
  const Eigen::Isometry3d body_from_palm = pose_param(ctx.param(wrist_body_in_palm), "wrist_body_in_palm").inverse();
  const Eigen::Isometry3d mesh_from_body = pose_param(ctx.param(mesh_in_object), "mesh_in_object").inverse();
  VertexForces out;
  out.mesh_name = m->name;
  out.vertices = m->vertices;
  out.normals = vertex_normals(*m);
  Eigen::VectorXd mean_magnitude = Eigen::VectorXd::Zero(m->vertices.rows());
  Eigen::Index total_frames = 0;
  for (size_t di = 0; di < demos->demos.size(); ++di) {
    const Demonstration& d = demos->demos[di];
    ctx.progress(static_cast<double>(di) / static_cast<double>(demos->demos.size()), d.id);
    const HandForceSeries& fs = find_series(hand_forces->recordings, d.id, "forces");
    const HandPoseSeries& ps = find_series(hand_poses->recordings, d.id, "poses");
    const Eigen::Index n = d.glove.time.size();
    const Eigen::Index fo = offset_of(fs.time, d.glove.time(0), "forces", d.id);
    const Eigen::Index po = offset_of(ps.time, d.glove.time(0), "poses", d.id);
    if (fo + n > fs.time.size() || po + n > ps.time.size())
      throw Error(fmt::format("recording '{}': forces or poses are shorter than the demonstration", d.id));
    const RigidBodyTrack& wrist_track = d.mocap.body(ctx.param(wrist));
    const RigidBodyTrack& object_track = d.mocap.body(ctx.param(object));
    VertexForceSeries series;
    series.demo_id = d.id;
    series.time = d.glove.time;
    series.magnitude = Eigen::MatrixXd::Zero(n, m->vertices.rows());
    series.contact_total = Eigen::VectorXd::Zero(n);
    series.force = Eigen::MatrixXd::Zero(n, 3 * m->vertices.rows());
    size_t untracked = 0, bridged = 0, facing_away = 0;
    std::vector<Eigen::Index> tracked;
    for (Eigen::Index f = 0; f < n; ++f)
      if (wrist_track.valid[static_cast<size_t>(f)] && object_track.valid[static_cast<size_t>(f)]) tracked.push_back(f);
    auto relative = [&](Eigen::Index f) { return Eigen::Isometry3d(pose_at(object_track, f).inverse() * pose_at(wrist_track, f)); };
    for (Eigen::Index f = 0; f < n; ++f) {
      ctx.check_cancelled();
      Eigen::Isometry3d object_from_wrist;
      const auto next = std::lower_bound(tracked.begin(), tracked.end(), f);
      if (next != tracked.end() && *next == f) {
        object_from_wrist = relative(f);
      } else if (next != tracked.begin() && next != tracked.end() &&
                 d.glove.time(*next) - d.glove.time(*(next - 1)) <= ctx.param(max_pose_gap)) {
        // A hand holding the object keeps its pose relative to it through a short occlusion.
        const Eigen::Index a = *(next - 1), b = *next;
        const double w = (d.glove.time(f) - d.glove.time(a)) / (d.glove.time(b) - d.glove.time(a));
        const Eigen::Isometry3d pa = relative(a), pb = relative(b);
        object_from_wrist = Eigen::Isometry3d::Identity();
        object_from_wrist.translate((1 - w) * pa.translation() + w * pb.translation());
        object_from_wrist.rotate(Eigen::Quaterniond(pa.linear()).slerp(w, Eigen::Quaterniond(pb.linear())));
        ++bridged;
      } else {
        ++untracked;
        continue;
      }
      Eigen::MatrixX3d sensors(GloveLayout::kForceSensors, 3), normals(GloveLayout::kForceSensors, 3);
      for (int k = 0; k < GloveLayout::kForceSensors; ++k) {
        sensors.row(k) = ps.sensor_positions.row(po + f).segment<3>(3 * k);
        normals.row(k) = ps.sensor_normals.row(po + f).segment<3>(3 * k);
      }
      const FrameProjection p = project_frame(*m, fs.force.row(fo + f).transpose(), sensors, normals,
                                              mesh_from_body * object_from_wrist * body_from_palm, o);
      series.magnitude.row(f) = p.magnitude.transpose();
      for (Eigen::Index v = 0; v < p.force.rows(); ++v) series.force.row(f).segment<3>(3 * v) = p.force.row(v);
      series.contact_total(f) = p.contact_total;
      facing_away += static_cast<size_t>(p.facing_away);
    }
    if (bridged)
      ctx.log().info("recording '{}': {} frames in occlusions of at most {} s take the hand's pose relative to the {} "
                     "interpolated across the gap",
                     d.id, bridged, ctx.param(max_pose_gap), ctx.param(object));
    if (facing_away)
      ctx.log().info("recording '{}': {} sensor readings on the surface but facing away from it were not projected",
                     d.id, facing_away);
    if (untracked)
      ctx.log().warn("recording '{}': {} of {} frames without wrist or {} pose get no force", d.id, untracked, n,
                     ctx.param(object));
    // Summed over a column-major copy: the additions, hence the mean's bits, stay in the order the
    // column-major storage of earlier versions gave them (outputs unchanged by the storage order).
    mean_magnitude += Eigen::MatrixXd(series.magnitude).colwise().sum().transpose();
    total_frames += n;
    out.demos.push_back(std::move(series));
  }
  Eigen::MatrixXd view(m->vertices.rows(), 4);
  view.leftCols<3>() = m->vertices;
  view.col(3) = total_frames ? Eigen::VectorXd(mean_magnitude / static_cast<double>(total_frames)) : mean_magnitude;
  ctx.set(vertex_forces, std::move(out));
  ctx.set(points, Matrix(view));
}

void BottleMesh::run(Context& ctx) const {
  const BottleGeometry g = bottle_geometry(ctx.param(bottle), ctx.param(bottles));
  TriangleMesh l = lid_mesh(g, ctx.param(segments)), b = bottle_body_mesh(g, ctx.param(segments));
  check_closed_mesh(l, l.name);
  check_closed_mesh(b, b.name);
  ctx.set(lid, std::move(l));
  ctx.set(body, std::move(b));
}

void LoadMesh::run(Context& ctx) const { ctx.set(mesh, load_mesh(ctx.param(file), ctx.param(scale))); }

void Simulate::run(Context& ctx) const {
  const HandModel model = load_hand_model(ctx.param(hand));
  const GloveCalibration cal = load_calibration(ctx.param(calibration));
  SimulationOptions o;
  o.mocap_offset = ctx.param(mocap_offset);
  o.gap_rate = ctx.param(gap_rate);
  o.max_gap = ctx.param(max_gap);
  o.voltage_noise = ctx.param(voltage_noise);
  o.imu_drift_deg_per_s = ctx.param(imu_drift);
  std::filesystem::path dir = ctx.param(output_dir);
  if (dir.empty()) dir = ctx.artifacts() / "recordings";
  std::filesystem::create_directories(dir);

  std::vector<std::pair<std::string, Strategy>> plan;
  for (const std::string& b : ctx.param(bottles)) {
    const BottleLock lock = bottle_lock(b);  // rejects unknown bottles
    switch (lock.lock) {
      case Lock::PushTwist: plan.emplace_back(b, Strategy::PushTwist); break;
      case Lock::PinchTwist: plan.emplace_back(b, Strategy::PinchTwist); break;
      case Lock::None:
        for (Strategy s : {Strategy::Twist, Strategy::PushTwist, Strategy::PinchTwist}) plan.emplace_back(b, s);
        break;
    }
  }
  std::vector<std::string> ids, bottle_col, strategy_col;
  std::vector<double> opened, turns, seconds;
  const int n = ctx.param(trials);
  size_t done = 0;
  for (const auto& [b, strategy] : plan) {
    const BottleGeometry g = bottle_geometry(b, ctx.param(bottles_file));
    for (int trial = 0; trial < n; ++trial) {
      ctx.check_cancelled();
      const std::string id = fmt::format("{}_{}_{:02d}", b, to_string(strategy), trial);
      const SimulatedDemo d = simulate_demo(id, g, bottle_lock(b), strategy, model, cal, o, ctx.rng()());
      write_glove_stream(dir, d.glove);
      write_vicon_csv(dir / (id + ".vicon.csv"), d.mocap, o.mocap_rate);
      if (!d.opened) ctx.log().warn("{}: the lid did not come off", id);
      ids.push_back(id);
      bottle_col.push_back(b);
      strategy_col.push_back(to_string(strategy));
      opened.push_back(d.opened ? 1.0 : 0.0);
      turns.push_back(d.lid_turns);
      seconds.push_back(d.glove.time(d.glove.time.size() - 1));
      ctx.progress(static_cast<double>(++done) / static_cast<double>(plan.size() * static_cast<size_t>(n)), id);
    }
  }
  Table t;
  t.add("id", ids).add("bottle", bottle_col).add("strategy", strategy_col).add("opened", opened).add("lid_turns", turns)
      .add("seconds", seconds);
  ctx.set(summary, std::move(t));
  ctx.set(directory, Path(dir));
}

void Plot::run(Context& ctx) const {
  const auto f = ctx.get(forces);
  const auto s = ctx.get(states);
  if (s->per_segment) throw Error("input 'states' must be per frame (mocap.object_state with segments: frame)");
  std::vector<PlotPanel> panels;
  const size_t count = std::min(f->demos.size(), static_cast<size_t>(ctx.param(max_demos)));
  for (size_t i = 0; i < count; ++i) {
    const VertexForceSeries& v = f->demos[i];
    auto st = std::find_if(s->demos.begin(), s->demos.end(), [&](const ObjectStateSeries& x) { return x.demo_id == v.demo_id; });
    if (st == s->demos.end()) throw Error(fmt::format("input 'states' has no demonstration '{}'", v.demo_id));
    PlotPanel p;
    p.title = v.demo_id;
    p.time = v.time;
    p.left = Eigen::MatrixXd(v.magnitude).rowwise().sum();  // as above: the sums' bits of earlier versions
    p.left_label = "projected force (N)";
    p.right_time = st->time;
    p.right = s->normalised ? st->angle : Eigen::VectorXd(st->angle * (180.0 / 3.14159265358979323846));
    p.right_label = s->normalised ? "lid angle (normalised)" : "lid angle (deg)";
    panels.push_back(std::move(p));
  }
  const std::filesystem::path file = ctx.artifacts() / "forces_and_lid_angle.svg";
  write_svg_plot(file, panels);
  ctx.set(plot, Path(file));
}

}  // namespace pipeline::glove
