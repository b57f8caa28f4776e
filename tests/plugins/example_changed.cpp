// The example plugin as a later version of it might be: the same name and stage, another
// contract (a narrower factor range, one more parameter). A registry cache entry of the first
// must not be used to check a graph once this file replaces it.
#include <pipe/sdk.h>

struct Scale : pipeline::Stage {
  Scale() : Stage("example.scale", "Multiplies every entry of a matrix by a factor of at most 1 in magnitude.") {}
  pipeline::Input<pipeline::Matrix> x = input<pipeline::Matrix>("x", "Matrix to scale.");
  pipeline::Output<pipeline::Matrix> y = output<pipeline::Matrix>("y", "The scaled matrix.");
  pipeline::Param<double> factor = param("factor", 0.5, "Multiplier.").range(-1, 1);
  pipeline::Param<bool> round = param("round", false, "Round the entries after scaling.");
  void run(pipeline::Context& ctx) const override {
    Eigen::MatrixXd m = ctx.get(x)->data * ctx.param(factor);
    if (ctx.param(round)) m = m.array().round().matrix();
    ctx.set(y, pipeline::Matrix(m));
  }
};

PIPE_PLUGIN("example", "2.0.0", [](pipeline::Registry& r) { r.stage<Scale>(); })
