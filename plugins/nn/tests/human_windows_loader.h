// Test-only reader of the shared human windows (data README, human/), so the nn tests do not
// depend on the glove plugin's reader.
#pragma once

#include "samples.h"

#include <filesystem>

namespace pipeline::nn::test_data {

// Every <action>_windows.mat of the folder, in name order: pre/post rows = columns 3..161,
// current action from the file name, next action from column 162 of the pre row (-1 -> end).
HumanSamples load_human_windows(const std::filesystem::path& directory);

}  // namespace pipeline::nn::test_data
