// Demonstrations: a glove recording and the motion capture of the same trial on one clock, with
// the ground-truth action segmentation when known.
#pragma once

#include <pipe/value.h>
#include <pipe/vocab/glove.h>
#include <pipe/vocab/mocap.h>
#include <pipe/vocab/register.h>

#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

struct Demonstration {
  std::string id;
  std::string bottle;    // e.g. "bottle1" .. "bottle5"; empty when unknown
  std::string strategy;  // "push_twist", "pinch_twist", "twist"; empty when unknown
  GloveRecording glove;  // time is the common clock
  MocapRecording mocap;  // resampled onto glove.time: one mocap frame per glove frame
  std::vector<ActionSegment> segments;  // ground truth, empty when unknown
};

struct PIPE_VOCAB_API Demonstrations : Value {
  PIPE_VALUE_TYPE("Demonstrations");
  ~Demonstrations() override;
  std::vector<Demonstration> demos;
};

}  // namespace v0
}  // namespace pipeline
