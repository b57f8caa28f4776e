// The 13-entry action index the human and robot learning data use (data README, "Action
// vocabulary"): 0 is "end", 1..12 coincide with grammar/annotation_mapping.txt.
#pragma once

#include <string>
#include <vector>

namespace pipeline::nn {

const std::vector<std::string>& action_vocabulary();
// Index of an action name; throws pipeline::Error naming `where` for an unknown name.
int action_index(const std::string& name, const std::string& where);

}  // namespace pipeline::nn
