// The stages through the engine's test harness: parameters, ports and errors as users see them.
#include "stages.h"

#include "kinematics.h"
#include "trial_scene.h"

#include <pipe/io.h>
#include <pipe/plot.h>
#include <pipe/testing.h>
#include <pipe/vocab/hoi.h>
#include <pipe/vocab/primitive_forces.h>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "test_env.h"

namespace pipeline::baxter {
namespace {

struct CaptureRegistry : Registry {
  std::vector<StageFactory> factories;
  void add_stage(StageFactory f) override { factories.push_back(std::move(f)); }
  void add_value_type(ValueTypeInfo) override {}
  void add_implementation(ImplementationInfo) override {}
};

std::unique_ptr<Stage> make(const std::string& name) {
  CaptureRegistry r;
  register_primitives_stage(r);
  register_world_stage(r);
  register_mirror_plan_stage(r);
  register_trajectory_stage(r);
  register_trajectory_baseline_stage(r);
  register_execute_stage(r);
  register_evaluate_stage(r);
  register_trial_viewer_stage(r);
  register_recorded_wrench_stage(r);
  for (auto& f : r.factories) {
    auto s = f();
    if (s->spec().name == name) return s;
  }
  throw Error("no stage " + name);
}

using testing::run_stage;

std::string robot_file() { return (pipe_test::shared_dir() / "data" / "robots" / "baxter.yaml").string(); }

TEST(BaxterStages, ScriptedTrialsEvaluatedIntoTables) {
  auto robot = run_stage(*make("baxter.primitives"), {}, {{"robot_file", robot_file()}}).get<RobotPrimitives>("robot");
  auto world = run_stage(*make("baxter.world")).get<BottleWorld>("world");
  auto exec = make("baxter.execute");
  testing::Inputs in{{"robot", {robot}}, {"world", {world}}};
  auto push = run_stage(*exec, in,
                        {{"bottle", "compatibility/3"}, {"method", "plan"}, {"label", "combined"}, {"trials", 3},
                         {"actions", {"approach", "push", "twist", "pull"}}},
                        5);
  auto trials = push.get<TrialRecords>("trials");
  ASSERT_EQ(trials->trials.size(), 3u);
  EXPECT_GT(push.get<Table>("log")->rows(), 1000u);
  auto eval = run_stage(*make("baxter.evaluate"), {{"trials", {trials}}, {"world", {world}}},
                        {{"demonstrations", (pipe_test::openbottle_dir() / "grammar").string()}});
  EXPECT_NE(eval.get<Text>("report")->text.find("Table III"), std::string::npos);
  EXPECT_EQ(eval.get<Table>("table")->rows(), 4u);

  // Without the demonstrations Table III cannot tell an exact match: refused, naming the method.
  try {
    run_stage(*make("baxter.evaluate"), {{"trials", {trials}}, {"world", {world}}});
    FAIL() << "evaluated Table III without the human demonstrations";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'demonstrations' is not set, but the outcome classes of method 'combined'"),
              std::string::npos)
        << e.what();
  }
  // Table 1 counts openings only, and needs none.
  auto mirrored = run_stage(*exec, in,
                            {{"bottle", "mirroring/1"}, {"method", "plan"}, {"label", "mirroring"}, {"trials", 2},
                             {"actions", {"approach", "push", "twist", "pull"}}},
                            5)
                      .get<TrialRecords>("trials");
  auto table1 = run_stage(*make("baxter.evaluate"), {{"trials", {mirrored}}, {"world", {world}}});
  EXPECT_NE(table1.get<Text>("report")->text.find("\n| M | "), std::string::npos);
  EXPECT_EQ(table1.get<Table>("table")->rows(), 1u);
}

// AAAI'19 Fig. 9: what the wrist read during a trial, with the real executions' envelope behind it.
TEST(BaxterStages, ExecutionDrawsTheWristAgainstTheRecordedEnvelopeOfItsBottle) {
  auto robot = run_stage(*make("baxter.primitives"), {}, {{"robot_file", robot_file()}}).get<RobotPrimitives>("robot");
  auto world = run_stage(*make("baxter.world")).get<BottleWorld>("world");
  auto recorded = run_stage(*make("baxter.recorded_wrench"), {{"robot", {robot}}},
                            {{"days", {(pipe_test::openbottle_dir() / "robot").string(), (pipe_test::openbottle_dir() / "robot_feb17").string()}}})
                      .get<Table>("stats");
  testing::Inputs in{{"robot", {robot}}, {"world", {world}}, {"recorded", {recorded}}};
  const std::vector<std::string> push_twist{"approach", "push", "twist", "neutral", "move", "push", "twist", "pull"};
  pipe_test::TempDir bottle1, mirroring2;
  run_stage(*make("baxter.execute"), in, {{"bottle", "compatibility/1"}, {"trials", 2}, {"actions", push_twist}}, 3, bottle1.path());
  for (const char* channel : {"Fx", "Fy", "Fz", "Tx", "Ty", "Tz", "gripper"}) {
    const std::string svg = io::read_file(bottle1 / fmt::format("wrench_{}.svg", channel));
    EXPECT_NE(svg.find("class=\"band\""), std::string::npos) << channel << ": no envelope behind the trial";
    EXPECT_NE(svg.find("push (recorded)"), std::string::npos) << channel;
    EXPECT_NE(svg.find("bands: bottle64 recorded"), std::string::npos) << channel << ": the bands name their source";
  }
  // Bottle 1's two push-twist cycles: a band for each of its two pushes.
  const std::string fz = io::read_file(bottle1 / "wrench_Fz.svg");
  const size_t push_band = fz.find("class=\"band\" fill=\"" + plot::palette(1));
  ASSERT_NE(push_band, std::string::npos);
  EXPECT_NE(fz.find("class=\"band\" fill=\"" + plot::palette(1), push_band + 1), std::string::npos);
  const std::string table = io::read_file(bottle1 / "wrench_envelope.md");
  EXPECT_NE(table.find("all 2 trials"), std::string::npos) << table;
  EXPECT_NE(table.find("bottle64 of robot and robot_feb17"), std::string::npos) << table;
  EXPECT_NE(table.find("| twist |"), std::string::npos) << table;
  EXPECT_NE(table.find("cells inside the envelope"), std::string::npos) << table;
  EXPECT_EQ(table.find("| pinch |"), std::string::npos) << "an action the trials never ran has no row";

  // A bottle no real execution used: the trial alone, and no table.
  run_stage(*make("baxter.execute"), in, {{"bottle", "mirroring/2"}, {"trials", 1}, {"actions", push_twist}}, 3, mirroring2.path());
  const std::string alone = io::read_file(mirroring2 / "wrench_Fz.svg");
  EXPECT_EQ(alone.find("class=\"band\""), std::string::npos);
  EXPECT_NE(alone.find("no recorded envelope"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(mirroring2 / "wrench_envelope.md"));
  EXPECT_THROW(run_stage(*make("baxter.recorded_wrench"), {{"robot", {robot}}}), Error) << "'days' is required";
}

TEST(BaxterStages, FailureModesAreSetInYamlAndSwitchedOffTogether) {
  auto on = run_stage(*make("baxter.world"), {}, {{"handover_failure", 0.25}, {"early_return", false}}).get<BottleWorld>("world");
  EXPECT_TRUE(on->failure.handover);
  EXPECT_DOUBLE_EQ(on->failure.handover_failure, 0.25);
  EXPECT_FALSE(on->failure.early_return);
  EXPECT_TRUE(on->failure.cartesian_all_or_nothing);
  auto off = run_stage(*make("baxter.world"), {}, {{"failure_modes", false}}).get<BottleWorld>("world");
  EXPECT_FALSE(off->failure.handover);
  EXPECT_FALSE(off->failure.cartesian_all_or_nothing);
  EXPECT_FALSE(off->failure.early_return);
  EXPECT_EQ(off->physics.pose_error, 0.0);
  EXPECT_THROW(run_stage(*make("baxter.world"), {}, {{"handover_failure", 1.5}}), Error) << "not a probability";
}

TEST(BaxterStages, SameSeedSameTrials) {
  auto robot = run_stage(*make("baxter.primitives"), {}, {{"robot_file", robot_file()}}).get<RobotPrimitives>("robot");
  auto world = run_stage(*make("baxter.world"), {}, {{"pose_error", 0.01}}).get<BottleWorld>("world");
  testing::Inputs in{{"robot", {robot}}, {"world", {world}}};
  nlohmann::json p{{"bottle", "compatibility/5"}, {"trials", 2}, {"actions", {"approach", "grasp_right", "twist", "pull"}}};
  auto a = run_stage(*make("baxter.execute"), in, p, 11).get<TrialRecords>("trials");
  auto b = run_stage(*make("baxter.execute"), in, p, 11).get<TrialRecords>("trials");
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(a->trials[i].seed, b->trials[i].seed);
    EXPECT_EQ(a->trials[i].events, b->trials[i].events);
  }
}

TEST(BaxterStages, BadInputErrorsNameTheInput) {
  auto robot = run_stage(*make("baxter.primitives"), {}, {{"robot_file", robot_file()}}).get<RobotPrimitives>("robot");
  auto world = run_stage(*make("baxter.world")).get<BottleWorld>("world");
  // A plan naming an unknown primitive.
  auto plan = std::make_shared<RobotPlan>();
  plan->steps.push_back({"a6", "test"});
  plan->steps.push_back({"a12", "test"});
  try {
    run_stage(*make("baxter.trajectory"), {{"robot", {robot}}, {"plan", {plan}}, {"world", {world}}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("input 'plan', step 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("a12"), std::string::npos);
  }
  // An empty parse tree.
  auto parse = std::make_shared<HoiSequences>();
  auto forces = std::make_shared<PrimitiveForces>();
  try {
    run_stage(*make("baxter.mirror_plan"), {{"parse", {parse}}, {"primitive_forces", {forces}}, {"robot", {robot}}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("input 'parse'"), std::string::npos) << e.what();
  }
  // An unreachable target pose: a world whose cap is out of the arm's reach.
  auto far = std::make_shared<BottleWorld>(*world);
  far->physics.cap_position = Eigen::Vector3d(1.6, 0.3, 0.1);
  auto ok = std::make_shared<RobotPlan>();
  ok->steps.push_back({"a6", "test"});
  try {
    run_stage(*make("baxter.trajectory"), {{"robot", {robot}}, {"plan", {ok}}, {"world", {far}}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unreachable"), std::string::npos) << e.what();
  }
}

// A two-force-type parse over three states and the primitives a6 (pressing the first vertex)
// and a8 (loading the last): the smallest input baxter.mirror_plan plans from.
std::shared_ptr<HoiSequences> two_type_parse(std::vector<std::vector<HoiUnit>> sequences) {
  auto parse = std::make_shared<HoiSequences>();
  parse->sequences = std::move(sequences);
  parse->force_means.resize(2, 3);
  parse->force_means << 3, 1, 0, 0, 1, 3;
  parse->state_values.resize(3, 2);
  parse->state_values << 0, 0, 0, 0.5, 0.1, 1;
  return parse;
}

std::shared_ptr<PrimitiveForces> press_and_turn_forces() {
  auto forces = std::make_shared<PrimitiveForces>();
  forces->mesh_name = "cap";
  forces->vertices = Eigen::MatrixX3d::Zero(3, 3);
  for (const auto& [name, m] : {std::pair{"a6", Eigen::Vector3d(4, 1, 0)}, std::pair{"a8", Eigen::Vector3d(0, 1, 4)}}) {
    PrimitiveForce p;
    p.primitive = name;
    p.magnitude = m;
    forces->primitives.push_back(p);
  }
  return forces;
}

TEST(BaxterStages, MirrorPlanToTrajectory) {
  auto robot = run_stage(*make("baxter.primitives"), {}, {{"robot_file", robot_file()}}).get<RobotPrimitives>("robot");
  auto world = run_stage(*make("baxter.world")).get<BottleWorld>("world");
  const auto parse = two_type_parse({{{0, 0, 1}, {1, 1, 2}}});
  const auto forces = press_and_turn_forces();
  auto r = run_stage(*make("baxter.mirror_plan"), {{"parse", {parse}}, {"primitive_forces", {forces}}, {"robot", {robot}}},
                     {{"match_state_change", true}});
  auto plan = r.get<RobotPlan>("plan");
  EXPECT_EQ(plan->actions(), (std::vector<std::string>{"a10", "a8", "a8"}))
      << "both units turn the lid: with our filter the turn, after closing on it";
  auto paper = run_stage(*make("baxter.mirror_plan"), {{"parse", {parse}}, {"primitive_forces", {forces}}, {"robot", {robot}}});
  EXPECT_EQ(paper.get<RobotPlan>("plan")->actions(), (std::vector<std::string>{"a10", "a6", "a8"}))
      << "by default KL decides: the press for the pressing type, no turn ties with it";
  EXPECT_EQ(paper.get<Table>("kl_table")->strings("least"), (std::vector<std::string>{"a6", "a8"}));
  auto plain = run_stage(*make("baxter.mirror_plan"), {{"parse", {parse}}, {"primitive_forces", {forces}}, {"robot", {robot}}},
                         {{"match_state_change", false}, {"grasp_before_contact", false}});
  EXPECT_EQ(plain.get<RobotPlan>("plan")->actions(), (std::vector<std::string>{"a6", "a8"})) << "eq. 8 alone";
  EXPECT_EQ(r.get<Matrix>("kl")->data.rows(), 2);
  auto traj = run_stage(*make("baxter.trajectory"), {{"robot", {robot}}, {"plan", {plan}}, {"world", {world}}})
                  .get<JointTrajectory>("trajectory");
  EXPECT_GT(traj->samples(), 100);
  EXPECT_EQ(traj->labels.back(), "a8");
}

// Figs. 3a/4: each force type of the plan on the mesh, beside the least-KL primitive and the
// chosen one (here our state-change filter makes them differ for type 0).
TEST(BaxterStages, MirrorPlanDrawsEachForceTypeBesideItsLeastAndChosenPrimitives) {
  auto robot = run_stage(*make("baxter.primitives"), {}, {{"robot_file", robot_file()}}).get<RobotPrimitives>("robot");
  const auto dir = std::filesystem::temp_directory_path() / "pipe_mirror_plan_figures";
  std::filesystem::remove_all(dir);
  run_stage(*make("baxter.mirror_plan"),
            {{"parse", {two_type_parse({{{0, 0, 1}, {1, 1, 2}}})}}, {"primitive_forces", {press_and_turn_forces()}},
             {"robot", {robot}}},
            {{"match_state_change", true}}, 0, dir);
  const std::string f0 = io::read_file(dir / "force_types" / "F0.svg");
  EXPECT_NE(f0.find("a6: KL"), std::string::npos);
  EXPECT_NE(f0.find(", least, from above"), std::string::npos) << "type 0 presses the first vertex, as a6 does";
  EXPECT_NE(f0.find("a8: KL"), std::string::npos);
  EXPECT_NE(f0.find(", chosen, from above"), std::string::npos) << "its unit turns the lid, so a8 is chosen";
  const std::string f1 = io::read_file(dir / "force_types" / "F1.svg");
  EXPECT_NE(f1.find("least, chosen"), std::string::npos) << "type 1 loads the last vertex: a8 both least and chosen";
  EXPECT_EQ(f1.find("a6: KL"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(BaxterStages, MirrorPlanFirstWithJumpTakesTheFirstDiscontinuousSequence) {
  auto robot = run_stage(*make("baxter.primitives"), {}, {{"robot_file", robot_file()}}).get<RobotPrimitives>("robot");
  // Sequence 0 is continuous; sequence 1 jumps from state 1 to state 0 between its units.
  const auto parse = two_type_parse({{{0, 0, 1}, {1, 1, 2}}, {{0, 0, 1}, {0, 0, 1}}, {{0, 1, 1}, {2, 0, 2}}});
  const auto forces = press_and_turn_forces();
  testing::Inputs in{{"parse", {parse}}, {"primitive_forces", {forces}}, {"robot", {robot}}};
  auto origins = [](const Table& t) { return t.strings("origin"); };
  const auto plain = run_stage(*make("baxter.mirror_plan"), in).get<Table>("kl_table");
  EXPECT_EQ(origins(*plain), (std::vector<std::string>{"hoi", "hoi"})) << "sequence 0, no jump";
  const auto jump = run_stage(*make("baxter.mirror_plan"), in, {{"first_with_jump", true}}).get<Table>("kl_table");
  EXPECT_EQ(origins(*jump), (std::vector<std::string>{"hoi", "repair:state", "hoi"})) << "sequence 1";
  EXPECT_EQ(jump->numbers("pre_state"), (std::vector<double>{0, 1, 0}));
  EXPECT_EQ(jump->numbers("post_state"), (std::vector<double>{1, 0, 1}));
  // From 'sequence' on: sequence 2 jumps from 1 to 2.
  const auto later =
      run_stage(*make("baxter.mirror_plan"), in, {{"first_with_jump", true}, {"sequence", 2}}).get<Table>("kl_table");
  EXPECT_EQ(later->numbers("pre_state"), (std::vector<double>{0, 1, 2}));
  // None with a jump: an error naming the input and the parameter.
  auto continuous = std::make_shared<HoiSequences>(*parse);
  continuous->sequences.resize(1);
  try {
    run_stage(*make("baxter.mirror_plan"), {{"parse", {continuous}}, {"primitive_forces", {forces}}, {"robot", {robot}}},
              {{"first_with_jump", true}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("input 'parse': first_with_jump"), std::string::npos) << e.what();
  }
}

// baxter.trial_viewer replays the first trial from the log baxter.execute writes: the arm where
// the logged joints put it, the fingers at the logged opening round the tool point, the lid where
// the world had it (it comes off and up), the wrist force turned into the base frame, the actions
// in order as segments.
TEST(BaxterStages, TrialViewerReplaysTheLoggedTrial) {
  auto robot = run_stage(*make("baxter.primitives"), {}, {{"robot_file", robot_file()}}).get<RobotPrimitives>("robot");
  // No failure modes: the human sequence opens the bottle in every trial (test_failure_modes).
  auto world = run_stage(*make("baxter.world"), {}, {{"failure_modes", false}}).get<BottleWorld>("world");
  const std::vector<std::string> actions = {"approach", "grasp_right", "twist", "ungrasp_right", "move", "grasp_right", "twist", "pull"};
  auto exec = run_stage(*make("baxter.execute"), {{"robot", {robot}}, {"world", {world}}},
                        {{"bottle", "compatibility/5"}, {"trials", 1}, {"actions", actions}}, 3);
  auto trials = exec.get<TrialRecords>("trials");
  auto log = exec.get<Table>("log");
  ASSERT_TRUE(trials->trials[0].opened) << "the no-lock bottle opens with the human sequence";
  const auto& z = log->numbers("lid_z");
  const auto& angle = log->numbers("lid_angle");
  EXPECT_GT(z.back() - z.front(), 0.005) << "the lid came off and up";
  EXPECT_GT(std::abs(angle.back() - angle.front()), 1.0) << "two twists turned it";

  const TrialRecord& first = trials->trials[0];
  const scene::Scene s = trial_scene(*robot, world->bottle(first.bottle), *log, first);
  ASSERT_EQ(s.time.size(), static_cast<Eigen::Index>(log->rows()));
  std::vector<std::string> labels;
  for (const auto& g : s.segments) labels.push_back(g.label);
  EXPECT_EQ(labels, first.actions);
  const ArmModel arm(robot->arm);
  const char* joints[7] = {"s0", "s1", "e0", "e1", "w0", "w1", "w2"};
  auto find = [&](const std::string& name) -> const scene::Mesh& {
    for (const auto& m : s.meshes)
      if (m.name == name) return m;
    throw Error("no mesh " + name);
  };
  const scene::Mesh& lid = find("lid");
  for (const size_t f : {size_t{0}, log->rows() / 2, log->rows() - 1}) {
    Joints q;
    for (int j = 0; j < 7; ++j) q[j] = log->numbers(joints[j])[f];
    const Eigen::Isometry3d tool = arm.tool(q);
    const auto e = static_cast<Eigen::Index>(f);
    // The fingers' midpoint lies on the tool axis, the arrow starts at the tool point.
    Eigen::Vector3d fingers = Eigen::Vector3d::Zero();
    for (const auto& m : s.meshes)
      if (m.name == "finger") fingers += m.poses.row(e).head<3>().transpose() / 2;
    EXPECT_LT((fingers - tool.translation()).cross(tool.linear().col(2)).norm(), 1e-9) << f;
    EXPECT_LT((s.arrows[0].origins.row(e).transpose() - tool.translation()).norm(), 1e-12);
    const Eigen::Vector3d reading(log->numbers("Fx")[f], log->numbers("Fy")[f], log->numbers("Fz")[f]);
    EXPECT_LT((s.arrows[0].vectors.row(e).transpose() - tool.linear() * reading).norm(), 1e-9);
    EXPECT_LT((lid.poses.row(e).head<3>().transpose() - Eigen::Vector3d(log->numbers("lid_x")[f], log->numbers("lid_y")[f], z[f])).norm(), 1e-12);
  }

  pipe_test::TempDir dir;
  auto viewer = run_stage(*make("baxter.trial_viewer"), {{"robot", {robot}}, {"world", {world}}, {"trials", {trials}}, {"log", {log}}},
                          nlohmann::json::object(), 0, dir.path());
  EXPECT_EQ(viewer.get<Path>("page")->path, dir / "trial_viewer.html");
  EXPECT_NE(io::read_file(dir / "trial_viewer.html").find("the lid came off"), std::string::npos);

  // A log without the world's columns (a real robot's) is refused, naming the column.
  Table plain;
  for (const char* c : {"time", "Fx", "Fy", "Fz"}) plain.add(c, log->numbers(c));
  plain.add("action", log->strings("action"));
  try {
    run_stage(*make("baxter.trial_viewer"),
              {{"robot", {robot}}, {"world", {world}}, {"trials", {trials}}, {"log", {std::make_shared<Table>(plain)}}});
    ADD_FAILURE() << "a log without joints is refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("input 'log': no column 's0'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pipeline::baxter
