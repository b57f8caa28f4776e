#include <pipe/vocab/windows.h>

namespace pipeline {
inline namespace v0 {

int human_action_index(const std::string& name) {
  for (size_t i = 0; i < kHumanActions.size(); ++i)
    if (name == kHumanActions[i]) return static_cast<int>(i);
  return -1;
}

HumanWindows::~HumanWindows() = default;

}  // namespace v0
}  // namespace pipeline
