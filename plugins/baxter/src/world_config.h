// The default world: the compatibility paper's five bottles, the mirroring paper's three, the
// physical noise sources and the wrist sensor model calibrated on robot/*.csv.
#pragma once

#include <pipe/vocab/bottle_world.h>

namespace pipeline::baxter {

BottleWorld default_world();
// The world without any source of execution failure: no noise, no hand-over failure, an ideal
// arm server (baxter.world's failure_modes: false).
void switch_off_failure_modes(BottleWorld& world);
// Throws pipeline::Error naming the bottle and field of a physically meaningless value.
void validate_world(const BottleWorld& world);

}  // namespace pipeline::baxter
