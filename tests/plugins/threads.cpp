// A stage that reports the thread count it was given, for the test of `pipe exec --threads`.
#include <pipe/sdk.h>

namespace {

struct Count : pipeline::Stage {
  Count() : Stage("threads.count", "Outputs ctx.threads() as a 1 x 1 matrix.") {}
  pipeline::Output<pipeline::Matrix> threads = output<pipeline::Matrix>("threads", "The thread count.");

  void run(pipeline::Context& ctx) const override {
    ctx.set(threads, pipeline::Matrix(Eigen::MatrixXd::Constant(1, 1, static_cast<double>(ctx.threads()))));
  }
};

}  // namespace

PIPE_PLUGIN("threads", "0.1.0", [](pipeline::Registry& r) { r.stage<Count>(); })
