// Object state of a bottle (mirroring paper, eq. 4): distance d and rotation angle theta of the
// lid relative to the bottle, per frame or averaged per force segment.
#pragma once

#include <pipe/value.h>
#include <pipe/vocab/register.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

struct ObjectStateSeries {
  std::string demo_id;
  Eigen::VectorXd time;      // seconds; per segment: the segment's mid time
  Eigen::VectorXd distance;  // metres, or [0, 1] when normalised
  Eigen::VectorXd angle;     // radians unwrapped across turns, or [0, 1] when normalised
};

struct PIPE_VOCAB_API ObjectStates : Value {
  PIPE_VALUE_TYPE("ObjectStates");
  ~ObjectStates() override;
  bool per_segment = false;  // one entry per force segment instead of per frame
  bool normalised = false;   // distance and angle scaled to [0, 1]
  std::vector<ObjectStateSeries> demos;
};

}  // namespace v0
}  // namespace pipeline
