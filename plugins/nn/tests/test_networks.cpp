// Unit tests of the three networks on small synthetic problems: shapes, falling loss, seeded
// determinism, TorchScript round trips, and clear errors for bad input.
#include "actions.h"
#include "autoencoder.h"
#include "bottom_up_term.h"
#include "compute_threads.h"
#include "embodiment.h"
#include "planner.h"
#include "term_codec.h"

#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/testing.h>
#include <pipe/vocab/models.h>

#include <test_env.h>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

namespace pipeline::nn {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// Features that live on a 3-d manifold inside 20 dimensions, with labels that depend on it.
struct Toy {
  Eigen::MatrixXd x;
  std::vector<int> current, next;
};
Toy toy(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  const Eigen::MatrixXd mix = Eigen::MatrixXd::NullaryExpr(3, 20, [&] { return normal(rng); });
  Toy t;
  t.x.resize(n, 20);
  for (int i = 0; i < n; ++i) {
    Eigen::RowVector3d z(normal(rng), normal(rng), normal(rng));
    t.x.row(i) = (z * mix).array().tanh().matrix() * 50.0 + Eigen::RowVectorXd::Constant(20, 10.0);
    t.current.push_back(1 + i % 3);
    t.next.push_back(z(0) > 0 ? 7 : (t.current.back() == 1 ? 4 : 8));
  }
  return t;
}

TrainingOptions quick(int64_t epochs) {
  TrainingOptions o;
  o.max_epochs = epochs;
  o.batch_size = 32;
  o.learning_rate = 1e-2;
  o.patience = epochs;
  return o;
}

AutoencoderResult toy_autoencoder(uint64_t seed, int64_t epochs = 60) {
  const Toy t = toy(160, 3);
  AutoencoderOptions o;
  o.hidden = {16};
  o.embedding = 4;
  o.seed = seed;
  o.training = quick(epochs);
  return train_autoencoder(t.x.topRows(128), t.x.bottomRows(32), o);
}

std::vector<torch::Tensor> parameters_of(const TorchScriptNetwork& n) {
  std::istringstream in(n.torchscript);
  auto m = torch::jit::load(in);
  std::vector<torch::Tensor> out;
  for (const auto& p : m.parameters()) out.push_back(p.clone());
  return out;
}

class NnNetworks : public ::testing::Test {
 protected:
  void SetUp() override { at::set_num_threads(1); }
};

TEST_F(NnNetworks, SmallNetworksTrainOnOneThreadUnlessTold) {
  EXPECT_EQ(training_threads(25'000, 64, 2), 1);  // the tactile autoencoder
  EXPECT_EQ(training_threads(10'000'000, 64, 2), 2);
  EXPECT_EQ(training_threads(10'000'000, 64, 0), 1);

  const Toy t = toy(160, 3);
  AutoencoderOptions o;
  o.hidden = {16};
  o.embedding = 4;
  o.training = quick(3);
  o.training.available_threads = 2;
  EXPECT_EQ(train_autoencoder(t.x.topRows(128), t.x.bottomRows(32), o).curve.threads, 1);
  o.training.threads = 2;
  EXPECT_EQ(train_autoencoder(t.x.topRows(128), t.x.bottomRows(32), o).curve.threads, 2);
  EXPECT_EQ(at::get_num_threads(), 1) << "the training restores the caller's thread count";
}

TEST_F(NnNetworks, ARefitRunsTheKeptEpochsAndKeepsTheLastWeights) {
  LossCurve first;
  first.train = first.validation = {3, 2, 1, 1.5};
  first.best_epoch = 2;
  const TrainingOptions o = refit_options(quick(100), first);
  EXPECT_EQ(o.max_epochs, 3);
  EXPECT_GT(o.patience, o.max_epochs);
  EXPECT_FALSE(o.restore_best);

  const Toy t = toy(160, 3);
  AutoencoderOptions a;
  a.hidden = {16};
  a.embedding = 4;
  a.training = o;
  const AutoencoderResult r = train_autoencoder(t.x.topRows(128), t.x.bottomRows(32), a);
  EXPECT_EQ(r.curve.train.size(), 3u);
}

// Python's torch (Debian python3-torch) runs the exported archives with the same outputs, and an
// archive saved from Python loads here. Skips when /usr/bin/python3 has no torch.
TEST_F(NnNetworks, ArchivesRunInPythonTorchAndPythonArchivesLoadHere) {
  // find_spec looks for the module without importing it (an import of torch takes seconds).
  if (std::system("/usr/bin/python3 -c 'import importlib.util, sys; sys.exit(importlib.util.find_spec(\"torch\") is None)' "
                  "> /dev/null 2>&1") != 0)
    GTEST_SKIP() << "/usr/bin/python3 cannot import torch (Debian package python3-torch)";
  const AutoencoderResult trained = toy_autoencoder(4, 5);
  const Toy t = toy(12, 9);
  pipe_test::TempDir dir;
  vocab::write_network(trained.network, dir / "autoencoder");
  {
    std::ofstream inputs(dir / "x.csv");
    inputs.precision(17);
    for (Eigen::Index r = 0; r < t.x.rows(); ++r)
      for (Eigen::Index c = 0; c < t.x.cols(); ++c) inputs << t.x(r, c) << (c + 1 < t.x.cols() ? "," : "\n");
  }
  const std::string script = (pipe_test::source_dir() / "plugins" / "nn" / "tests" / "python" / "run_archive.py").string();
  const std::string command = fmt::format("/usr/bin/python3 {} {} encode {} {} {}", script,
                                          (dir / "autoencoder" / "network.pt").string(), (dir / "x.csv").string(),
                                          (dir / "codes.csv").string(), (dir / "resaved.pt").string());
  ASSERT_EQ(std::system(command.c_str()), 0) << command;

  // The C++ side's float32 codes, widened to double, and Python's, read back exactly.
  const Eigen::MatrixXd codes = Autoencoder(trained.network).encode(t.x);
  std::ifstream python_codes(dir / "codes.csv");
  Eigen::Index row = 0;
  for (std::string line; std::getline(python_codes, line); ++row) {
    std::stringstream cells(line);
    Eigen::Index col = 0;
    for (std::string cell; std::getline(cells, cell, ','); ++col)
      EXPECT_EQ(std::strtod(cell.c_str(), nullptr), codes(row, col)) << "row " << row << ", code " << col;
    EXPECT_EQ(col, codes.cols());
  }
  EXPECT_EQ(row, codes.rows());

  // The archive Python saved, with the plugin's description, is accepted and computes the same.
  TorchScriptNetwork resaved = trained.network;
  resaved.torchscript = io::read_file(dir / "resaved.pt");
  EXPECT_TRUE(Autoencoder(resaved).encode(t.x) == codes);
}

TEST_F(NnNetworks, AutoencoderShapesAndFallingLoss) {
  const AutoencoderResult r = toy_autoencoder(1);
  ASSERT_EQ(r.curve.train.size(), 60u);
  EXPECT_LT(r.curve.validation[static_cast<size_t>(r.curve.best_epoch)], 0.5 * r.curve.validation.front());
  EXPECT_LT(r.curve.train.back(), 0.5 * r.curve.train.front());
  const Autoencoder ae(r.network);
  const Toy t = toy(10, 3);
  EXPECT_EQ(ae.input_size(), 20);
  EXPECT_EQ(ae.embedding_size(), 4);
  const Eigen::MatrixXd code = ae.encode(t.x);
  EXPECT_EQ(code.rows(), 10);
  EXPECT_EQ(code.cols(), 4);
  EXPECT_GT(code.minCoeff(), 0.0);  // sigmoid code
  EXPECT_LT(code.maxCoeff(), 1.0);
  EXPECT_EQ(ae.reconstruct(t.x).cols(), 20);
  // Better than the constant (mean) predictor, whose standardised error is about 1.
  EXPECT_LT(ae.standardised_error(t.x), 0.6);
  EXPECT_EQ(r.network.description["normalisation"]["mean"].size(), 20u);
}

TEST_F(NnNetworks, SameSeedSameWeightsOtherSeedOtherWeights) {
  const auto a = parameters_of(toy_autoencoder(5, 15).network);
  const auto b = parameters_of(toy_autoencoder(5, 15).network);
  const auto c = parameters_of(toy_autoencoder(6, 15).network);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(torch::equal(a[i], b[i])) << "parameter " << i;
  bool differs = false;
  for (size_t i = 0; i < a.size(); ++i) differs = differs || !torch::equal(a[i], c[i]);
  EXPECT_TRUE(differs);
}

TEST_F(NnNetworks, TorchScriptRoundTripThroughTheCodecGivesIdenticalOutputs) {
  const AutoencoderResult r = toy_autoencoder(2, 10);
  pipe_test::TempDir dir;
  vocab::write_network(r.network, dir / "ae");
  EXPECT_TRUE(std::filesystem::exists(dir / "ae" / "network.pt"));
  const TorchScriptNetwork back = vocab::read_network(dir / "ae");
  EXPECT_EQ(back.torchscript, r.network.torchscript);
  const Toy t = toy(25, 4);
  const Eigen::MatrixXd before = Autoencoder(r.network).encode(t.x);
  const Eigen::MatrixXd after = Autoencoder(back).encode(t.x);
  EXPECT_EQ((before - after).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((Autoencoder(r.network).reconstruct(t.x) - Autoencoder(back).reconstruct(t.x)).cwiseAbs().maxCoeff(), 0.0);
}

TEST_F(NnNetworks, PlannerLearnsTheLabelsAndItsProbabilitiesSumToOne) {
  const Toy t = toy(200, 3);  // the autoencoder was trained on the first 160 of these
  const Autoencoder ae(toy_autoencoder(1).network);
  PlannerSamples train{ae.encode(t.x.topRows(150)), {t.current.begin(), t.current.begin() + 150}, {t.next.begin(), t.next.begin() + 150}};
  PlannerSamples val{ae.encode(t.x.bottomRows(50)), {t.current.begin() + 150, t.current.end()}, {t.next.begin() + 150, t.next.end()}};
  PlannerOptions o;
  o.training = quick(150);
  o.predict_current = true;
  const PlannerResult r = train_planner(train, val, o);
  EXPECT_LT(r.curve.best_validation(), 0.5 * r.curve.validation.front());
  const Planner p(r.network);
  EXPECT_EQ(p.actions().size(), 13u);
  const Eigen::MatrixXd prob = p.probabilities(val.codes, val.current);
  ASSERT_EQ(prob.cols(), 13);
  for (Eigen::Index i = 0; i < prob.rows(); ++i) EXPECT_NEAR(prob.row(i).sum(), 1.0, 1e-5);
  const auto predicted = p.predict(val.codes, val.current);
  int right = 0;
  for (size_t i = 0; i < predicted.size(); ++i) right += predicted[i] == val.next[i];
  EXPECT_GT(right, 40);  // of 50
  EXPECT_EQ(p.current_probabilities(val.codes).cols(), 13);
}

TEST_F(NnNetworks, PlannerStandardisesTheCurrentActionLikeTheCodes) {
  // The one-hot current action enters the classifier with its training rows' mean and sd, as the
  // codes do, and the archive carries both so that callers pass a plain one-hot.
  const Toy t = toy(200, 3);
  const Autoencoder ae(toy_autoencoder(1).network);
  PlannerSamples train{ae.encode(t.x.topRows(150)), {t.current.begin(), t.current.begin() + 150}, {t.next.begin(), t.next.begin() + 150}};
  train.current[0] = 5;  // one window of a rare action: 1 of 150
  PlannerSamples val{ae.encode(t.x.bottomRows(50)), {t.current.begin() + 150, t.current.end()}, {t.next.begin() + 150, t.next.end()}};
  PlannerOptions o;
  o.training = quick(5);
  const PlannerResult r = train_planner(train, val, o);
  const auto& stored = r.network.description.at("current_normalisation");
  std::istringstream in(r.network.torchscript);
  const auto module = torch::jit::load(in);
  const auto mean = module.attr("current_mean").toTensor(), sd = module.attr("current_std").toTensor();
  ASSERT_EQ(mean.numel(), 13);
  for (int a = 0; a < 13; ++a) {
    const double p = static_cast<double>(std::count(train.current.begin(), train.current.end(), a)) / 150.0;
    const double expected_sd = p > 0 ? std::sqrt(p * (1 - p)) : 1.0;  // an unseen action passes through
    EXPECT_NEAR(stored["mean"][static_cast<size_t>(a)].get<double>(), p, 1e-12) << a;
    EXPECT_NEAR(stored["std"][static_cast<size_t>(a)].get<double>(), expected_sd, 1e-12) << a;
    EXPECT_NEAR(mean[a].item<double>(), p, 1e-6) << a;
    EXPECT_NEAR(sd[a].item<double>(), expected_sd, 1e-6) << a;
  }
  // The archive takes the plain one-hot, also of an action it never saw as current.
  const Eigen::MatrixXd prob = Planner(r.network).probabilities(val.codes.topRows(1), {9});
  EXPECT_NEAR(prob.sum(), 1.0, 1e-5);
}

TEST_F(NnNetworks, EmbodimentBeatsAConstantPredictorAndFeedsTheBottomUpTerm) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd robot(240, 7), code(240, 4);
  for (int i = 0; i < 240; ++i) {
    for (int c = 0; c < 7; ++c) robot(i, c) = normal(rng) * (c == 6 ? 40.0 : 5.0) + (c == 6 ? 70.0 : 0.0);
    for (int c = 0; c < 4; ++c) code(i, c) = 0.5 + 0.3 * std::tanh(0.2 * robot(i, c) - 0.01 * robot(i, 6) + 0.05 * normal(rng));
  }
  EmbodimentOptions o;
  o.hidden = {32};
  o.training = quick(120);
  o.training.learning_rate = 3e-3;
  const EmbodimentResult r = train_embodiment(robot.topRows(180), code.topRows(180), robot.bottomRows(60), code.bottomRows(60), o);
  const Embodiment e(r.network);
  const Eigen::MatrixXd mapped = e.map(robot.bottomRows(60));
  const double residual = (mapped - code.bottomRows(60)).array().square().mean();
  const double constant = (code.bottomRows(60).rowwise() - code.topRows(180).colwise().mean()).array().square().mean();
  EXPECT_LT(residual, 0.5 * constant);

  // The bottom-up term composes mapping and planner.
  PlannerSamples train{code.topRows(180), std::vector<int>(180, 7), {}}, val{code.bottomRows(60), std::vector<int>(60, 7), {}};
  for (int i = 0; i < 240; ++i) (i < 180 ? train.next : val.next).push_back(code(i, 0) > 0.5 ? 10 : 9);
  PlannerOptions po;
  po.training = quick(30);
  const PlannerResult planner = train_planner(train, val, po);
  const NeuralBottomUpTerm term(planner.network, r.network);
  const Distribution d = term.next(robot.row(0).transpose(), "twist");
  ASSERT_EQ(d.probabilities.size(), 13u);
  double sum = 0;
  for (const auto& [name, p] : d.probabilities) sum += p;
  EXPECT_NEAR(sum, 1.0, 1e-5);
  EXPECT_THAT([&] { term.next(Eigen::VectorXd::Zero(6), "twist"); }, ThrowsMessage<Error>(HasSubstr("6 values, expected 7")));
  EXPECT_THAT([&] { term.next(robot.row(0).transpose(), "juggle"); }, ThrowsMessage<Error>(HasSubstr("unknown action 'juggle'")));
  Eigen::VectorXd nan_obs = robot.row(0).transpose();
  nan_obs(2) = std::nan("");
  EXPECT_THAT([&] { term.next(nan_obs, "twist"); }, ThrowsMessage<Error>(HasSubstr("not finite")));

  // Saved and read back, as pipe exec and the cache do, the term answers bit for bit the same.
  pipe_test::TempDir dir;
  const auto back = ::pipeline::testing::round_trip(term, dir.path(), "nn", register_term_codec);
  EXPECT_EQ(io::read_file(dir / "value" / "planner" / "network.pt"), planner.network.torchscript);
  EXPECT_EQ(io::read_file(dir / "value" / "mapping" / "network.pt"), r.network.torchscript);
  EXPECT_EQ(io::read_json(dir / "value" / "manifest.json")["implementation"], kBottomUpTermImplementation);
  for (Eigen::Index i = 0; i < robot.rows(); i += 7)
    for (const std::string& action : action_vocabulary())
      EXPECT_EQ(back->next(robot.row(i).transpose(), action).probabilities, term.next(robot.row(i).transpose(), action).probabilities)
          << "row " << i << ", " << action;
}

// The mapping clamps its standardised inputs to the range of its training states, so a reading far
// beyond them (another day's wind-up torque, an unseen cap size) answers as the nearest training
// edge instead of a linear extrapolation; inside the range the clamp changes nothing.
TEST_F(NnNetworks, EmbodimentClampsStatesBeyondItsTrainingRange) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> uniform(-1, 1);
  Eigen::MatrixXd robot(200, 7), code(200, 3);
  for (int i = 0; i < 200; ++i) {
    for (int c = 0; c < 7; ++c) robot(i, c) = uniform(rng) * (c == 6 ? 50.0 : 4.0) + (c == 6 ? 70.0 : -2.0);
    for (int c = 0; c < 3; ++c) code(i, c) = 0.2 * robot(i, c) + 0.01 * robot(i, 6);
  }
  // Validation rows inside the training rows' range, so both trainings see the same losses.
  Eigen::MatrixXd train = robot.topRows(160), validation = robot.bottomRows(40);
  for (int c = 0; c < 7; ++c) {
    train(0, c) = c == 6 ? 20.0 : -6.0;
    train(1, c) = c == 6 ? 120.0 : 2.0;
  }
  EmbodimentOptions o;
  o.hidden = {16};
  o.training = quick(40);
  o.training.learning_rate = 3e-3;
  const EmbodimentResult clamped = train_embodiment(train, code.topRows(160), validation, code.bottomRows(40), o);
  o.clamp_to_training_range = false;
  const EmbodimentResult free = train_embodiment(train, code.topRows(160), validation, code.bottomRows(40), o);
  const Embodiment with(clamped.network), without(free.network);
  EXPECT_EQ(with.map(validation), without.map(validation)) << "inside the training range the clamp changes nothing";
  EXPECT_TRUE(clamped.network.description["clamped_to_training_range"].get<bool>());
  EXPECT_EQ(clamped.network.description["training_range"]["high"].size(), 7u);

  // Training noise of the sensor bias's spread (six values, Fx..Tz) trains another network from the
  // same seed; any other count is refused.
  o.clamp_to_training_range = true;
  o.wrench_noise = Eigen::RowVectorXd::Constant(6, 0.5);
  const Embodiment noisy(train_embodiment(train, code.topRows(160), validation, code.bottomRows(40), o).network);
  EXPECT_GT((noisy.map(validation) - with.map(validation)).cwiseAbs().maxCoeff(), 1e-4);
  o.wrench_noise = Eigen::RowVectorXd::Constant(5, 0.5);
  EXPECT_THAT([&] { train_embodiment(train, code.topRows(160), validation, code.bottomRows(40), o); },
              ThrowsMessage<Error>(HasSubstr("wrench noise has 5 values")));

  // Far past the training edge on Tz (column 5) and the gripper: the same as at the edge.
  Eigen::MatrixXd edge = validation.topRows(1), beyond = edge;
  edge(0, 5) = train.col(5).maxCoeff();
  edge(0, 6) = train.col(6).maxCoeff();
  beyond(0, 5) = edge(0, 5) + 40.0;
  beyond(0, 6) = edge(0, 6) + 500.0;
  EXPECT_LT((with.map(beyond) - with.map(edge)).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_GT((without.map(beyond) - without.map(edge)).cwiseAbs().maxCoeff(), 0.1) << "unclamped, the mapping extrapolates";
}

// The sensor bias's spread is measured where only the bias varies: the still, open, contact-free
// ends of `move`, pooled within each next action, so how the cells differ does not count.
TEST_F(NnNetworks, BiasSpreadIsThePooledSpreadOfTheWrenchWhenMoveEnds) {
  const int move = action_index("move", "test"), grasp = action_index("grasp_right", "test"),
            push = action_index("push", "test"), twist = action_index("twist", "test");
  RobotSamples r;
  r.post = Eigen::MatrixXd::Zero(7, 7);
  r.current = {move, move, move, move, move, twist, move};
  r.next = {grasp, grasp, push, push, push, grasp, twist};
  r.trial = std::vector<std::string>(7, "t");
  // move -> grasp_right: Fx -1, +1; move -> push: Fx 10, 12, 14 (an offset of the cell); the twist
  // and the lone move -> twist do not count.
  r.post.col(0) << -1, 1, 10, 12, 14, 500, -300;
  r.post.col(5) << 0.2, 0.2, 3, 3, 3, 9, 9;
  const Eigen::RowVectorXd spread = bias_spread(r);
  ASSERT_EQ(spread.size(), 6);
  // Pooled: (2 + 8) squared deviations over (1 + 2) degrees of freedom.
  EXPECT_NEAR(spread(0), std::sqrt(10.0 / 3.0), 1e-12);
  EXPECT_NEAR(spread(5), 0.0, 1e-12);
  r.post.block(2, 0, 3, 6).array() += 7.0;  // the whole push cell moved: the same spread
  EXPECT_NEAR(bias_spread(r)(0), std::sqrt(10.0 / 3.0), 1e-12);
  r.current = {move, twist, move, twist, twist, twist, move};
  EXPECT_THAT([&] { bias_spread(r); }, ThrowsMessage<Error>(HasSubstr("no two robot samples after 'move'")));
}

TEST_F(NnNetworks, BadInputGivesClearErrors) {
  const AutoencoderResult r = toy_autoencoder(1, 5);
  const Autoencoder ae(r.network, "input 'autoencoder'");
  EXPECT_THAT([&] { ae.encode(Eigen::MatrixXd::Zero(3, 19)); },
              ThrowsMessage<Error>(HasSubstr("19 features a row, the network expects 20")));
  Eigen::MatrixXd nan = Eigen::MatrixXd::Zero(3, 20);
  nan(1, 4) = std::nan("");
  EXPECT_THAT([&] { ae.encode(nan); }, ThrowsMessage<Error>(HasSubstr("row 1 feature 4 is not finite")));
  // A network of another architecture.
  EXPECT_THAT([&] { Planner p(r.network, "input 'planner'"); },
              ThrowsMessage<Error>(HasSubstr("architecture is 'tactile_autoencoder/1', expected 'next_action_planner/1'")));
  // An archive that is not TorchScript.
  TorchScriptNetwork broken = r.network;
  broken.torchscript = "not a zip file";
  EXPECT_THAT([&] { Autoencoder a(broken, "model"); }, ThrowsMessage<Error>(HasSubstr("not a readable TorchScript archive")));
  // A description claiming the right architecture over an archive that lacks its methods.
  TorchScriptNetwork relabelled = r.network;
  relabelled.description["architecture"] = kEmbodimentArchitecture;
  // It has forward(), but its sizes say 20 inputs:
  EXPECT_THAT([&] { Embodiment e(relabelled); }, ThrowsMessage<Error>(HasSubstr("20 robot features, expected 7")));
  relabelled.description["architecture"] = kPlannerArchitecture;
  EXPECT_THAT([&] { Planner p(relabelled); }, ThrowsMessage<Error>(HasSubstr("no method 'probabilities'")));
  // Training data with NaN.
  AutoencoderOptions o;
  o.training = quick(2);
  EXPECT_THAT([&] { train_autoencoder(nan, nan, o); }, ThrowsMessage<Error>(HasSubstr("not finite")));
  pipe_test::TempDir dir;
  EXPECT_THAT([&] { vocab::read_network(dir.path()); }, ThrowsMessage<Error>(HasSubstr("has no network.pt")));
}

}  // namespace
}  // namespace pipeline::nn
