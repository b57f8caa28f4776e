#include "actions.h"

#include <pipe/error.h>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

namespace pipeline::nn {

const std::vector<std::string>& action_vocabulary() {
  static const std::vector<std::string> names = {"end",          "approach", "move",          "grasp_left", "grasp_right",
                                                 "ungrasp_left", "ungrasp_right", "twist",   "push",       "neutral",
                                                 "pull",         "pinch",    "unpinch"};
  return names;
}

int action_index(const std::string& name, const std::string& where) {
  const auto& names = action_vocabulary();
  auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end())
    throw Error(fmt::format("{}: unknown action '{}' (expected one of: {})", where, name, fmt::join(names, ", ")));
  return static_cast<int>(it - names.begin());
}

}  // namespace pipeline::nn
