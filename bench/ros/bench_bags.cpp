// Writing and reading glove recordings as bags in the glove driver's layout: frames per second of
// a 40 Hz glove (one frame = an fsr_glove/glove and a 15-pose PoseArray, resampled onto one clock
// when read), e.g. a 2-minute demonstration is 4800 frames.
#include "glove_bag.h"

#include <benchmark/benchmark.h>

#include <unistd.h>

#include <random>

namespace {

using namespace pipeline;
using namespace pipeline::rosbridge;

GloveRecording recording(int frames) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  GloveRecording r;
  r.id = "bench";
  r.time = Eigen::VectorXd::LinSpaced(frames, 0, 0.025 * (frames - 1));
  r.force_unit = ForceUnit::firmware;
  r.voltages = Eigen::MatrixXd::NullaryExpr(frames, GloveLayout::kForceSensors, [&] { return 20 * u(rng); });
  r.quaternions = Eigen::MatrixXd::NullaryExpr(frames, 4 * GloveLayout::kImus, [&] { return u(rng); });
  for (Eigen::Index k = 0; k < frames; ++k)
    for (int i = 0; i < GloveLayout::kImus; ++i) r.quaternions.block<1, 4>(k, 4 * i).normalize();
  return r;
}

std::filesystem::path bag_path() {
  return std::filesystem::temp_directory_path() / ("pipe-bench-" + std::to_string(::getpid()) + ".bag");
}

void BM_WriteGloveBag(benchmark::State& state) {
  const GloveRecording r = recording(static_cast<int>(state.range(0)));
  const auto file = bag_path();
  for (auto _ : state) {
    BagFile bag(file, rosbag::bagmode::Write);
    write_glove_bag(bag.get(), r, {});
  }
  std::filesystem::remove(file);
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_ReadGloveBag(benchmark::State& state) {
  const auto file = bag_path();
  {
    BagFile bag(file, rosbag::bagmode::Write);
    write_glove_bag(bag.get(), recording(static_cast<int>(state.range(0))), {});
  }
  GloveBagOptions options;
  options.resampling.rate = 40;
  for (auto _ : state) benchmark::DoNotOptimize(read_glove_bag(file, options));
  std::filesystem::remove(file);
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

BENCHMARK(BM_WriteGloveBag)->Arg(4800)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadGloveBag)->Arg(4800)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
