#include "common.h"

#include "actions.h"

#include <pipe/error.h>
#include <pipe/io.h>

#include <fmt/format.h>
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
      test_fraction(param("test_fraction", 0.2, "Share of samples held out for the reported test figures.").range(0, 0.9)),
      validation_fraction(param("validation_fraction", 0.2, "Share of the rest used for early stopping.").range(0.01, 0.9)),
      split_seed(param<int64_t>("split_seed", 0,
                                "Seed of the human train/validation/test split; give the three training stages the "
                                "same value so that their test windows agree.")
                     .min(0)) {}

HumanSamples human_samples(const HumanWindows& windows) {
  HumanSamples h;
  h.pre = windows.pre;
  h.post = windows.post;
  h.current.assign(windows.action.data(), windows.action.data() + windows.action.size());
  h.next.assign(windows.next_action.data(), windows.next_action.data() + windows.next_action.size());
  h.validate("input 'windows'");
  return h;
}

namespace {
const std::vector<std::string> kStateColumns = {"Fx", "Fy", "Fz", "Tx", "Ty", "Tz", "gripper"};
}

RobotSamples robot_samples(const Table& table) {
  for (const char* column : {"trial", "action", "next_action", "Fx", "Fy", "Fz", "Tx", "Ty", "Tz", "gripper"})
    if (!table.has(column)) throw Error(fmt::format("input 'robot': the table has no column '{}'", column));
  RobotSamples s;
  s.trial = table.strings("trial");
  const auto& action = table.strings("action");
  const auto& next = table.strings("next_action");
  for (size_t i = 0; i < action.size(); ++i) {
    s.current.push_back(action_index(action[i], fmt::format("input 'robot', row {}, column action", i + 1)));
    s.next.push_back(action_index(next[i], fmt::format("input 'robot', row {}, column next_action", i + 1)));
  }
  s.post.resize(static_cast<Eigen::Index>(table.rows()), 7);
  for (size_t c = 0; c < kStateColumns.size(); ++c) {
    const auto& values = table.numbers(kStateColumns[c]);
    for (size_t r = 0; r < values.size(); ++r) s.post(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = values[r];
  }
  s.validate("input 'robot'");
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
  return t;
}

TrainingOptions training_options(const Context& ctx, const TrainingStage& stage) {
  TrainingOptions o;
  o.learning_rate = ctx.param(stage.learning_rate);
  o.weight_decay = ctx.param(stage.weight_decay);
  o.batch_size = ctx.param(stage.batch_size);
  o.max_epochs = ctx.param(stage.max_epochs);
  o.patience = ctx.param(stage.patience);
  return o;
}

Split human_split(const Context& ctx, const TrainingStage& stage, size_t windows) {
  return split_indices(windows, ctx.param(stage.test_fraction), ctx.param(stage.validation_fraction),
                       static_cast<uint64_t>(ctx.param(stage.split_seed)));
}

TorchThreads::TorchThreads(const Context& ctx) : previous_(at::get_num_threads()) {
  at::set_num_threads(static_cast<int>(std::max(1u, ctx.threads())));
}
TorchThreads::~TorchThreads() { at::set_num_threads(previous_); }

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
