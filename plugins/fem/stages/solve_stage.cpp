#include "solve_stage.h"

#include "boundary.h"
#include "elastic_body.h"
#include "load_case.h"
#include "static_solver.h"

namespace pipeline::fem {

void SolveStage::run(Context& ctx) const {
  const auto body_mesh = ctx.get(mesh);
  const ElasticBody body(*body_mesh, NeoHookean::from_young_poisson(ctx.param(young_modulus), ctx.param(poisson_ratio)));
  StaticSolver solver(body);
  const auto regions = parse_boundary(ctx.param(boundary), *body_mesh);
  if (regions.empty()) throw Error("parameter 'boundary' is empty: a load case needs supports");
  Eigen::VectorXd load = apply_boundary(regions, *body_mesh, solver);
  const auto g = ctx.param(gravity);
  if (g.size() != 3) throw Error(fmt::format("parameter 'gravity' needs 3 values, got {}", g.size()));
  if (ctx.param(density) > 0) load += gravity_load(body, ctx.param(density), {g[0], g[1], g[2]});
  solver.set_external_force(load);

  NewtonOptions options;
  options.relative_tolerance = ctx.param(relative_tolerance);
  options.max_iterations = ctx.param(max_iterations);
  options.krylov_iterations = ctx.param(krylov_iterations);
  options.check_cancelled = [&ctx] { ctx.check_cancelled(); };
  Eigen::VectorXd x = body.rest_positions();
  const NewtonReport report = solver.solve(x, options);

  const Eigen::VectorXd gradient = solver.gradient(x);
  std::vector<std::string> names;
  std::vector<double> fx, fy, fz, count;
  for (const auto& r : regions) {
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    for (Eigen::Index v : r.vertices) f += gradient.segment<3>(3 * v);
    names.push_back(r.name);
    fx.push_back(f.x());
    fy.push_back(f.y());
    fz.push_back(f.z());
    count.push_back(static_cast<double>(r.vertices.size()));
    ctx.log().info("{}: reaction ({:.9g}, {:.9g}, {:.9g}) N on {} vertices", r.name, f.x(), f.y(), f.z(), r.vertices.size());
  }
  Table table;
  table.add("region", names).add("fx", fx).add("fy", fy).add("fz", fz).add("vertices", count);

  Eigen::MatrixXd u(body.vertex_count(), 3);
  for (Eigen::Index v = 0; v < body.vertex_count(); ++v)
    u.row(v) = (x.segment<3>(3 * v) - body.rest_positions().segment<3>(3 * v)).transpose();

  // Timings go to the log, not into the output: a rerun must reproduce the output byte for byte.
  nlohmann::json iterations = nlohmann::json::array();
  for (size_t i = 0; i < report.iterations.size(); ++i) {
    const auto& it = report.iterations[i];
    iterations.push_back({{"residual", it.residual}, {"force_scale", it.force_scale}, {"step", it.step}, {"projected", it.projected}});
    ctx.log().debug("Newton iteration {}: assembly {:.3f} s, factorisation {:.3f} s{}, solve {:.3f} s ({} CG iterations)", i + 1,
                    it.assembly_seconds, it.factor_seconds, it.factorised ? "" : " (none)", it.solve_seconds, it.cg_iterations);
  }
  int factorisations = 0;
  for (const auto& it : report.iterations) factorisations += it.factorised;
  ctx.log().info("Newton: {} iterations, {:.3f} s, {} factorisations; relative residuals {}", report.newton_steps(), report.seconds,
                 factorisations, report.history());
  ctx.set(displacement, Matrix(u));
  ctx.set(reactions, std::move(table));
  ctx.set(stats, Json(nlohmann::json{{"tets", body.tet_count()},
                                     {"vertices", body.vertex_count()},
                                     {"newton_iterations", report.newton_steps()},
                                     {"residual_history", report.history()},
                                     {"iterations", iterations}}));
}

}  // namespace pipeline::fem
