// Online grammar learning (thesis, section 6.2): after each successful execution the executed
// sequence is added to the grammar's corpus and the top-down term re-derived. An interface,
// implemented by a grammar plugin and called by the robot's execution loop.
#pragma once

#include <pipe/value.h>
#include <pipe/vocab/planning.h>
#include <pipe/vocab/register.h>

#include <memory>
#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

struct PIPE_VOCAB_API GrammarUpdate : Value {
  PIPE_VALUE_TYPE("GrammarUpdate");
  ~GrammarUpdate() override;
  // The top-down term of the grammar learnt from its own corpus plus these executed sequences.
  virtual std::shared_ptr<const TopDownTerm> with_sequences(
      const std::vector<std::vector<std::string>>& executed) const = 0;
};

}  // namespace v0
}  // namespace pipeline
