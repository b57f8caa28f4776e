// Human-object-interaction units (mirroring paper, section 3.1): (pre-state, force type,
// post-state) with the force type's mean force, in the order a demonstration performed them.
// Sequences of hoi units are the corpus the grammar is induced from.
#pragma once

#include <pipe/value.h>
#include <pipe/vocab/register.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

struct HoiUnit {
  int pre_state = 0;   // quantized object state index
  int force_type = 0;  // force type label
  int post_state = 0;
  // The grammar terminal this unit is: "s<pre>_f<type>_s<post>".
  std::string symbol() const;
};

struct PIPE_VOCAB_API HoiSequences : Value {
  PIPE_VALUE_TYPE("HoiSequences");
  ~HoiSequences() override;
  std::vector<std::string> demo_ids;
  std::vector<std::vector<HoiUnit>> sequences;  // one per demonstration
  Eigen::MatrixXd force_means;                  // N x vertices: F_k of each force type
  Eigen::MatrixX2d state_values;                // per state index, its (d, theta): metres and radians from the start
};

}  // namespace v0
}  // namespace pipeline
