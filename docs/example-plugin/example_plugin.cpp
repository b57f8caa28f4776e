// A complete pipe plugin with two stages. docs/writing-a-plugin.md shows this file verbatim;
// the build compiles it and the tests run it, so the guide cannot go stale.
#include <pipe/sdk.h>

#include <random>

// Makes a matrix of normally distributed numbers from the stage's seeded RNG.
struct RandomMatrix : pipeline::Stage {
  RandomMatrix() : Stage("example.random_matrix", "Draws a rows x cols matrix of standard normal numbers.") {}
  pipeline::Output<pipeline::Matrix> matrix = output<pipeline::Matrix>("matrix", "The random matrix.");
  pipeline::Param<int> rows = param("rows", 3, "Number of rows.").range(1, 100000);
  pipeline::Param<int> cols = param("cols", 3, "Number of columns.").range(1, 100000);

  void run(pipeline::Context& ctx) const override {
    std::normal_distribution<double> normal;
    Eigen::MatrixXd m(ctx.param(rows), ctx.param(cols));
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = normal(ctx.rng());
    ctx.set(matrix, pipeline::Matrix(m));
  }
};

// Multiplies a matrix by a factor.
struct Scale : pipeline::Stage {
  Scale() : Stage("example.scale", "Multiplies every entry of a matrix by a constant factor.") {}
  pipeline::Input<pipeline::Matrix> x = input<pipeline::Matrix>("x", "Matrix to scale.");
  pipeline::Output<pipeline::Matrix> y = output<pipeline::Matrix>("y", "The scaled matrix.");
  pipeline::Param<double> factor = param("factor", 2.0, "Multiplier.").range(-1e6, 1e6);

  void run(pipeline::Context& ctx) const override {
    ctx.log().info("scaling a {}x{} matrix by {}", ctx.get(x)->data.rows(), ctx.get(x)->data.cols(), ctx.param(factor));
    ctx.set(y, pipeline::Matrix(ctx.get(x)->data * ctx.param(factor)));
  }
};

PIPE_PLUGIN("example", "1.0.0", [](pipeline::Registry& r) {
  r.stage<RandomMatrix>();
  r.stage<Scale>();
})
