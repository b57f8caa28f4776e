#include "stages.h"

namespace pipeline::rosbridge {

void register_stages(Registry& r) {
  r.stage<ReadGlove>();
  r.stage<ReadVicon>();
  r.stage<ReadRobot>();
  r.stage<ReadJoints>();
  r.stage<WriteBag>();
  r.stage<BaxterBackend>();
}

}  // namespace pipeline::rosbridge

PIPE_PLUGIN("ros", "0.1.0", [](pipeline::Registry& r) { pipeline::rosbridge::register_stages(r); })
