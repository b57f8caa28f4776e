#include "q_learning_stage.h"

#include "learner_outputs.h"
#include "learners.h"

namespace pipeline::qlearn {

void QLearningStage::run(Context& ctx) const {
  QLearningOptions options;
  options.episodes = ctx.param(episodes);
  options.learning_rate = ctx.param(learning_rate);
  options.discount = ctx.param(discount);
  options.epsilon_start = ctx.param(epsilon_start);
  options.epsilon_min = ctx.param(epsilon_min);
  options.epsilon_decay = ctx.param(epsilon_decay);
  options.evaluate_every = ctx.param(evaluate_every);
  options.check_cancelled = [&ctx] { ctx.check_cancelled(); };
  LearnerResult result = q_learning(*ctx.get(problem), options, ctx.rng());
  write_learner_plots(ctx, result, "return", "training episode");
  ctx.log().info("greedy policy settled at episode {}, mean greedy return {:.4g}", result.table.converged_episode,
                 result.table.greedy_return);
  if (result.table.greedy_return <= 0)
    ctx.log().warn("the greedy policy does not reach the goal from every start state (mean return {:.4g}); train "
                   "longer or explore more",
                   result.table.greedy_return);
  ctx.set(q_table, std::move(result.table));
  ctx.set(training, std::move(result.training));
  ctx.set(evaluation, std::move(result.evaluation));
}

}  // namespace pipeline::qlearn
