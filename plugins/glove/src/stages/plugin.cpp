#include "stages/glove_stages.h"
#include "stages/viewer_stage.h"

PIPE_PLUGIN("glove", "0.1.0", [](pipeline::Registry& r) {
  using namespace pipeline::glove;
  r.stage<ReadWindows>();
  r.stage<StreamWindows>();
  r.stage<ReadStream>();
  r.stage<Calibrate>();
  r.stage<FitCalibration>();
  r.stage<HandPoseStage>();
  r.stage<ProjectForces>();
  r.stage<BottleMesh>();
  r.stage<LoadMesh>();
  r.stage<Simulate>();
  r.stage<Plot>();
  r.stage<Viewer>();
})
