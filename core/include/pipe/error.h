// Errors a stage or the engine raises. A stage reports bad input by throwing pipeline::Error with a
// message that names the file, row, field or port at fault; the engine adds the stage id.
#pragma once

#include <stdexcept>
#include <string>

namespace pipeline {
inline namespace v0 {

// A failure the user can fix: bad input data, an unreachable pose, a solver that did not
// converge. The message is shown as is, prefixed with the stage id.
class __attribute__((visibility("default"))) Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Thrown by Context::check_cancelled() when the user pressed Ctrl-C; stages need not catch it.
class __attribute__((visibility("default"))) Cancelled : public Error {
 public:
  Cancelled() : Error("cancelled") {}
};

}  // namespace v0
}  // namespace pipeline
