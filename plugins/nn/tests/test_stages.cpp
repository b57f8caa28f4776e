// The stages through the engine's test harness: parameters checked and defaulted as the engine
// does, real data in, typed outputs, reports in the artifact directory, bad input refused.
#include "human_windows_loader.h"
#include "baselines.h"
#include "embodiment.h"
#include "planner.h"
#include "report.h"
#include "samples.h"
#include "stages/common.h"

#include <pipe/io.h>
#include <pipe/testing.h>
#include <pipe/vocab/windows.h>

#include <test_env.h>

#include <fmt/format.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace pipeline::nn {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

std::shared_ptr<HumanWindows> shared_windows() {
  std::vector<double> pre_time;
  const HumanSamples h = test_data::load_human_windows(pipe_test::openbottle_dir() / "human", &pre_time);
  auto w = std::make_shared<HumanWindows>();
  w->pre_time = Eigen::Map<const Eigen::VectorXd>(pre_time.data(), static_cast<Eigen::Index>(pre_time.size()));
  w->pre = h.pre;
  w->post = h.post;
  w->action = Eigen::Map<const Eigen::VectorXi>(h.current.data(), static_cast<Eigen::Index>(h.current.size()));
  w->next_action = Eigen::Map<const Eigen::VectorXi>(h.next.data(), static_cast<Eigen::Index>(h.next.size()));
  return w;
}

TEST(NnStages, TrainAllThreeAndMakeTheBottomUpTerm) {
  at::set_num_threads(1);
  const auto windows = shared_windows();
  pipe_test::TempDir artifacts;
  const nlohmann::json quick = {{"max_epochs", 20}, {"patience", 20}};

  ReadRobotTrials read;
  const auto robot = ::pipeline::testing::run_stage(read, {}, {{"directory", (pipe_test::openbottle_dir() / "robot").string()}})
                         .get<Table>("samples");
  EXPECT_EQ(robot->rows(), 279u);

  TrainAutoencoder ae_stage;
  const auto ae = ::pipeline::testing::run_stage(ae_stage, {{"windows", {windows}}}, quick, 1, artifacts / "ae");
  EXPECT_TRUE(std::filesystem::exists(artifacts / "ae" / "loss_curve.csv"));
  EXPECT_TRUE(std::filesystem::exists(artifacts / "ae" / "loss_curve.svg"));
  // The refit's curve: as many epochs as early stopping kept.
  const auto& am = ae.get<Json>("metrics")->json;
  EXPECT_EQ(ae.get<Table>("loss_curve")->rows(), am["best_epoch"].get<size_t>());
  // Fold 0 of five folds of 13 demonstrations; the refit trains on the four others.
  const auto& sizes = am["windows"];
  const int test_windows = sizes["test"].get<int>();
  EXPECT_EQ(test_windows + sizes["final_training"].get<int>(), 578);
  EXPECT_NEAR(test_windows, 578 / 5, 20);
  EXPECT_EQ(am["training_threads"], 1);

  TrainPlanner planner_stage;
  const auto planner = ::pipeline::testing::run_stage(
      planner_stage, {{"windows", {windows}}, {"autoencoder", {ae.get<TactileAutoencoder>("autoencoder")}}}, quick, 1,
      artifacts / "planner");
  const auto& m = planner.get<Json>("metrics")->json;
  EXPECT_GT(m["accuracy"].get<double>(), m["majority_baseline_accuracy"].get<double>());
  EXPECT_TRUE(std::filesystem::exists(artifacts / "planner" / "confusion.svg"));
  const auto confusion = planner.get<Table>("confusion");
  double total = 0;
  for (const auto& name : confusion->names)
    if (name != "true_action")
      for (double c : confusion->numbers(name)) total += c;
  EXPECT_EQ(total, test_windows);
  EXPECT_TRUE(m.contains("logistic_regression_accuracy"));

  // Windows that name their demonstration (glove.windows) are held out by it, whatever their
  // clocks: the same folds as the real windows' time order gives.
  auto named = std::make_shared<HumanWindows>(*windows);
  const std::vector<int> ids = demonstration_ids(
      std::vector<double>(windows->pre_time.data(), windows->pre_time.data() + windows->pre_time.size()),
      std::vector<int>(windows->action.data(), windows->action.data() + windows->action.size()),
      std::vector<int>(windows->next_action.data(), windows->next_action.data() + windows->next_action.size()), "test");
  named->pre_time.setZero();
  for (int id : ids) named->demonstration.push_back(fmt::format("demonstration {:03d}", id));
  EXPECT_EQ(::pipeline::testing::run_stage(ae_stage, {{"windows", {named}}}, quick).get<Json>("metrics")->json["windows"]["test"],
            test_windows);

  // Windows without times have no demonstrations; split: window still holds single windows out.
  auto untimed = std::make_shared<HumanWindows>(*windows);
  untimed->pre_time.resize(0);
  EXPECT_THAT([&] { ::pipeline::testing::run_stage(ae_stage, {{"windows", {untimed}}}, quick); },
              ThrowsMessage<Error>(HasSubstr("use split: window")));
  nlohmann::json by_window = quick;
  by_window["split"] = "window";
  EXPECT_EQ(::pipeline::testing::run_stage(ae_stage, {{"windows", {untimed}}}, by_window)
                .get<Json>("metrics")->json["windows"]["test"],
            115);

  // The fold report puts folds side by side; here two runs of the same fold stand in for two folds.
  FoldReport fold_report;
  const auto folds = ::pipeline::testing::run_stage(fold_report, {{"folds", {planner.get<Json>("metrics"), planner.get<Json>("metrics")}}});
  const auto& summary = folds.get<Json>("report")->json;
  EXPECT_DOUBLE_EQ(summary["accuracy"]["mean"].get<double>(), m["accuracy"].get<double>());
  EXPECT_DOUBLE_EQ(summary["accuracy"]["sd"].get<double>(), 0.0);
  EXPECT_EQ(folds.get<Table>("per_fold")->rows(), 2u);
  EXPECT_THAT([&] { ::pipeline::testing::run_stage(fold_report, {{"folds", {ae.get<Json>("metrics"), ae.get<Json>("metrics")}}}); },
              ThrowsMessage<Error>(HasSubstr("no 'accuracy'")));

  const auto other_day = ::pipeline::testing::run_stage(read, {}, {{"directory", (pipe_test::openbottle_dir() / "robot_feb17").string()},
                                                                  {"pattern", ""}})
                             .get<Table>("samples");
  TrainEmbodiment embodiment_stage;
  const auto embodiment = ::pipeline::testing::run_stage(
      embodiment_stage,
      {{"windows", {windows}},
       {"autoencoder", {planner.get<TactileAutoencoder>("embedding")}},
       {"planner", {planner.get<NextActionPlanner>("planner")}},
       {"robot", {robot}},
       {"other_day", {other_day}}},
      quick, 1, artifacts / "embodiment");
  const auto& em = embodiment.get<Json>("metrics")->json;
  // Held out by whole executions, and scored on the other day's 11 executions, calibrated.
  EXPECT_EQ(em["split"], "execution");
  EXPECT_EQ(em["other_day"]["executions"], 11);
  EXPECT_EQ(em["other_day"]["calibrated"], true);
  EXPECT_GT(em["held_out_executions"]["samples"].get<int>(), 40);
  for (const char* part : {"held_out_executions", "other_day"})
    for (const char* figure : {"residual", "constant_predictor_residual", "mapped_next_action_accuracy",
                               "current_action_prior_accuracy"})
      EXPECT_TRUE(em[part].contains(figure)) << part << " " << figure;
  EXPECT_GT(em["pairs"]["test"].get<int>(), 40);
  EXPECT_EQ(em["targets"], "cell_mean");
  for (const char* figure : {"residual", "constant_predictor_residual", "cell_mean_residual",
                             "cell_mean_constant_predictor_residual", "mapped_next_action_accuracy",
                             "current_action_next_action_accuracy"})
    EXPECT_TRUE(em.contains(figure)) << figure;
  // The per-cell breakdown adds up to the totals.
  for (const char* part : {"held_out_executions", "other_day"}) {
    size_t samples = 0, correct = 0, prior_correct = 0;
    for (const auto& cell : em[part]["cells"]) {
      samples += cell["samples"].get<size_t>();
      correct += cell["mapped_next_action_correct"].get<size_t>();
      prior_correct += cell["current_action_prior_correct"].get<size_t>();
    }
    EXPECT_EQ(samples, em[part]["samples"].get<size_t>()) << part;
    EXPECT_DOUBLE_EQ(static_cast<double>(correct) / static_cast<double>(samples), em[part]["mapped_next_action_accuracy"].get<double>()) << part;
    EXPECT_DOUBLE_EQ(static_cast<double>(prior_correct) / static_cast<double>(samples), em[part]["current_action_prior_accuracy"].get<double>()) << part;
  }
  // Trained with the sensor bias's spread between executions as noise (the default), the
  // mapping's description carries it.
  const auto& description = embodiment.get<EmbodimentMapping>("mapping")->network.description;
  EXPECT_EQ(description["wrench_noise"].size(), 6u);
  EXPECT_TRUE(description["clamped_to_training_range"].get<bool>());
  // The fold report reads the embodiment's metrics too; two runs of one fold stand in for two folds.
  const auto embodiment_folds =
      ::pipeline::testing::run_stage(fold_report, {{"folds", {embodiment.get<Json>("metrics"), embodiment.get<Json>("metrics")}}});
  const auto& es = embodiment_folds.get<Json>("report")->json;
  for (const char* part : {"held_out_executions", "other_day"})
    EXPECT_DOUBLE_EQ(es[part]["residual"]["mean"].get<double>(), em[part]["residual"].get<double>()) << part;
  EXPECT_TRUE(embodiment_folds.get<Table>("per_fold")->has("other_day.mapped_next_action_accuracy"));
  EXPECT_THAT([&] { ::pipeline::testing::run_stage(fold_report, {{"folds", {embodiment.get<Json>("metrics"), planner.get<Json>("metrics")}}}); },
              ThrowsMessage<Error>(HasSubstr("entry 2: no 'held_out_executions/residual'")));
  // A cell mean lies closer to the overall mean than single windows do.
  EXPECT_LT(em["cell_mean_constant_predictor_residual"].get<double>(), em["constant_predictor_residual"].get<double>());
  const ::pipeline::testing::Inputs embodiment_inputs = {{"windows", {windows}},
                                                         {"autoencoder", {planner.get<TactileAutoencoder>("embedding")}},
                                                         {"planner", {planner.get<NextActionPlanner>("planner")}},
                                                         {"robot", {robot}}};
  nlohmann::json paired = quick;
  paired["targets"] = "paired";
  EXPECT_EQ(::pipeline::testing::run_stage(embodiment_stage, embodiment_inputs, paired).get<Json>("metrics")->json["targets"],
            "paired");
  paired["targets"] = "nearest";
  EXPECT_THAT([&] { ::pipeline::testing::run_stage(embodiment_stage, embodiment_inputs, paired); },
              ThrowsMessage<Error>(HasSubstr("targets")));

  // nn.apply on the other day: its outputs are the mapping and the planner applied to the
  // calibrated states, and its accuracy is that of their argmax, so another mapping changes them.
  ApplyNetworks apply;
  const ::pipeline::testing::Inputs apply_inputs = {{"mapping", {embodiment.get<EmbodimentMapping>("mapping")}},
                                                    {"planner", {planner.get<NextActionPlanner>("planner")}},
                                                    {"robot", {other_day}},
                                                    {"reference", {robot}}};
  const auto applied = ::pipeline::testing::run_stage(apply, apply_inputs, {}, 1, artifacts / "apply");
  const auto& am2 = applied.get<Json>("metrics")->json;
  EXPECT_EQ(am2["samples"].get<size_t>(), other_day->rows());
  EXPECT_EQ(am2["executions"], 11);
  EXPECT_EQ(am2["calibrated"], true);
  EXPECT_EQ(am2["prior_fitted_on"], "reference");
  EXPECT_TRUE(std::filesystem::exists(artifacts / "apply" / "applied.csv"));
  const RobotSamples feb = robot_samples(*other_day), robot_day = robot_samples(*robot);
  const Embodiment trained_map(embodiment.get<EmbodimentMapping>("mapping")->network);
  const Planner trained_planner(planner.get<NextActionPlanner>("planner")->network);
  const Eigen::MatrixXd expected_codes = trained_map.map(calibrated_states(feb, mean_rest(robot_day)));
  const auto& codes = applied.get<Matrix>("embeddings")->data;
  const auto& dist = applied.get<Matrix>("distributions")->data;
  ASSERT_EQ(codes.rows(), static_cast<Eigen::Index>(feb.size()));
  EXPECT_TRUE(codes.isApprox(expected_codes, 1e-9));
  EXPECT_TRUE(dist.isApprox(trained_planner.probabilities(expected_codes, feb.current), 1e-9));
  EXPECT_EQ(dist.cols(), 13);
  EXPECT_NEAR(dist.rowwise().sum().minCoeff(), 1.0, 1e-6);
  EXPECT_DOUBLE_EQ(am2["mapped_next_action_accuracy"].get<double>(), accuracy(feb.next, argmax_rows(dist)));
  EXPECT_DOUBLE_EQ(am2["current_action_prior_accuracy"].get<double>(),
                   accuracy(feb.next, current_action_baseline(robot_day.current, robot_day.next, feb.current)));
  // A mapping trained for one epoch maps elsewhere, and the figures follow its distributions.
  nlohmann::json one_epoch = {{"max_epochs", 1}, {"patience", 1}};
  const auto rough = ::pipeline::testing::run_stage(embodiment_stage, embodiment_inputs, one_epoch).get<EmbodimentMapping>("mapping");
  ::pipeline::testing::Inputs rough_inputs = apply_inputs;
  rough_inputs["mapping"] = {rough};
  const auto rough_applied = ::pipeline::testing::run_stage(apply, rough_inputs);
  EXPECT_GT((rough_applied.get<Matrix>("embeddings")->data - codes).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_DOUBLE_EQ(rough_applied.get<Json>("metrics")->json["mapped_next_action_accuracy"].get<double>(),
                   accuracy(feb.next, argmax_rows(rough_applied.get<Matrix>("distributions")->data)));
  // Without a reference: no calibration, the prior fitted on the table itself.
  ::pipeline::testing::Inputs alone = apply_inputs;
  alone.erase("reference");
  const auto alone_applied = ::pipeline::testing::run_stage(apply, alone);
  EXPECT_EQ(alone_applied.get<Json>("metrics")->json["calibrated"], false);
  EXPECT_TRUE(alone_applied.get<Matrix>("embeddings")->data.isApprox(trained_map.map(feb.post), 1e-9));
  // A table without the state columns is refused, naming the input and the column.
  Table no_gripper;
  for (const char* column : {"trial", "action", "next_action"}) no_gripper.add(column, other_day->strings(column));
  for (const char* column : {"Fx", "Fy", "Fz", "Tx", "Ty", "Tz"}) no_gripper.add(column, other_day->numbers(column));
  ::pipeline::testing::Inputs bad = alone;
  bad["robot"] = {std::make_shared<const Table>(no_gripper)};
  EXPECT_THAT([&] { ::pipeline::testing::run_stage(apply, bad); },
              ThrowsMessage<Error>(HasSubstr("input 'robot': the table has no column 'gripper'")));

  MakeBottomUp bottom_up;
  const auto term = ::pipeline::testing::run_stage(bottom_up, {{"planner", {planner.get<NextActionPlanner>("planner")}},
                                                               {"mapping", {embodiment.get<EmbodimentMapping>("mapping")}}})
                        .get<BottomUpTerm>("term");
  Eigen::VectorXd obs(7);
  obs << -5, 1, 7, -0.5, -1, 0.2, 12;
  EXPECT_EQ(term->next(obs, "approach").probabilities.size(), 13u);

  // nn.load reads what the codec wrote and refuses networks in the wrong place.
  pipe_test::TempDir saved;
  vocab::write_network(planner.get<TactileAutoencoder>("embedding")->network, saved / "autoencoder");
  vocab::write_network(planner.get<NextActionPlanner>("planner")->network, saved / "planner");
  vocab::write_network(embodiment.get<EmbodimentMapping>("mapping")->network, saved / "mapping");
  LoadNetworks load;
  const auto loaded = ::pipeline::testing::run_stage(load, {}, {{"directory", saved.path().string()}});
  EXPECT_EQ(loaded.get<NextActionPlanner>("planner")->network.torchscript,
            planner.get<NextActionPlanner>("planner")->network.torchscript);
  // nn.apply from a shell on the files a run writes gives what it gives in-process.
  io::write_csv(saved / "feb17.csv", *other_day);
  const auto exec = pipe_test::run_pipe("exec nn.apply -i mapping=" + (saved / "mapping").string() + " -i planner=" +
                                        (saved / "planner").string() + " -i robot=" + (saved / "feb17.csv").string() +
                                        " -o metrics=" + (saved / "applied.json").string() +
                                        " --artifacts " + (saved / "artifacts").string());
  ASSERT_EQ(exec.exit_code, 0) << exec.output;
  EXPECT_EQ(io::read_json(saved / "applied.json"), alone_applied.get<Json>("metrics")->json);
  EXPECT_TRUE(std::filesystem::exists(saved / "artifacts" / "applied.csv"));

  // nn.bottom_up from a shell saves the term; the robot planner's stage reads it back.
  const std::string term_dir = (saved / "term").string();
  const auto made = pipe_test::run_pipe("exec nn.bottom_up -i planner=" + (saved / "planner").string() + " -i mapping=" +
                                        (saved / "mapping").string() + " -o term=" + term_dir);
  ASSERT_EQ(made.exit_code, 0) << made.output;
  const nlohmann::json manifest = io::read_json(saved / "term" / "manifest.json");
  EXPECT_EQ(manifest["type"], "BottomUpTerm");
  EXPECT_EQ(manifest["implementation"], "nn.compatibility_term");
  EXPECT_EQ(manifest["version"], 1);
  EXPECT_EQ(io::read_file(saved / "term" / "planner" / "network.pt"), planner.get<NextActionPlanner>("planner")->network.torchscript);
  EXPECT_EQ(io::read_file(saved / "term" / "mapping" / "network.pt"), embodiment.get<EmbodimentMapping>("mapping")->network.torchscript);
  ASSERT_EQ(pipe_test::run_pipe("exec baxter.primitives -p robot_file=" +
                                (pipe_test::shared_dir() / "data" / "robots" / "baxter.yaml").string() + " -o robot=" +
                                (saved / "robot").string())
                .exit_code,
            0);
  ASSERT_EQ(pipe_test::run_pipe("exec baxter.world -o world=" + (saved / "world").string()).exit_code, 0);
  const std::string execute = "exec baxter.execute -i robot=" + (saved / "robot").string() + " -i world=" +
                              (saved / "world").string() + " -i bottom_up=" + term_dir +
                              " -p method=bottom_up -p bottle=compatibility/1 -p trials=2 -o trials=" +
                              (saved / "trials.json").string();
  const auto executed = pipe_test::run_pipe(execute);
  ASSERT_EQ(executed.exit_code, 0) << executed.output;
  EXPECT_EQ(io::read_json(saved / "trials.json")["trials"].size(), 2u);
  // A term no loaded plugin reads is refused, naming the file and the field or the missing archive.
  const std::string manifest_file = (saved / "term" / "manifest.json").string();
  nlohmann::json unknown = manifest;
  unknown["implementation"] = "nn.lstm_term";
  io::write_json(manifest_file, unknown);
  EXPECT_THAT(pipe_test::run_pipe(execute).output,
              HasSubstr(manifest_file + ": field 'implementation': no loaded plugin provides 'nn.lstm_term'"));
  nlohmann::json newer = manifest;
  newer["version"] = 2;
  io::write_json(manifest_file, newer);
  EXPECT_THAT(pipe_test::run_pipe(execute).output,
              HasSubstr(manifest_file + ": field 'version': nn.compatibility_term format version 2; plugin 'nn' 0.1.0 reads versions 1 to 1"));
  io::write_json(manifest_file, manifest);
  std::filesystem::remove(saved / "term" / "mapping" / "network.pt");
  const auto no_archive = pipe_test::run_pipe(execute);
  EXPECT_NE(no_archive.exit_code, 0);
  EXPECT_THAT(no_archive.output, HasSubstr("network directory '" + (saved / "term" / "mapping").string() + "' has no network.pt"));

  vocab::write_network(planner.get<NextActionPlanner>("planner")->network, saved / "mapping");
  EXPECT_THAT([&] { ::pipeline::testing::run_stage(load, {}, {{"directory", saved.path().string()}}); },
              ThrowsMessage<Error>(HasSubstr("expected 'embodiment_mapping/1'")));
}

TEST(NnStages, RobotTableWithoutAColumnIsRefused) {
  Table t;
  t.add("trial", std::vector<std::string>{"a"}).add("action", std::vector<std::string>{"twist"});
  EXPECT_THAT([&] { robot_samples(t); }, ThrowsMessage<Error>(HasSubstr("no column 'next_action'")));
}



}  // namespace
}  // namespace pipeline::nn
