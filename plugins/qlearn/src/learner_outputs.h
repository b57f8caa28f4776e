// What both learner stages leave behind: the reward curves as plots (Fig. 7a) and the Q-table
// as a heatmap (Fig. 7b), in the stage's artifact directory.
#pragma once

#include "learners.h"

#include <pipe/context.h>

namespace pipeline::qlearn {

void write_learner_plots(Context& ctx, const LearnerResult& result, const std::string& training_column,
                         const std::string& training_label);

}  // namespace pipeline::qlearn
