// The hoi units as a state diagram (the mirroring paper's Fig. 3b, associations of force and
// state change): each object state that a unit visits drawn at its (lid angle, lid distance),
// each distinct unit an arrow from its pre- to its post-state labelled with its force type and
// how many demonstrations' units it is. A unit that keeps its state is a loop.
#pragma once

#include <pipe/vocab/hoi.h>

#include <filesystem>
#include <functional>

namespace pipeline::qlearn {

void write_hoi_diagram(const std::filesystem::path& file, const HoiSequences& hoi, const std::function<bool(int)>& is_goal);

}  // namespace pipeline::qlearn
