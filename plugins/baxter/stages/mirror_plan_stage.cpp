#include "stages.h"

#include "mirror_planner.h"

#include <pipe/plot.h>
#include <pipe/vocab/forces.h>

#include <fmt/format.h>

namespace pipeline::baxter {
namespace {

// The paper's Fig. 8b: the KL divergence of every primitive along the parse tree's hoi units,
// the chosen primitives joined by a thick red line.
void plot_kl(const std::filesystem::path& file, const MirrorResult& r) {
  std::vector<plot::Series> series;
  std::vector<double> units, chosen;
  std::vector<std::string> ticks;
  for (size_t i = 0; i < r.units.size(); ++i) {
    units.push_back(static_cast<double>(i));
    const auto row = static_cast<Eigen::Index>(i);
    Eigen::Index best = 0;
    r.kl.row(row).minCoeff(&best);
    chosen.push_back(r.kl(row, best));
    ticks.push_back(fmt::format("{}{}", r.units[i].unit.symbol(), r.units[i].inserted ? "*" : ""));
  }
  for (size_t m = 0; m < r.primitive_names.size(); ++m) {
    const Eigen::VectorXd col = r.kl.col(static_cast<Eigen::Index>(m));
    series.push_back({r.primitive_names[m], units, std::vector<double>(col.data(), col.data() + col.size()), "", 1.0});
  }
  series.push_back({"chosen", units, chosen, "#d62728", 3.0});
  plot::line_chart(file, "KL divergence of each primitive along the parse tree (* inserted by repair)", "hoi unit",
                   "KL(P(F_k) || P(F_m^sim))", series, ticks);
}

}  // namespace

struct MirrorPlanStage : Stage {
  MirrorPlanStage()
      : Stage("baxter.mirror_plan",
              "Mirroring paper, section 3.3: for each hoi unit of a sampled parse tree, the robot primitive "
              "a* = argmin_m KL(P(F_k) || P(F_m^sim)) (eq. 7-8), both force distributions normalised over the same "
              "surface vertices and smoothed by a uniform mixture (epsilon per vertex) so that zero entries have a "
              "finite divergence. State-space discontinuities (a unit's post-state differs from the next pre-state) "
              "are bridged first by the force type whose mean state change is nearest in L2 (eq. 11). Emits the KL "
              "matrix of every hoi against every primitive (Fig. 8b).") {}
  Input<HoiSequences> parse = input<HoiSequences>("parse", "The sampled parse tree as hoi units, with F_k and state values.");
  Input<PrimitiveForces> primitive_forces = input<PrimitiveForces>("primitive_forces", "Simulated force responses F_m^sim.");
  Input<RobotPrimitives> robot = input<RobotPrimitives>("robot", "The primitive dictionary the plan names.");
  Input<HoiSequences> corpus = optional_input<HoiSequences>("corpus", "All demonstrated hoi units, for the state changes of eq. 11 (default: the parse).");
  Input<VertexForces> vertex_forces = optional_input<VertexForces>("vertex_forces", "The demonstrations' vertex forces, to check the vertex set of F_k.");
  Output<RobotPlan> plan = output<RobotPlan>("plan", "One primitive per hoi unit, repaired units included.");
  Output<Matrix> kl = output<Matrix>("kl", "KL divergence, hoi unit x primitive.");
  Output<Table> kl_table = output<Table>("kl_table", "The KL matrix with the units' force types and origins.");
  Param<double> epsilon = param("epsilon", 1e-6, "Smoothing mass per vertex added to both distributions.").range(1e-12, 1e-2);
  Param<int64_t> sequence = param("sequence", int64_t{0}, "Which sequence of 'parse' is the parse tree.").min(0);

  void run(Context& ctx) const override {
    auto forces = ctx.get(primitive_forces);
    if (ctx.has(vertex_forces)) {
      auto vf = ctx.get(vertex_forces);
      if (vf->mesh_name != forces->mesh_name || vf->vertices.rows() != forces->vertices.rows())
        throw Error(fmt::format(
            "force distributions on different vertex sets: input 'vertex_forces' is on mesh '{}' ({} vertices), input "
            "'primitive_forces' on mesh '{}' ({} vertices)",
            vf->mesh_name, vf->vertices.rows(), forces->mesh_name, forces->vertices.rows()));
    }
    MirrorOptions o;
    o.epsilon = ctx.param(epsilon);
    o.sequence = static_cast<size_t>(ctx.param(sequence));
    auto c = ctx.has(corpus) ? ctx.get(corpus) : nullptr;
    MirrorResult r = plan_mirroring(*ctx.get(parse), *forces, c.get(), o);
    auto dictionary = ctx.get(robot);
    for (size_t i = 0; i < r.primitive_names.size(); ++i)
      if (!dictionary->find(r.primitive_names[i]))
        throw Error(fmt::format("input 'primitive_forces': primitive '{}' is not in the robot's dictionary (input 'robot')",
                                r.primitive_names[i]));
    Table t;
    std::vector<double> unit, type;
    std::vector<std::string> origin, chosen;
    for (size_t i = 0; i < r.units.size(); ++i) {
      unit.push_back(static_cast<double>(i));
      type.push_back(r.units[i].unit.force_type);
      origin.push_back(r.plan.steps[i].origin);
      chosen.push_back(r.plan.steps[i].action);
    }
    t.add("hoi", unit).add("force_type", type).add("origin", origin).add("chosen", chosen);
    for (size_t m = 0; m < r.primitive_names.size(); ++m) {
      const Eigen::VectorXd col = r.kl.col(static_cast<Eigen::Index>(m));
      t.add("kl_" + r.primitive_names[m], std::vector<double>(col.data(), col.data() + col.size()));
    }
    size_t repaired = 0;
    for (const auto& u : r.units) repaired += u.inserted;
    ctx.log().info("{} hoi units ({} inserted by the state repair) -> {} primitives", r.units.size(), repaired, r.plan.steps.size());
    plot_kl(ctx.artifacts() / "kl.svg", r);
    ctx.set(kl, Matrix{r.kl});
    ctx.set(kl_table, std::move(t));
    ctx.set(plan, std::move(r.plan));
  }
};

void register_mirror_plan_stage(Registry& r) { r.stage<MirrorPlanStage>(); }

}  // namespace pipeline::baxter
