#include "actions.h"
#include "baselines.h"
#include "common.h"
#include "compute_threads.h"
#include "planner.h"
#include "workflow.h"

#include <pipe/context.h>
#include <pipe/io.h>

#include <algorithm>
#include <chrono>

namespace pipeline::nn {

namespace {

// The reference classifier on the same windows: multinomial logistic regression (the planner
// with no hidden layer) on all 159 post-condition features and the current action, trained like
// the planner (same options, early stopping on the same validation windows, same refit).
double logistic_regression_accuracy(const HumanSamples& human, const std::vector<int64_t>& train,
                                    const std::vector<int64_t>& validation, const std::vector<int64_t>& test,
                                    PlannerOptions options, bool refitted) {
  options.hidden = {};
  options.predict_current = false;
  const auto part = [&](const std::vector<int64_t>& rows) {
    return PlannerSamples{select_rows(human.post, rows), select(human.current, rows), select(human.next, rows)};
  };
  const PlannerSamples validation_samples = part(validation);
  if (refitted) {
    // Its own early stopping first, on the training windows alone, as the planner had.
    std::vector<int64_t> first(train.size());
    const auto kept = std::set_difference(train.begin(), train.end(), validation.begin(), validation.end(), first.begin());
    first.erase(kept, first.end());
    const LossCurve curve = train_planner(part(first), validation_samples, options).curve;
    options.training = refit_options(options.training, curve);
  }
  const Planner lr(train_planner(part(train), validation_samples, options).network);
  const PlannerSamples t = part(test);
  return accuracy(t.next, lr.predict(t.codes, t.current));
}

}  // namespace

TrainPlanner::TrainPlanner()
    : TrainingStage("nn.train_planner",
                    "Learns the bottom-up action planner p(a_{k+1} | a_k, f_k) (feeling-the-force paper, section IV-C b, "
                    "Fig. 7b): a softmax classifier of the next action from the autoencoder's embedding of the "
                    "previous action's post-condition and a one-hot of the current action (8 + 13 = 21 -> 13), trained "
                    "with Adam on cross-entropy. Uses the same split_seed split as nn.train_autoencoder and reports "
                    "test accuracy next to the majority-class and current-action-only baselines, with the confusion "
                    "matrix. With joint the autoencoder is fine-tuned together with the planner, as the thesis "
                    "trains all elements simultaneously; output 'embedding' is the autoencoder to use with this planner. "
                    "predict_current adds the thesis's current-action head.",
                    {1e-2, 64, 3000, 150}) {}

void TrainPlanner::run(Context& ctx) const {
  const ComputeThreads threads(stage_threads(ctx, *this));
  const HumanSamples human = human_samples(*ctx.get(windows));
  const auto input = ctx.get(autoencoder);
  const TorchScriptNetwork& input_autoencoder = input->network;
  const Autoencoder initial(input_autoencoder, "input 'autoencoder'");
  const Split split = human_split(ctx, *this, human);

  PlannerOptions options;
  options.hidden = ctx.param(hidden);
  options.activation = ctx.param(activation);
  options.predict_current = ctx.param(predict_current);
  options.training = training_options(ctx, *this);
  options.seed = ctx.rng()();

  const auto start = std::chrono::steady_clock::now();
  PlannerResult result;
  LossCurve early_stopping;
  const bool refitted = ctx.param(refit);
  const auto refit_planner_options = [&] {
    PlannerOptions again = options;
    again.training = refit_options(options.training, early_stopping);
    return again;
  };
  auto tuned = std::make_shared<TactileAutoencoder>();
  // The validation fold's accuracy of the network early stopping kept (before any refit, which
  // learns from the validation fold): what a choice between settings may look at, unlike the test fold.
  double validation_accuracy = 0;
  const auto accuracy_on = [&](const TorchScriptNetwork& ae, const TorchScriptNetwork& planner_network,
                               const std::vector<int64_t>& rows) {
    const PlannerSamples s = planner_samples(Autoencoder(ae), human, rows);
    return accuracy(s.next, Planner(planner_network).predict(s.codes, s.current));
  };
  if (ctx.param(joint)) {
    const auto joint_samples = [&](const std::vector<int64_t>& rows) {
      return JointSamples{select_rows(human.post, rows), select(human.current, rows), select(human.next, rows)};
    };
    const auto train_jointly = [&](const std::vector<int64_t>& rows, const PlannerOptions& o, const char* name) {
      return train_planner_jointly(input_autoencoder, joint_samples(rows), joint_samples(split.validation), o,
                                   ctx.param(reconstruction_weight), ctx.param(input_noise),
                                   epoch_reporter(ctx, o.training.max_epochs, name));
    };
    JointPlannerResult r = train_jointly(split.train, options, "planner");
    early_stopping = r.planner.curve;
    validation_accuracy = accuracy_on(r.autoencoder, r.planner.network, split.validation);
    if (refitted) r = train_jointly(training_and_validation(split), refit_planner_options(), "planner refit");
    result = std::move(r.planner);
    tuned->network = std::move(r.autoencoder);
  } else {
    const PlannerSamples validation = planner_samples(initial, human, split.validation);
    result = train_planner(planner_samples(initial, human, split.train), validation, options,
                           epoch_reporter(ctx, options.training.max_epochs, "planner"));
    early_stopping = result.curve;
    validation_accuracy = accuracy_on(input_autoencoder, result.network, split.validation);
    if (refitted)
      result = train_planner(planner_samples(initial, human, training_and_validation(split)), validation,
                             refit_planner_options(), epoch_reporter(ctx, early_stopping.best_epoch + 1, "planner refit"));
    tuned->network = input_autoencoder;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // The time goes to the log, not into the metrics: a rerun must reproduce its outputs byte for byte.
  ctx.log().info("training took {:.1f} s on {} thread(s)", seconds, result.curve.threads);
  const Autoencoder encoder(tuned->network);
  // The baselines learn from the windows the final planner learnt from.
  const PlannerSamples train = planner_samples(encoder, human, refitted ? training_and_validation(split) : split.train);

  const Planner trained(result.network);
  nlohmann::json m = {{"windows", split_sizes(split, refitted)},
                      {"epochs", early_stopping.train.size()},
                      {"best_epoch", early_stopping.best_epoch + 1},
                      {"stopped_early", early_stopping.stopped_early},
                      {"refit", refitted},
                      {"training_threads", result.curve.threads},
                      {"validation_loss", early_stopping.best_validation()},
                      {"validation_accuracy", validation_accuracy}};
  // Evaluate on the held-out windows, or on the validation windows when nothing is held out.
  const auto& evaluated = split.test.empty() ? split.validation : split.test;
  m["evaluated_on"] = split.test.empty() ? "validation" : "test";
  // Which windows (0-based rows of input 'windows') were scored, so that another classifier can be
  // compared on exactly these folds (bench/nn/same_folds_sklearn.py).
  m["evaluated_windows"] = evaluated;
  const PlannerSamples test = planner_samples(encoder, human, evaluated);
  const std::vector<int> predicted = trained.predict(test.codes, test.current);
  m["accuracy"] = accuracy(test.next, predicted);
  m["majority_baseline_accuracy"] = accuracy(test.next, majority_baseline(train.next, test.next.size()));
  m["current_action_baseline_accuracy"] =
      accuracy(test.next, current_action_baseline(train.current, train.next, test.current));
  m["logistic_regression_accuracy"] =
      logistic_regression_accuracy(human, refitted ? training_and_validation(split) : split.train, split.validation,
                                   evaluated, options, refitted);
  if (options.predict_current)
    m["current_action_accuracy"] = accuracy(test.current, argmax_rows(trained.current_probabilities(test.codes)));
  nlohmann::json per_action = nlohmann::json::object();
  const auto& names = action_vocabulary();
  for (size_t a = 0; a < names.size(); ++a) {
    std::vector<int> truth, guess;
    for (size_t i = 0; i < test.current.size(); ++i)
      if (test.current[i] == static_cast<int>(a)) truth.push_back(test.next[i]), guess.push_back(predicted[i]);
    if (!truth.empty()) per_action[names[a]] = {{"samples", truth.size()}, {"accuracy", accuracy(truth, guess)}};
  }
  m["per_current_action"] = per_action;
  m["joint"] = ctx.param(joint);
  if (!split.test.empty())
    m["test_post_reconstruction_error"] = encoder.standardised_error(select_rows(human.post, split.test));
  result.network.description["training"]["metrics"] = m;
  ctx.log().info("planner: {} epochs in {:.1f} s, accuracy {:.3f} (majority {:.3f}, current action alone {:.3f})",
                 m["epochs"].get<size_t>(), seconds, m["accuracy"].get<double>(),
                 m["majority_baseline_accuracy"].get<double>(), m["current_action_baseline_accuracy"].get<double>());

  const Table confusion_matrix = confusion_table(test.next, predicted);
  write_loss_artifacts(ctx, result.curve, "planner: cross-entropy");
  io::write_csv(ctx.artifacts() / "confusion.csv", confusion_matrix);
  write_confusion_plot(ctx.artifacts() / "confusion.svg", test.next, predicted, "next action, test windows");

  auto value = std::make_shared<NextActionPlanner>();
  value->network = std::move(result.network);
  ctx.set(planner, std::shared_ptr<const NextActionPlanner>(value));
  ctx.set(embedding, std::shared_ptr<const TactileAutoencoder>(tuned));
  ctx.set(metrics, Json(m));
  ctx.set(confusion, confusion_matrix);
  ctx.set(loss_curve, loss_table(result.curve));
}

}  // namespace pipeline::nn
