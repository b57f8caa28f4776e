// A stage whose table changes with its seed, for the tests of seed sweeps (`pipe run --seeds`):
// success counts of Bernoulli trials per method and bottle, drawn from the stage's RNG.
#include <pipe/sdk.h>

#include <random>

namespace {

struct Trials : pipeline::Stage {
  Trials() : Stage("tables.trials", "Success counts of Bernoulli trials for methods A, B on bottles 1, 2.") {}
  pipeline::Param<int64_t> trials = param("trials", int64_t{20}, "Trials per cell.").range(1, 100000);
  pipeline::Param<double> p = param("p", 0.6, "Probability of a success.").range(0.0, 1.0);
  pipeline::Output<pipeline::Table> table = output<pipeline::Table>("table", "method, bottle, count, trials, rate.");

  void run(pipeline::Context& ctx) const override {
    std::bernoulli_distribution success(ctx.param(p));
    std::vector<std::string> method, bottle;
    std::vector<double> count, n, rate;
    for (const char* m : {"A", "B"})
      for (const char* b : {"1", "2"}) {
        int64_t k = 0;
        for (int64_t t = 0; t < ctx.param(trials); ++t) k += success(ctx.rng());
        method.push_back(m), bottle.push_back(b);
        count.push_back(static_cast<double>(k)), n.push_back(static_cast<double>(ctx.param(trials)));
        rate.push_back(static_cast<double>(k) / static_cast<double>(ctx.param(trials)));
      }
    pipeline::Table out;
    out.add("method", method).add("bottle", bottle).add("count", count).add("trials", n).add("rate", rate);
    ctx.set(table, std::move(out));
  }
};

}  // namespace

PIPE_PLUGIN("tables", "0.1.0", [](pipeline::Registry& r) { r.stage<Trials>(); })
