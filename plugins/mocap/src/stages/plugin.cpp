#include "stages/mocap_stages.h"

PIPE_PLUGIN("mocap", "0.1.0", [](pipeline::Registry& r) {
  using namespace pipeline::mocap;
  r.stage<ReadVicon>();
  r.stage<Align>();
  r.stage<ObjectState>();
  r.stage<SegmentStates>();
  r.stage<WristTrajectory>();
})
