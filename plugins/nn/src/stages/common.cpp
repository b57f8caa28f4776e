#include "common.h"

#include "actions.h"

#include <pipe/error.h>
#include <pipe/io.h>

#include <fmt/format.h>

#include <algorithm>
#include <torch/torch.h>

namespace pipeline::nn {

TrainingStage::TrainingStage(std::string name, std::string doc, Defaults d)
    : Stage(std::move(name), std::move(doc)),
      learning_rate(param("learning_rate", d.learning_rate, "Adam step size.").range(1e-6, 1.0)),
      weight_decay(param("weight_decay", d.weight_decay, "Adam L2 penalty on all parameters.").range(0, 1)),
      batch_size(param<int64_t>("batch_size", d.batch_size, "Minibatch size.").range(1, 100000)),
      max_epochs(param<int64_t>("max_epochs", d.max_epochs, "Cap on passes over the training set.").range(1, 1000000)),
      patience(param<int64_t>("patience", d.patience, "Stop after this many epochs without a better validation loss.")
                   .range(1, 1000000)),
      test_fraction(param("test_fraction", 0.2,
                          "Share of samples held out for the reported test figures (robot pairs, and human windows "
                          "with split: window).")
                        .range(0, 0.9)),
      validation_fraction(param("validation_fraction", 0.2, "Share of the rest used for early stopping (as test_fraction).")
                              .range(0.01, 0.9)),
      threads(param<int64_t>("threads", 0,
                             "Threads of libtorch and OpenBLAS while training, at most --jobs; 0: one unless the "
                             "network's work per minibatch is large (these networks are faster on one).")
                  .range(0, 1024)),
      split_seed(param<int64_t>("split_seed", 0,
                                "Seed of the human train/validation/test split; give the three training stages the "
                                "same value so that their test windows agree.")
                     .min(0)),
      split(param("split", "demonstration",
                  "How samples are held out: whole demonstrations (for the mapping, whole robot executions) in "
                  "stratified folds (test = fold test_fold, early stopping on the next fold), or single windows "
                  "(random pairs) by test_fraction / validation_fraction, which puts parts of one demonstration "
                  "on both sides.")
                .choices({"demonstration", "window"})),
      folds(param<int64_t>("folds", 5, "Folds of demonstrations (split: demonstration); 5 holds out 20 %.").range(2, 65)),
      test_fold(param<int64_t>("test_fold", 0, "The held-out fold (split: demonstration).").min(0)),
      refit(param("refit", true,
                  "After early stopping, train again from the same seed on the training and validation windows "
                  "together for the epochs it kept, so that the network learns from all but the test windows.")) {}

HumanSamples human_samples(const HumanWindows& windows) {
  HumanSamples h;
  h.pre = windows.pre;
  h.post = windows.post;
  h.current.assign(windows.action.data(), windows.action.data() + windows.action.size());
  h.next.assign(windows.next_action.data(), windows.next_action.data() + windows.next_action.size());
  h.validate("input 'windows'");
  if (windows.demonstration.size() == static_cast<size_t>(windows.pairs()))
    h.demonstration = demonstration_ids(windows.demonstration);
  else if (windows.pre_time.size() == windows.pairs())
    h.demonstration = demonstration_ids(std::vector<double>(windows.pre_time.data(), windows.pre_time.data() + windows.pre_time.size()),
                                        h.current, h.next, "input 'windows'");
  return h;
}

namespace {
const std::vector<std::string> kStateColumns = {"Fx", "Fy", "Fz", "Tx", "Ty", "Tz", "gripper"};
// The wrench in the first row of the sample's execution (RobotSamples::rest).
const std::vector<std::string> kRestColumns = {"rest_Fx", "rest_Fy", "rest_Fz", "rest_Tx", "rest_Ty", "rest_Tz"};
}

RobotSamples robot_samples(const Table& table, const std::string& what) {
  for (const char* column : {"trial", "action", "next_action", "Fx", "Fy", "Fz", "Tx", "Ty", "Tz", "gripper"})
    if (!table.has(column)) throw Error(fmt::format("{}: the table has no column '{}'", what, column));
  RobotSamples s;
  s.trial = table.strings("trial");
  const auto& action = table.strings("action");
  const auto& next = table.strings("next_action");
  for (size_t i = 0; i < action.size(); ++i) {
    s.current.push_back(action_index(action[i], fmt::format("{}, row {}, column action", what, i + 1)));
    s.next.push_back(action_index(next[i], fmt::format("{}, row {}, column next_action", what, i + 1)));
  }
  s.post.resize(static_cast<Eigen::Index>(table.rows()), 7);
  for (size_t c = 0; c < kStateColumns.size(); ++c) {
    const auto& values = table.numbers(kStateColumns[c]);
    for (size_t r = 0; r < values.size(); ++r) s.post(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = values[r];
  }
  if (std::all_of(kRestColumns.begin(), kRestColumns.end(), [&](const std::string& c) { return table.has(c); })) {
    s.rest.resize(static_cast<Eigen::Index>(table.rows()), 6);
    for (size_t c = 0; c < kRestColumns.size(); ++c) {
      const auto& values = table.numbers(kRestColumns[c]);
      for (size_t r = 0; r < values.size(); ++r) s.rest(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = values[r];
    }
  }
  s.validate(what);
  return s;
}

Table robot_table(const RobotSamples& samples) {
  const auto& names = action_vocabulary();
  std::vector<std::string> action, next;
  for (size_t i = 0; i < samples.size(); ++i) {
    action.push_back(names[static_cast<size_t>(samples.current[i])]);
    next.push_back(names[static_cast<size_t>(samples.next[i])]);
  }
  Table t;
  t.add("trial", samples.trial).add("action", action).add("next_action", next);
  for (size_t c = 0; c < kStateColumns.size(); ++c) {
    const Eigen::VectorXd col = samples.post.col(static_cast<Eigen::Index>(c));
    t.add(kStateColumns[c], std::vector<double>(col.data(), col.data() + col.size()));
  }
  if (samples.rest.rows() == samples.post.rows())
    for (size_t c = 0; c < kRestColumns.size(); ++c) {
      const Eigen::VectorXd col = samples.rest.col(static_cast<Eigen::Index>(c));
      t.add(kRestColumns[c], std::vector<double>(col.data(), col.data() + col.size()));
    }
  return t;
}

TrainingOptions training_options(const Context& ctx, const TrainingStage& stage) {
  TrainingOptions o;
  o.learning_rate = ctx.param(stage.learning_rate);
  o.weight_decay = ctx.param(stage.weight_decay);
  o.batch_size = ctx.param(stage.batch_size);
  o.max_epochs = ctx.param(stage.max_epochs);
  o.patience = ctx.param(stage.patience);
  o.available_threads = static_cast<int>(std::max(1u, ctx.threads()));
  if (ctx.param(stage.threads) > 0) o.threads = stage_threads(ctx, stage);
  return o;
}

Split human_split(const Context& ctx, const TrainingStage& stage, const HumanSamples& human) {
  const auto seed = static_cast<uint64_t>(ctx.param(stage.split_seed));
  if (ctx.param(stage.split) == "window")
    return split_indices(human.size(), ctx.param(stage.test_fraction), ctx.param(stage.validation_fraction), seed);
  if (human.demonstration.empty())
    throw Error("input 'windows' has no window times, so its demonstrations are unknown: use split: window");
  const int folds = static_cast<int>(ctx.param(stage.folds));
  if (ctx.param(stage.test_fold) >= folds)
    throw Error(fmt::format("parameter test_fold {} must be below folds ({})", ctx.param(stage.test_fold), folds));
  return fold_split(demonstration_folds(human.demonstration, human.current, folds, seed), folds,
                    static_cast<int>(ctx.param(stage.test_fold)));
}

nlohmann::json split_sizes(const Split& split, bool refitted) {
  return {{"train", split.train.size()},
          {"validation", split.validation.size()},
          {"test", split.test.size()},
          {"final_training", refitted ? split.train.size() + split.validation.size() : split.train.size()}};
}

std::vector<int64_t> training_and_validation(const Split& split) {
  std::vector<int64_t> rows = split.train;
  rows.insert(rows.end(), split.validation.begin(), split.validation.end());
  std::sort(rows.begin(), rows.end());
  return rows;
}

int stage_threads(const Context& ctx, const TrainingStage& stage) {
  const auto set = ctx.param(stage.threads);
  return set > 0 ? static_cast<int>(std::min<int64_t>(set, std::max(1u, ctx.threads()))) : 1;
}

EpochCallback epoch_reporter(Context& ctx, int64_t max_epochs, const std::string& network) {
  return [&ctx, max_epochs, network](int64_t epoch, const LossCurve& curve) {
    ctx.check_cancelled();
    ctx.progress(static_cast<double>(epoch + 1) / static_cast<double>(max_epochs), network);
    if ((epoch + 1) % 200 == 0)
      ctx.log().info("{} epoch {}: train {:.5g}, validation {:.5g} (best {:.5g} at epoch {})", network, epoch + 1,
                     curve.train.back(), curve.validation.back(), curve.best_validation(), curve.best_epoch + 1);
  };
}

void write_loss_artifacts(Context& ctx, const LossCurve& curve, const std::string& title) {
  io::write_csv(ctx.artifacts() / "loss_curve.csv", loss_table(curve));
  write_loss_plot(ctx.artifacts() / "loss_curve.svg", curve, title);
}

}  // namespace pipeline::nn
