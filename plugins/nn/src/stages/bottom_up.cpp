#include "bottom_up_term.h"
#include "stages.h"

#include <pipe/context.h>

namespace pipeline::nn {

MakeBottomUp::MakeBottomUp()
    : Stage("nn.bottom_up",
            "Makes the bottom-up term p(a_{k+1} | a_k, f_k) of the compatibility planner (feeling-the-force paper, "
            "eq. 5): the robot executor passes its observation (Fx, Fy, Fz, Tx, Ty, Tz of the wrist sensor and the "
            "gripper reading, units as in robot/*.csv) and the current action; the embodiment mapping carries the "
            "observation into the human embedding and the planner returns the next-action distribution over the "
            "13-entry vocabulary (\"end\" included).") {}

void MakeBottomUp::run(Context& ctx) const {
  ctx.set(term, std::shared_ptr<const BottomUpTerm>(
                    std::make_shared<NeuralBottomUpTerm>(ctx.get(planner)->network, ctx.get(mapping)->network)));
}

}  // namespace pipeline::nn
