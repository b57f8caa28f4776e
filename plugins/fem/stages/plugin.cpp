// The FEM plugin: TetGen meshing, Neo-Hookean quasi-statics with frictional level-set contact,
// and the robot primitives simulated with them.
#include "meshing_stages.h"
#include "primitives_stage.h"
#include "solve_stage.h"

#include <pipe/plugin.h>

PIPE_PLUGIN("fem", "0.1.0", [](pipeline::Registry& r) {
  r.stage<pipeline::fem::BoxStage>();
  r.stage<pipeline::fem::TetrahedralizeStage>();
  r.stage<pipeline::fem::LoadTetMeshStage>();
  r.stage<pipeline::fem::SaveTetMeshStage>();
  r.stage<pipeline::fem::SolveStage>();
  r.stage<pipeline::fem::SimulatePrimitivesStage>();
})
