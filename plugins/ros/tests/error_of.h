// The message of the pipeline::Error a call throws, for tests that check what an error names.
#pragma once

#include <pipe/error.h>

#include <functional>
#include <string>

namespace pipeline::rosbridge {

inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace pipeline::rosbridge
