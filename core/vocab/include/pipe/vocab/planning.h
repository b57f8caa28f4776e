// The two terms the compatibility planner combines (feeling-the-force paper, eq. 2-5). They are
// interfaces: the grammar plugin makes a TopDownTerm, the nn plugin a BottomUpTerm, and the robot
// planner calls them, so either can be replaced by any plugin that makes the same type.
#pragma once

#include <pipe/types.h>
#include <pipe/value.h>
#include <pipe/vocab/register.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

// p(next action | actions so far), from the grammar's prefix probabilities. The distribution
// covers the vocabulary plus "end". A prefix the grammar cannot produce throws pipeline::Error.
struct PIPE_VOCAB_API TopDownTerm : Value {
  PIPE_VALUE_TYPE("TopDownTerm");
  ~TopDownTerm() override;
  virtual Distribution next(const std::vector<std::string>& prefix) const = 0;
  virtual std::vector<std::string> vocabulary() const = 0;
};

// p(next action | robot haptic observation, current action), from the embodiment mapping and
// the bottom-up action planner. The observation is the robot state the papers use:
// Fx, Fy, Fz, Tx, Ty, Tz of the wrist sensor and the gripper reading in the recordings' units
// (robot/*.csv: 12 open, about 100-140 closed on a cap), as Executor::observation gives them.
struct PIPE_VOCAB_API BottomUpTerm : Value {
  PIPE_VALUE_TYPE("BottomUpTerm");
  ~BottomUpTerm() override;
  virtual Distribution next(const Eigen::VectorXd& observation, const std::string& current_action) const = 0;
};

}  // namespace v0
}  // namespace pipeline
