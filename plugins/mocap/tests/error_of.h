// The message of the pipeline::Error a call throws ("" when it throws none), for the mocap
// tests' assertions on what an error names.
#pragma once

#include <pipe/error.h>

#include <functional>
#include <string>

namespace mocap_test {

inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const pipeline::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace mocap_test
