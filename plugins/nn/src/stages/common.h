// What the training stages share: reading their inputs into the library's sample types, the
// training options from parameters, and the reports they write.
#pragma once

#include "stages.h"

#include "report.h"
#include "samples.h"
#include "training.h"

#include <pipe/context.h>

#include <string>

namespace pipeline::nn {

HumanSamples human_samples(const HumanWindows& windows);
// The table nn.read_robot writes; errors name the missing column or bad row.
RobotSamples robot_samples(const Table& table);
Table robot_table(const RobotSamples& samples);

TrainingOptions training_options(const Context& ctx, const TrainingStage& stage);
Split human_split(const Context& ctx, const TrainingStage& stage, size_t windows);
// Uses ctx.threads() for libtorch's intra-op pool for the lifetime of the guard.
class TorchThreads {
 public:
  explicit TorchThreads(const Context& ctx);
  ~TorchThreads();
  TorchThreads(const TorchThreads&) = delete;
  TorchThreads& operator=(const TorchThreads&) = delete;

 private:
  int previous_;
};

// Progress and cancellation once per epoch, and a log line every `every` epochs.
EpochCallback epoch_reporter(Context& ctx, int64_t max_epochs, const std::string& network);
// loss_curve.csv and loss_curve.svg in the artifact directory.
void write_loss_artifacts(Context& ctx, const LossCurve& curve, const std::string& title);

}  // namespace pipeline::nn
