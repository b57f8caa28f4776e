// The mirroring planner: KL selection, the state-space repair, bad input; primitive plans and
// the trajectory baseline executed in the world.
#include "bottle_sim.h"
#include "mirror_planner.h"
#include "trajectory_baseline.h"
#include "trial_runner.h"
#include "world_fixture.h"

#include <pipe/error.h>

#include <gtest/gtest.h>

namespace pipeline::baxter {
namespace {

// Simulated responses on a four-vertex cap: each primitive's force magnitude per vertex.
PrimitiveForces four_vertex_primitives(const std::vector<std::pair<const char*, Eigen::Vector4d>>& fields) {
  PrimitiveForces f;
  f.mesh_name = "cap";
  f.vertices = Eigen::MatrixX3d::Zero(4, 3);
  for (const auto& [name, m] : fields) {
    PrimitiveForce p;
    p.primitive = name;
    p.magnitude = m;
    f.primitives.push_back(p);
  }
  return f;
}

PrimitiveForces four_vertex_primitives() {
  return four_vertex_primitives({{"a6", Eigen::Vector4d(5, 4, 0.1, 0)},    // pressing the top (vertices 0, 1)
                                 {"a8", Eigen::Vector4d(0, 0.2, 3, 3)},    // twisting the side (vertices 2, 3)
                                 {"a9", Eigen::Vector4d(0, 0, 0, 0)}});    // open gripper: no contact
}

// Eq. 8 alone: the least KL, nothing else.
MirrorOptions plain() {
  MirrorOptions o;
  o.break_ties_by_state_change = false;
  o.match_state_change = false;
  o.grasp_before_contact = false;
  return o;
}

HoiSequences parse_of(std::vector<HoiUnit> units) {
  HoiSequences h;
  h.sequences = {units};
  h.force_means.resize(3, 4);
  h.force_means << 2, 2, 0, 0,   // F_0: press
                   0, 0, 1, 1,   // F_1: twist
                   0, 0, 0, 0;   // F_2: nothing
  h.state_values.resize(4, 2);
  h.state_values << 0, 0, 0.1, 0, 0.1, 0.5, 0.1, 1.0;
  return h;
}

TEST(BaxterMirror, KlSelectsTheFunctionallyEquivalentPrimitive) {
  const HoiSequences parse = parse_of({{0, 0, 1}, {1, 1, 2}, {2, 2, 2}});
  MirrorResult r = plan_mirroring(parse, four_vertex_primitives(), nullptr, nullptr, plain());
  ASSERT_EQ(r.kl.rows(), 3);
  ASSERT_EQ(r.kl.cols(), 3);
  EXPECT_EQ(r.plan.actions(), (std::vector<std::string>{"a6", "a8", "a9"}));
  EXPECT_TRUE(r.kl.allFinite()) << "smoothing keeps zero entries finite";
  // Hand-computed KL of the press against a6 with the documented smoothing.
  const Eigen::VectorXd p = force_distribution(Eigen::Vector4d(2, 2, 0, 0), 1e-6, "p");
  const Eigen::VectorXd q = force_distribution(Eigen::Vector4d(5, 4, 0.1, 0), 1e-6, "q");
  EXPECT_NEAR(r.kl(0, 0), kl_divergence(p, q), 1e-12);
  EXPECT_NEAR(p.sum(), 1.0, 1e-12);
  // No force at all is the uniform distribution, as is the open gripper's: KL 0.
  EXPECT_NEAR(r.kl(2, 2), 0.0, 1e-9);
}

TEST(BaxterMirror, StateDiscontinuityIsBridgedByTheNearestStateChange) {
  // Unit 0 ends in state 1, unit 1 starts in state 2: a gap of (0, +0.5), which is exactly the
  // state change of force type 1 in the corpus.
  const HoiSequences parse = parse_of({{0, 0, 1}, {2, 1, 3}});
  HoiSequences corpus = parse_of({{0, 0, 1}, {1, 1, 2}, {2, 1, 3}});
  corpus.sequences.push_back({{0, 2, 0}});
  MirrorResult r = plan_mirroring(parse, four_vertex_primitives(), &corpus, nullptr, plain());
  ASSERT_EQ(r.units.size(), 3u);
  EXPECT_TRUE(r.units[1].inserted);
  EXPECT_EQ(r.units[1].unit.pre_state, 1);
  EXPECT_EQ(r.units[1].unit.post_state, 2);
  EXPECT_EQ(r.units[1].unit.force_type, 1);
  EXPECT_EQ(r.plan.steps[1].origin, "repair:state");
  EXPECT_EQ(r.plan.steps[1].action, "a8");
}

TEST(BaxterMirror, StateChangeDecidesWhatPressureCannot) {
  // A twist and a hold press the same vertices; only the unit's change of theta tells them
  // apart, and its sign the direction.
  const PrimitiveForces f = four_vertex_primitives({{"a7", Eigen::Vector4d(0, 0.3, 3, 3)},
                                                     {"a8", Eigen::Vector4d(0, 0.3, 3, 3.1)},
                                                     {"a10", Eigen::Vector4d(0, 0.1, 3, 3)},  // the closest to F_1
                                                     {"a5", Eigen::Vector4d(0, 0.1, 2, 2)}});
  // States in metres and radians: 0 (0, 0), 1 (1 cm, 0), 2 (1 cm, 45 deg), 3 (1 cm, 90 deg); the
  // robot's moves are 1 cm, its turns 45 degrees (PrimitiveOptions).
  HoiSequences parse = parse_of({{0, 1, 1}, {1, 1, 2}, {2, 1, 2}, {2, 1, 1}, {1, 1, 3}});
  parse.state_values << 0, 0, 0.01, 0, 0.01, 0.7854, 0.01, 2 * 0.7854;
  MirrorOptions o = plain();
  o.match_state_change = true;
  MirrorResult r = plan_mirroring(parse, f, nullptr, &test_robot(), o);
  EXPECT_EQ(r.plan.actions(), (std::vector<std::string>{"a5", "a8", "a10", "a7", "a8", "a8"}))
      << "d up: the rise; theta up: counter-clockwise; no change: the nearest; theta down: clockwise; "
         "theta up by two of the robot's turns: two turns";
  EXPECT_EQ(plan_mirroring(parse, f, nullptr, &test_robot(), plain()).plan.actions(),
            (std::vector<std::string>{"a10", "a10", "a10", "a10", "a10"}))
      << "eq. 8 alone picks the nearest distribution whatever the state change";
  EXPECT_THROW(plan_mirroring(parse, f, nullptr, nullptr, o), Error) << "the motions come from the robot";
}

TEST(BaxterMirror, KlDecidesAndTheStateChangeBreaksOnlyTies) {
  // The two turns are one motion mirrored: their fields differ only on vertex 1, by a little. The
  // close lies nearer F_1 than either turn, by more than the turns' gap.
  const PrimitiveForces f = four_vertex_primitives({{"a7", Eigen::Vector4d(1, 0.4, 3, 3)},
                                                     {"a8", Eigen::Vector4d(1, 0.3, 3, 3)},
                                                     {"a6", Eigen::Vector4d(5, 4, 0.1, 0)},
                                                     {"a10", Eigen::Vector4d(0, 0, 3, 3)},
                                                     {"a5", Eigen::Vector4d(0, 0.5, 2, 3)}});
  // States in metres and radians: 0 (0, 0), 1 (1 cm, 0), 2 (1 cm, 45 deg), 3 (1 cm, 90 deg).
  HoiSequences parse = parse_of({{0, 0, 0}, {0, 1, 1}, {1, 1, 2}, {2, 2, 1}});
  parse.state_values << 0, 0, 0.01, 0, 0.01, 0.7854, 0.01, 2 * 0.7854;
  parse.force_means.row(2) << 0.9, 0.4, 3, 3;  // F_2: nearly as near the one turn as the other
  MirrorOptions o;
  o.grasp_before_contact = false;
  MirrorResult r = plan_mirroring(parse, f, nullptr, &test_robot(), o);
  ASSERT_EQ(r.units.size(), 4u);
  // Unit 2 (F_1, theta up): a10 is the least and neither turn ties with it.
  ASSERT_EQ(r.least[2], 3u) << r.kl;
  EXPECT_DOUBLE_EQ(r.tie_tolerance[2], std::abs(r.kl(2, 0) - r.kl(2, 1))) << "the turns' gap, the floor being 0";
  EXPECT_GT(r.kl(2, 1) - r.kl(2, 3), r.tie_tolerance[2]);
  // Unit 3 (F_2, theta down): the least is a7, a8 within the gap; the state change picks the
  // direction, clockwise.
  ASSERT_EQ(r.least[3], 0u) << r.kl;
  EXPECT_EQ(r.plan.actions(), (std::vector<std::string>{"a6", "a10", "a10", "a7"}))
      << "press: a6; d up with a5 beyond the tolerance: a10; theta up with the turns beyond it: a10; theta down "
         "between tied turns: a7";
  // The same F_2 turning theta up: a8, although a7 is the least.
  HoiSequences up = parse;
  up.sequences = {{{1, 2, 2}}};
  EXPECT_EQ(plan_mirroring(up, f, nullptr, &test_robot(), o).plan.actions(), (std::vector<std::string>{"a8"}));
  // A floor wide enough to tie a5 with a10 lets the rise serve the lift of unit 1.
  o.tie_tolerance = 10;
  r = plan_mirroring(parse, f, nullptr, &test_robot(), o);
  EXPECT_EQ(r.primitive_names[r.chosen[1]], "a5");
  // Eq. 8 alone: the least KL everywhere. Our filter: the least that causes the change.
  EXPECT_EQ(plan_mirroring(parse, f, nullptr, &test_robot(), plain()).plan.actions(),
            (std::vector<std::string>{"a6", "a10", "a10", "a7"}));
  o = plain();
  o.match_state_change = true;
  EXPECT_EQ(plan_mirroring(parse, f, nullptr, &test_robot(), o).plan.actions(),
            (std::vector<std::string>{"a6", "a5", "a8", "a7"}));
  o = MirrorOptions();
  o.tie_tolerance = -1;
  EXPECT_THROW(plan_mirroring(parse, f, nullptr, &test_robot(), o), Error);
}

TEST(BaxterMirror, AUnitThatKeepsTheSeatedLidTakesThePressOverATiedTurn) {
  // Three presses of the top, two of them turning a little as well (the fem plugin's
  // turns_from_press): the clockwise turn is the least divergent from F_0, the press lies within
  // the turns' gap of it.
  const PrimitiveForces f = four_vertex_primitives({{"a7", Eigen::Vector4d(2, 2, 0.2, 0.2)},
                                                     {"a8", Eigen::Vector4d(2, 2, 0.4, 0.2)},
                                                     {"a6", Eigen::Vector4d(2, 2, 0.25, 0.25)}});
  // States in metres and radians: 0 (0, 0) the seated lid, 1 (1 cm, 0) a lid risen off its seat.
  HoiSequences seated = parse_of({{0, 0, 0}});
  seated.state_values << 0, 0, 0.01, 0, 0.01, 0.7854, 0.01, 2 * 0.7854;
  MirrorOptions o;
  o.grasp_before_contact = false;
  const MirrorResult r = plan_mirroring(seated, f, nullptr, &test_robot(), o);
  ASSERT_EQ(r.least[0], 0u) << r.kl;
  ASSERT_LT(r.kl(0, 2) - r.kl(0, 0), r.tie_tolerance[0]) << r.kl;
  EXPECT_EQ(r.plan.actions(), (std::vector<std::string>{"a6"}))
      << "a seated lid that keeps its state: the press, which cannot lower it, not the tied turn, which would turn it";
  HoiSequences risen = seated;
  risen.sequences = {{{1, 0, 1}}};
  EXPECT_EQ(plan_mirroring(risen, f, nullptr, &test_robot(), o).plan.actions(), (std::vector<std::string>{"a7"}))
      << "off its seat the press would lower the lid: no tied primitive keeps the state, and the least KL stays";
  EXPECT_EQ(plan_mirroring(seated, f, nullptr, &test_robot(), plain()).plan.actions(),
            (std::vector<std::string>{"a7"}))
      << "eq. 8 alone";
}

TEST(BaxterMirror, TieToleranceIsTheLargestGapOfMirroredPrimitives) {
  PrimitiveEffect clockwise, counter_clockwise, rise, descent, close, plus_x, minus_x, plus_y, minus_y;
  clockwise.turn = -0.785;
  counter_clockwise.turn = 0.785;
  rise.rise = 0.01;
  descent.rise = -0.01;
  close.gripper = 1;
  plus_x.shift = {0.01, 0};
  minus_x.shift = {-0.01, 0};
  plus_y.shift = {0, 0.01};
  minus_y.shift = {0, -0.01};
  const Eigen::Vector4d kl(2.0, 3.0, 2.25, 1.0);
  EXPECT_DOUBLE_EQ(kl_tie_tolerance(kl, {rise, clockwise, counter_clockwise, close}, 0), 0.75);
  EXPECT_DOUBLE_EQ(kl_tie_tolerance(kl, {rise, clockwise, counter_clockwise, close}, 1.5), 1.5) << "the floor";
  EXPECT_DOUBLE_EQ(kl_tie_tolerance(kl, {rise, clockwise, rise, close}, 0.1), 0.1) << "no counter-clockwise turn";
  EXPECT_DOUBLE_EQ(kl_tie_tolerance(kl, {}, 0), 0.0);
  EXPECT_DOUBLE_EQ(kl_tie_tolerance(kl, {plus_x, clockwise, counter_clockwise, minus_x}, 0), 1.0)
      << "opposite sideways moves are a mirrored pair too, and the wider gap counts";
  EXPECT_DOUBLE_EQ(kl_tie_tolerance(kl, {plus_y, clockwise, minus_y, minus_x}, 0), 0.25) << "+y and -y; +y and -x are not";
  EXPECT_DOUBLE_EQ(kl_tie_tolerance(kl, {rise, descent, plus_x, close}, 0), 0.0)
      << "up and down are not mirrored: the lid stands on its base";
}

TEST(BaxterMirror, GripperClosesBeforeAPrimitiveSimulatedFromAGrasp) {
  const HoiSequences parse = parse_of({{0, 0, 0}, {0, 1, 0}, {0, 2, 0}, {0, 0, 0}});
  MirrorOptions o = plain();
  o.grasp_before_contact = true;
  MirrorResult r = plan_mirroring(parse, four_vertex_primitives(), nullptr, &test_robot(), o);
  // a9 releases the lid, so the second press needs a grasp again.
  EXPECT_EQ(r.plan.actions(), (std::vector<std::string>{"a10", "a6", "a8", "a9", "a10", "a6"}));
  EXPECT_EQ(r.plan.steps[0].origin, "repair:grasp");
  EXPECT_EQ(r.plan.steps[0].hoi, 0);
  EXPECT_EQ(r.plan.steps[4].origin, "repair:grasp");
  EXPECT_EQ(r.plan.steps[4].hoi, 3);
  EXPECT_EQ(r.chosen.size(), 4u) << "one choice per unit; the grasps are not units";
}

TEST(BaxterMirror, BadInputIsNamed) {
  HoiSequences empty = parse_of({});
  try {
    plan_mirroring(empty, four_vertex_primitives(), nullptr, nullptr, plain());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("parse tree has no hoi units"), std::string::npos);
  }
  PrimitiveForces other = four_vertex_primitives();
  other.vertices = Eigen::MatrixX3d::Zero(5, 3);
  try {
    plan_mirroring(parse_of({{0, 0, 1}}), other, nullptr, nullptr, plain());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("different vertex sets"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("'primitive_forces'"), std::string::npos);
  }
}

TEST(BaxterMirror, PrimitivePlanOpensThePushBottleAndNeedsThePush) {
  const RobotPrimitives& robot = test_robot();
  RobotPlan with_push, without_push;
  for (const char* a : {"a10", "a6", "a8", "a8", "a8", "a8", "a5", "a5"}) with_push.steps.push_back({a, "test"});
  for (const char* a : {"a10", "a8", "a8", "a8", "a8", "a5", "a5"}) without_push.steps.push_back({a, "test"});
  TrialSetup s;
  s.robot = &robot;
  s.world = &test_world();
  s.bottle = "mirroring/1";
  s.method = Method::Plan;
  s.label = "mirroring";
  s.plan = &with_push;
  std::mt19937_64 rng(3);
  TrialRun run = run_trials(s, 3, rng);
  int opened = 0;
  for (const auto& t : run.records.trials) opened += t.opened;
  EXPECT_GE(opened, 2);
  EXPECT_TRUE(run.records.trials[0].opens_nominally);
  s.plan = &without_push;
  run = run_trials(s, 2, rng);
  for (const auto& t : run.records.trials) EXPECT_FALSE(t.opened);
  s.bottle = "mirroring/3";  // no lock: the same plan opens it
  run = run_trials(s, 2, rng);
  for (const auto& t : run.records.trials) EXPECT_TRUE(t.opened);
}

// A plan that turns before it presses, as KL's plan does for the no-force type: the turns that
// only hold an earlier press spend the wrist roll's range on bottle 2 (its thread releases after
// 2.6 rad) without turning the thread, the pressed ones reach the roll's limit before the
// release, and the limit's return re-grasps the cap where the tool stands, which ends the press.
// Turns from the press press again after it, and the lid comes off.
TEST(BaxterMirror, TurnsFromThePressKeepPressingAfterTheWristsLimit) {
  PrimitiveOptions o;
  o.turns_from_press = true;
  const RobotPrimitives pressing = make_baxter_primitives(pipe_test::shared_dir() / "data" / "robots" / "baxter.yaml", o);
  const PrimitiveEffect a7 = primitive_effect(*pressing.find("a7")), a8 = primitive_effect(*pressing.find("a8"));
  EXPECT_EQ(a8.rise, 0) << "the press is lifted again";
  EXPECT_DOUBLE_EQ(a8.turn, o.rotation_step);
  EXPECT_DOUBLE_EQ(kl_tie_tolerance(Eigen::Vector2d(1.0, 1.5), {a7, a8}, 0), 0.5) << "still one turn mirrored";

  RobotPlan plan;
  for (const char* a : {"a10", "a8", "a8", "a6", "a8", "a8", "a8", "a8", "a8", "a8", "a5", "a5"})
    plan.steps.push_back({a, "test"});
  for (const RobotPrimitives* robot : {&test_robot(), &pressing}) {
    SimulatedBottle nominal(*robot, test_world(), "mirroring/2", Joints(robot->arm.natural_pose), nullptr);
    nominal.run(plan_trajectory(*robot, nominal, plan));
    std::string events;
    for (const auto& e : nominal.events()) events += e + "; ";
    EXPECT_NE(events.find("released the cap; "), std::string::npos) << "the roll's limit re-grasps: " << events;
    EXPECT_EQ(nominal.task_complete(), robot == &pressing) << events;
  }
}

TEST(BaxterMirror, TrajectoryBaselineMirrorsTheWristButNotTheForce) {
  // A demonstrator's wrist: down onto the lid, a slight 3 mm press (the lid gives under a
  // human push), a turn of 2.5 rad in small steps with regrips, lift.
  Table wrist;
  std::vector<double> t, x, y, z, yaw, grip;
  double time = 0;
  auto push = [&](double zz, double yy, double g, double dt) {
    time += dt;
    t.push_back(time), x.push_back(0), y.push_back(0), z.push_back(zz), yaw.push_back(yy), grip.push_back(g);
  };
  push(0.05, 0, 0, 0.5);
  push(-0.01, 0, 0, 1.0);
  push(-0.01, 0, 1, 1.0);
  push(-0.013, 0, 1, 0.5);
  for (int i = 1; i <= 10; ++i) push(-0.013, 0.25 * i, 1, 0.3);
  push(-0.01, 2.5, 1, 0.5);
  push(0.05, 2.5, 1, 1.0);
  wrist.add("time", t).add("x", x).add("y", y).add("z", z).add("yaw", yaw).add("grip", grip);
  const RobotPrimitives& robot = test_robot();
  SimulatedBottle probe(robot, test_world(), "mirroring/3", Joints(robot.arm.natural_pose), nullptr);
  const BottleSpec& plain = probe.bottle();
  JointTrajectory plain_traj =
      map_wrist_trajectory(robot, wrist, probe.grasp_pose(), plain.cap_height, plain.cap_diameter / 2, Joints(robot.arm.natural_pose));
  SimulatedBottle sim3(robot, test_world(), "mirroring/3", Joints(robot.arm.natural_pose), nullptr);
  sim3.run(plain_traj);
  EXPECT_TRUE(sim3.task_complete()) << "no lock: following the wrist opens it";
  SimulatedBottle probe1(robot, test_world(), "mirroring/1", Joints(robot.arm.natural_pose), nullptr);
  const BottleSpec& push_bottle = probe1.bottle();
  JointTrajectory push_traj = map_wrist_trajectory(robot, wrist, probe1.grasp_pose(), push_bottle.cap_height,
                                                   push_bottle.cap_diameter / 2, Joints(robot.arm.natural_pose));
  SimulatedBottle sim1(robot, test_world(), "mirroring/1", Joints(robot.arm.natural_pose), nullptr);
  sim1.run(push_traj);
  EXPECT_FALSE(sim1.task_complete()) << "3 mm of the compliant arm is not the human's push force";
  Table bad = wrist;
  bad.names[0] = "t";
  EXPECT_THROW(map_wrist_trajectory(robot, bad, probe.grasp_pose(), 0.02, 0.02, Joints(robot.arm.natural_pose)), Error);
}

}  // namespace
}  // namespace pipeline::baxter
