// The default world: the compatibility paper's five bottles, the mirroring paper's three, the
// physical noise sources and the wrist sensor model calibrated on robot/*.csv.
#pragma once

#include <pipe/vocab/bottle_world.h>

namespace pipeline::baxter {

BottleWorld default_world();
// Throws pipeline::Error naming the bottle and field of a physically meaningless value.
void validate_world(const BottleWorld& world);

}  // namespace pipeline::baxter
