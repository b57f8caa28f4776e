// The clamped block: a 0.02 x 0.02 x 0.06 m Neo-Hookean box (E = 1 MPa, nu = 0.35), bottom face
// fixed, top face moved 6 mm down (and held laterally) in one load step, at about 5k, 20k and
// 80k TetGen tetrahedra. Reports Newton iterations, assembly and factorisation time per iteration,
// total solve time, peak memory and the reaction on the top face; writes each mesh as TetGen files
// and the figures as JSON into $PIPE_FEM_BENCH_DIR (default ./fem-block) for
// compare_fenicsx.py, which solves the identical meshes with FEniCSx.
#include "boundary.h"
#include "elastic_body.h"
#include "shapes.h"
#include "static_solver.h"
#include "tetgen_files.h"
#include "tetgen_mesher.h"

#include <pipe/io.h>

#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <cstdlib>
#include <filesystem>

namespace {

using namespace pipeline::fem;

std::filesystem::path output_dir() {
  const char* dir = std::getenv("PIPE_FEM_BENCH_DIR");
  return dir ? std::filesystem::path(dir) : std::filesystem::path("fem-block");
}

pipeline::TetMesh block_mesh(double max_volume) {
  Surface box = box_surface({0, 0, 0}, {0.02, 0.02, 0.06}, {1, 1, 1});
  TetgenOptions options;
  options.max_volume = max_volume;
  options.preserve_surface = false;  // the 12-triangle box must be refined with the volume
  options.cache_dir = output_dir() / "cache";
  return tetrahedralize(box.vertices, box.faces, box.markers, "block", options).mesh;
}

void clamped_block(benchmark::State& state, const char* label, double max_volume) {
  const pipeline::TetMesh mesh = block_mesh(max_volume);
  std::filesystem::create_directories(output_dir());
  write_tetgen(output_dir() / label, mesh);
  const ElasticBody body(mesh, NeoHookean::from_young_poisson(1e6, 0.35));
  const auto bottom = face_vertices(mesh, faces_with_marker(mesh, 5));
  const auto top = face_vertices(mesh, faces_with_marker(mesh, 6));
  NewtonReport report;
  Eigen::VectorXd x;
  double reaction = 0;
  for (auto _ : state) {
    StaticSolver solver(body);  // includes the symbolic analysis, as a fresh solve would
    for (Eigen::Index v : bottom)
      for (int a = 0; a < 3; ++a) solver.prescribe(3 * v + a, mesh.vertices(v, a));
    for (Eigen::Index v : top)
      for (int a = 0; a < 3; ++a) solver.prescribe(3 * v + a, mesh.vertices(v, a) + (a == 2 ? -0.006 : 0.0));
    x = body.rest_positions();
    NewtonOptions options;
    options.relative_tolerance = 1e-10;
    report = solver.solve(x, options);
    const Eigen::VectorXd g = solver.gradient(x);
    reaction = 0;
    for (Eigen::Index v : top) reaction += g(3 * v + 2);
  }
  double assembly = 0, factor = 0, solve = 0;
  for (const auto& it : report.iterations) {
    assembly += it.assembly_seconds;
    factor += it.factor_seconds;
    solve += it.solve_seconds;
  }
  const int steps = report.newton_steps();
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["tets"] = static_cast<double>(mesh.tets.rows());
  state.counters["vertices"] = static_cast<double>(mesh.vertices.rows());
  state.counters["newton_iterations"] = steps;
  state.counters["assembly_s_per_iter"] = assembly / steps;
  state.counters["factor_s_per_iter"] = factor / steps;
  state.counters["solve_s_total"] = report.seconds;
  state.counters["reaction_top_z_N"] = reaction;
  state.counters["peak_rss_MB"] = static_cast<double>(usage.ru_maxrss) / 1024.0;
  pipeline::io::write_json(output_dir() / (std::string(label) + ".json"),
                       {{"mesh", label},
                        {"tets", mesh.tets.rows()},
                        {"vertices", mesh.vertices.rows()},
                        {"newton_iterations", steps},
                        {"assembly_s_per_iter", assembly / steps},
                        {"factor_s_per_iter", factor / steps},
                        {"solve_s", report.seconds},
                        {"reaction_top_z_N", reaction},
                        {"residual_history", report.history()},
                        {"peak_rss_MB", static_cast<double>(usage.ru_maxrss) / 1024.0}});
}

BENCHMARK_CAPTURE(clamped_block, block_5k, "block_5k", 1.2e-8)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(clamped_block, block_20k, "block_20k", 2.6e-9)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(clamped_block, block_80k, "block_80k", 6.3e-10)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

// One main for both benchmark files of bench_fem.
BENCHMARK_MAIN();
