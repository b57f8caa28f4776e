#include "actions.h"
#include "baselines.h"
#include "common.h"
#include "compute_threads.h"
#include "embodiment.h"
#include "workflow.h"

#include <pipe/context.h>
#include <pipe/error.h>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <set>

namespace pipeline::nn {

TrainEmbodiment::TrainEmbodiment()
    : TrainingStage("nn.train_embodiment",
                    "Learns the embodiment mapping s_h = phi_hat(s_r) (feeling-the-force paper, section IV-C c, Fig. 7c, "
                    "eq. 9): a network 7 -> 256 -> 8 from the robot's wrist wrench and gripper reading at an action's "
                    "post-condition to the autoencoder embedding of the human post-conditions of the same action and "
                    "next action. Robot samples are paired one-to-one with human windows per (action, next action) "
                    "cell and the pairs split into train, validation and test; by default each pair is trained "
                    "towards its cell's mean embedding (eq. 9 in expectation over the pairing), with the original "
                    "code's L2 penalty. Reports the test residual against the paired human embeddings and against "
                    "the cell means, each beside a constant predictor (the mean training target), and the planner's "
                    "next-action accuracy on mapped robot test states.",
                    {1e-3, 32, 5000, 200, 1e-3}) {}

void TrainEmbodiment::run(Context& ctx) const {
  const ComputeThreads threads(stage_threads(ctx, *this));
  const HumanSamples human = human_samples(*ctx.get(windows));
  const Autoencoder encoder(ctx.get(autoencoder)->network, "input 'autoencoder'");
  const Planner planner_network(ctx.get(planner)->network, "input 'planner'");
  if (planner_network.embedding_size() != encoder.embedding_size())
    throw Error(fmt::format("input 'planner' reads {}-d codes but the autoencoder makes {}-d ones",
                            planner_network.embedding_size(), encoder.embedding_size()));
  const RobotSamples robot_data = robot_samples(*ctx.get(robot));

  std::vector<int64_t> all_windows(human.size());
  for (size_t i = 0; i < human.size(); ++i) all_windows[i] = static_cast<int64_t>(i);
  const auto seed = static_cast<uint64_t>(ctx.param(split_seed));
  const bool by_execution = ctx.param(split) == "demonstration";
  const int folds_count = static_cast<int>(ctx.param(folds));
  if (by_execution && ctx.param(test_fold) >= folds_count)
    throw Error(fmt::format("parameter test_fold {} must be below folds ({})", ctx.param(test_fold), folds_count));
  const Split robot_split =
      by_execution ? fold_split(execution_folds(robot_data, folds_count, seed), folds_count, static_cast<int>(ctx.param(test_fold)))
                   : Split{};
  const EmbodimentData data =
      by_execution ? embodiment_data(encoder, human, all_windows, robot_data, robot_split, seed)
                   : embodiment_data(encoder, human, all_windows, robot_data, ctx.param(test_fraction),
                                     ctx.param(validation_fraction), seed);
  for (const auto& cell : data.pairing.unmatched) ctx.log().warn("no human window for robot cell {}", cell);

  EmbodimentOptions options;
  options.hidden = ctx.param(hidden);
  options.activation = ctx.param(activation);
  options.training = training_options(ctx, *this);
  options.seed = ctx.rng()();
  options.clamp_to_training_range = ctx.param(clamp_to_training_range);
  if (ctx.param(bias_noise)) {
    // The executions the (refitted) mapping learns from; a random pair split has none held out.
    const RobotSamples trained_on =
        by_execution ? select_samples(robot_data, ctx.param(refit) ? training_and_validation(robot_split) : robot_split.train)
                     : robot_data;
    try {
      options.wrench_noise = bias_spread(trained_on);
    } catch (const Error& e) {
      throw Error(fmt::format("parameter bias_noise: {} in input 'robot' (set bias_noise: false to train without it)", e.what()));
    }
    ctx.log().info("bias noise (sd of the wrench when 'move' ends, N and N m): {}",
                   fmt::join(options.wrench_noise.data(), options.wrench_noise.data() + 6, " "));
  }

  const auto& s = data.split;
  const Eigen::MatrixXd& target = data.targets(parse_embodiment_targets(ctx.param(targets)));
  const auto start = std::chrono::steady_clock::now();
  EmbodimentResult result = train_embodiment(select_rows(data.robot, s.train), select_rows(target, s.train),
                                             select_rows(data.robot, s.validation), select_rows(target, s.validation),
                                             options, epoch_reporter(ctx, options.training.max_epochs, "embodiment"));
  const LossCurve early_stopping = result.curve;
  const bool refitted = ctx.param(refit);
  if (refitted) {
    EmbodimentOptions again = options;
    again.training = refit_options(options.training, early_stopping);
    const std::vector<int64_t> rows = training_and_validation(s);
    result = train_embodiment(select_rows(data.robot, rows), select_rows(target, rows), select_rows(data.robot, s.validation),
                              select_rows(target, s.validation), again,
                              epoch_reporter(ctx, again.training.max_epochs, "embodiment refit"));
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // The time goes to the log, not into the metrics: a rerun must reproduce its outputs byte for byte.
  ctx.log().info("training took {:.1f} s on {} thread(s)", seconds, result.curve.threads);

  const Embodiment trained(result.network);
  nlohmann::json m = {{"robot_samples", robot_data.size()},
                      {"pairs", {{"train", s.train.size()}, {"validation", s.validation.size()}, {"test", s.test.size()}}},
                      {"robot_samples_unpaired", data.pairing.dropped_robot},
                      {"split", by_execution ? "execution" : "pair"},
                      {"epochs", early_stopping.train.size()},
                      {"best_epoch", early_stopping.best_epoch + 1},
                      {"stopped_early", early_stopping.stopped_early},
                      {"refit", refitted},
                      {"training_threads", result.curve.threads},
                      {"targets", ctx.param(targets)},
                      {"validation_residual", early_stopping.best_validation()}};
  const auto& evaluated = s.test.empty() ? s.validation : s.test;
  m["evaluated_on"] = s.test.empty() ? "validation" : "test";
  const Eigen::MatrixXd mapped = trained.map(select_rows(data.robot, evaluated));
  const EmbodimentScores scores = embodiment_scores(mapped, data, evaluated);
  m["residual"] = scores.residual;
  m["constant_predictor_residual"] = scores.constant_residual;
  m["cell_mean_residual"] = scores.cell_mean_residual;
  m["cell_mean_constant_predictor_residual"] = scores.cell_mean_constant_residual;
  const std::vector<int> current = select(data.current, evaluated), next = select(data.next, evaluated);
  m["mapped_next_action_accuracy"] = accuracy(next, planner_network.predict(mapped, current));
  m["current_action_next_action_accuracy"] =
      accuracy(next, current_action_baseline(human.current, human.next, current));
  m["human_code_next_action_accuracy"] =
      accuracy(next, planner_network.predict(select_rows(data.code, evaluated), current));
  // Robot samples of executions the mapping never saw, all of them (paired or not), and another day's.
  if (by_execution) {
    std::vector<int64_t> trained_on = robot_split.train;
    if (refitted) trained_on = training_and_validation(robot_split);
    const RobotSamples seen = select_samples(robot_data, trained_on);
    const RobotSamples held_out = select_samples(robot_data, robot_split.test);
    m["held_out_executions"] =
        transfer_scores(trained, planner_network, encoder, human, seen, held_out, held_out.post).to_json();
    if (ctx.has(other_day)) {
      const RobotSamples other = robot_samples(*ctx.get(other_day), "input 'other_day'");
      const bool calibrate = ctx.param(calibrate_days);
      const Eigen::MatrixXd states = calibrate ? calibrated_states(other, mean_rest(seen)) : other.post;
      m["other_day"] = transfer_scores(trained, planner_network, encoder, human, seen, other, states).to_json();
      m["other_day"]["executions"] = std::set<std::string>(other.trial.begin(), other.trial.end()).size();
      m["other_day"]["calibrated"] = calibrate;
      if (calibrate) {
        const Eigen::VectorXd shift = mean_rest(seen) - mean_rest(other);
        m["other_day"]["calibration_shift"] = std::vector<double>(shift.data(), shift.data() + shift.size());
      }
    }
    for (const char* part : {"held_out_executions", "other_day"})
      if (m.contains(part))
        ctx.log().info("embodiment, {}: residual {:.4g} (constant {:.4g}), next-action accuracy {:.3f} (current-action "
                       "prior {:.3f})",
                       part, m[part]["residual"].get<double>(), m[part]["constant_predictor_residual"].get<double>(),
                       m[part]["mapped_next_action_accuracy"].get<double>(),
                       m[part]["current_action_prior_accuracy"].get<double>());
  }
  result.network.description["training"]["metrics"] = m;
  ctx.log().info("embodiment: {} epochs in {:.1f} s, test residual {:.4g} (constant predictor {:.4g}), against cell "
                 "means {:.4g} ({:.4g}), next-action accuracy of mapped states {:.3f}",
                 m["epochs"].get<size_t>(), seconds, scores.residual, scores.constant_residual,
                 scores.cell_mean_residual, scores.cell_mean_constant_residual,
                 m["mapped_next_action_accuracy"].get<double>());
  write_loss_artifacts(ctx, result.curve, "embodiment mapping: mean squared residual in the embedding");

  auto value = std::make_shared<EmbodimentMapping>();
  value->network = std::move(result.network);
  ctx.set(mapping, std::shared_ptr<const EmbodimentMapping>(value));
  ctx.set(metrics, Json(m));
  ctx.set(loss_curve, loss_table(result.curve));
}

}  // namespace pipeline::nn
