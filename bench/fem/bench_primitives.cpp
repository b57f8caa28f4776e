// All ten primitives on a lid the size of bottle 1's (a 60 mm wide, 63 mm tall cylinder, meshed
// here so the benchmark does not depend on another plugin): total time, Newton iterations per
// primitive, peak memory. Goal: under 30 s on 2 cores.
#include "primitives.h"
#include "shapes.h"
#include "tetgen_mesher.h"

#include <benchmark/benchmark.h>

#include <sys/resource.h>

namespace {

using namespace pipeline::fem;

void ten_primitives_on_lid(benchmark::State& state) {
  Surface lid = cylinder_surface(0.03, 0.063, 32, 13, 6);
  TetgenOptions options;
  options.max_volume = 5e-8;
  options.cache_dir = "fem-block/cache";
  const pipeline::TetMesh mesh = tetrahedralize(lid.vertices, lid.faces, lid.markers, "lid", options).mesh;
  PrimitiveSetup setup;
  pipeline::PrimitiveForces result;
  for (auto _ : state) result = simulate_primitives(mesh, lid.faces, setup);
  int iterations = 0;
  for (const auto& p : result.primitives) {
    iterations += p.iterations;
    state.counters["newton_" + p.primitive] = p.iterations;
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["tets"] = static_cast<double>(mesh.tets.rows());
  state.counters["newton_total"] = iterations;
  state.counters["peak_rss_MB"] = static_cast<double>(usage.ru_maxrss) / 1024.0;
}

BENCHMARK(ten_primitives_on_lid)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
