#include "value_iteration_stage.h"

#include "learner_outputs.h"
#include "learners.h"

namespace pipeline::qlearn {

void ValueIterationStage::run(Context& ctx) const {
  ValueIterationOptions options;
  options.discount = ctx.param(discount);
  options.tolerance = ctx.param(tolerance);
  options.max_sweeps = ctx.param(max_sweeps);
  bool converged = false;
  LearnerResult result = value_iteration(*ctx.get(problem), options, converged);
  write_learner_plots(ctx, result, "residual", "Bellman residual");
  if (!converged) ctx.log().warn("value iteration stopped at the sweep cap ({})", options.max_sweeps);
  ctx.log().info("optimal mean return {:.4g}, greedy policy fixed from sweep {}", result.table.greedy_return,
                 result.table.converged_episode);
  ctx.set(q_table, std::move(result.table));
  ctx.set(training, std::move(result.training));
  ctx.set(evaluation, std::move(result.evaluation));
}

}  // namespace pipeline::qlearn
