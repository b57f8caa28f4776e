#include "stages.h"

#include "mirror_planner.h"

#include <pipe/plot.h>
#include <pipe/vocab/forces.h>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>
#include <set>

namespace pipeline::baxter {
namespace {

// The paper's Fig. 8b: the KL divergence of every primitive along the parse tree's hoi units,
// the chosen primitives joined by a thick red line, and the least divergent by a black one where
// the choice was not the least's (our state-change filter).
void plot_kl(const std::filesystem::path& file, const MirrorResult& r) {
  std::vector<plot::Series> series;
  std::vector<double> units, chosen, least;
  std::vector<std::string> ticks;
  for (size_t i = 0; i < r.units.size(); ++i) {
    units.push_back(static_cast<double>(i));
    const auto row = static_cast<Eigen::Index>(i);
    chosen.push_back(r.kl(row, static_cast<Eigen::Index>(r.chosen[i])));
    least.push_back(r.kl(row, static_cast<Eigen::Index>(r.least[i])));
    ticks.push_back(fmt::format("{}{}", r.units[i].unit.symbol(), r.units[i].inserted ? "*" : ""));
  }
  for (size_t m = 0; m < r.primitive_names.size(); ++m) {
    const Eigen::VectorXd col = r.kl.col(static_cast<Eigen::Index>(m));
    series.push_back({r.primitive_names[m], units, std::vector<double>(col.data(), col.data() + col.size()), "", 1.0});
  }
  if (r.chosen != r.least) series.push_back({"least (eq. 8)", units, least, "#000000", 2.0});
  series.push_back({"chosen", units, chosen, "#d62728", 3.0});
  plot::line_chart(file, "KL divergence of each primitive along the parse tree (* inserted by repair)", "hoi unit",
                   "KL(P(F_k) || P(F_m^sim)) (nats)", series, ticks);
}

// The paper's Figs. 3a and 4: each force type of the plan drawn on the mesh (its mean F_k over
// the demonstrations) beside the primitives of least KL and the one the plan chose for it, so
// that a reader sees where the forces lie that eq. 8 compares.
void plot_force_types(const std::filesystem::path& dir, const HoiSequences& parse, const PrimitiveForces& sim,
                      const MirrorResult& r) {
  std::map<int, std::vector<size_t>> units_of_type;
  for (size_t i = 0; i < r.units.size(); ++i) units_of_type[r.units[i].unit.force_type].push_back(i);
  for (const auto& [type, units] : units_of_type) {
    // KL depends on the force type only, so any of its units gives the row.
    const auto row = static_cast<Eigen::Index>(units.front());
    const size_t least = r.least[units.front()];
    std::set<size_t> shown = {least};
    for (size_t i : units) shown.insert(r.chosen[i]);
    std::vector<plot::VertexField> fields = {{fmt::format("F_{} (N)", type), parse.force_means.row(type).transpose()}};
    for (size_t m : shown) {
      const bool is_least = m == least;
      const bool is_chosen = std::any_of(units.begin(), units.end(), [&](size_t i) { return r.chosen[i] == m; });
      fields.push_back({fmt::format("{}: KL {:.2f}{}{}", r.primitive_names[m], r.kl(row, static_cast<Eigen::Index>(m)),
                                    is_least ? ", least" : "", is_chosen ? ", chosen" : ""),
                        primitive_magnitudes(sim.primitives[m], sim.vertices.rows(), "input 'primitive_forces'")});
    }
    plot::vertex_fields(dir / fmt::format("F{}.svg", type),
                        fmt::format("Force type {} (hoi units {}) and the simulated responses KL compares it with",
                                    type, fmt::join(units, ", ")),
                        sim.vertices, fields, "N");
  }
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
              "matrix of every hoi against every primitive (Fig. 8b). KL decides: the unit's state change only breaks "
              "ties between primitives whose divergences lie within the tie tolerance of the least (at least the largest "
              "gap between two primitives that are one motion mirrored on a lid symmetric about its axis: the two turns, "
              "+x and -x, +y and -y). Two additions of ours, each a parameter: match_state_change (off) takes the argmin "
              "over the primitives that agree with the unit's state change instead, whatever their KL, and the gripper closes before a primitive whose "
              "response was simulated from a grasp.") {}
  Input<HoiSequences> parse = input<HoiSequences>("parse", "The sampled parse tree as hoi units, with F_k and state values.");
  Input<PrimitiveForces> primitive_forces = input<PrimitiveForces>("primitive_forces", "Simulated force responses F_m^sim.");
  Input<RobotPrimitives> robot = input<RobotPrimitives>("robot", "The primitive dictionary the plan names.");
  Input<HoiSequences> corpus = optional_input<HoiSequences>("corpus", "All demonstrated hoi units, for the state changes of eq. 11 (default: the parse).");
  Input<VertexForces> vertex_forces = optional_input<VertexForces>("vertex_forces", "The demonstrations' vertex forces, to check the vertex set of F_k.");
  Output<RobotPlan> plan = output<RobotPlan>("plan", "One primitive per hoi unit, repaired units included.");
  Output<Matrix> kl = output<Matrix>("kl", "KL divergence, hoi unit x primitive.");
  Output<Table> kl_table = output<Table>(
      "kl_table", "The KL matrix with the units' force types, origins, chosen and least-KL primitives and tie tolerances.");
  Param<double> epsilon = param("epsilon", 1e-6, "Smoothing mass per vertex added to both distributions.").range(1e-12, 1e-2);
  Param<int64_t> sequence = param("sequence", int64_t{0}, "Which sequence of 'parse' is the parse tree.").min(0);
  Param<bool> first_with_jump = param("first_with_jump", false,
      "Take the first sequence of 'parse', from 'sequence' on, with a state discontinuity (a unit's post-state "
      "differs from the next pre-state), so that the repair of eq. 11 runs; an error when none has one.");
  Param<bool> break_ties_by_state_change = param("break_ties_by_state_change", true,
      "Among the primitives whose KL lies within the tie tolerance of the least, choose the one whose motion agrees "
      "with the unit's change of d or theta (a turn of its sign, a rise or descent; for no change, none of these, "
      "a press of the seated lid allowed); false: the least KL alone.");
  Param<double> tie_tolerance = param("tie_tolerance", 0.0,
      "Floor of the tie tolerance; the tolerance is at least the largest gap between the KL of two primitives "
      "that are one motion mirrored on a lid symmetric about its axis (the two turns, +x and -x, +y and -y).")
      .min(0).unit("nats");
  Param<bool> match_state_change = param("match_state_change", false,
      "Our addition: choose among the primitives whose motion agrees with the unit's change of d or theta, whatever "
      "their KL (the glove senses pressure only, so a twist's force looks much like a press's).");
  Param<bool> grasp_before_contact = param("grasp_before_contact", true,
      "Close the gripper before a primitive when it is open: the simulated responses start from a grasp.");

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
    const auto p = ctx.get(parse);
    if (ctx.param(first_with_jump)) {
      const size_t from = o.sequence;
      while (o.sequence < p->sequences.size() && !has_state_discontinuity(p->sequences[o.sequence])) ++o.sequence;
      if (o.sequence >= p->sequences.size())
        throw Error(fmt::format("input 'parse': first_with_jump: none of sequences {}..{} has a state discontinuity",
                                from, p->sequences.size()));
      ctx.log().info("parse tree: sequence {} of {}, the first from {} with a state discontinuity", o.sequence,
                     p->sequences.size(), from);
    }
    auto c = ctx.has(corpus) ? ctx.get(corpus) : nullptr;
    o.break_ties_by_state_change = ctx.param(break_ties_by_state_change);
    o.tie_tolerance = ctx.param(tie_tolerance);
    o.match_state_change = ctx.param(match_state_change);
    o.grasp_before_contact = ctx.param(grasp_before_contact);
    MirrorResult r = plan_mirroring(*p, *forces, c.get(), ctx.get(robot).get(), o);
    for (size_t i = 0; i < r.units.size(); ++i)
      if (!r.admissible_found[i])
        ctx.log().warn("hoi unit {} ({}): no primitive can cause its state change; kept the plain argmin {}", i,
                       r.units[i].unit.symbol(), r.primitive_names[r.chosen[i]]);
    Table t;
    std::vector<double> unit, type, pre, post, tolerance;
    std::vector<std::string> origin, chosen, least;
    for (size_t i = 0; i < r.units.size(); ++i) {
      unit.push_back(static_cast<double>(i));
      type.push_back(r.units[i].unit.force_type);
      pre.push_back(r.units[i].unit.pre_state);
      post.push_back(r.units[i].unit.post_state);
      origin.push_back(r.units[i].origin());
      chosen.push_back(r.primitive_names[r.chosen[i]]);
      least.push_back(r.primitive_names[r.least[i]]);
      tolerance.push_back(r.tie_tolerance[i]);
    }
    t.add("hoi", unit).add("force_type", type).add("pre_state", pre).add("post_state", post).add("origin", origin).add("chosen", chosen);
    t.add("least", least).add("tie_tolerance", tolerance);
    for (size_t m = 0; m < r.primitive_names.size(); ++m) {
      const Eigen::VectorXd col = r.kl.col(static_cast<Eigen::Index>(m));
      t.add("kl_" + r.primitive_names[m], std::vector<double>(col.data(), col.data() + col.size()));
    }
    size_t repaired = 0;
    for (const auto& u : r.units) repaired += u.inserted;
    ctx.log().info("{} hoi units ({} inserted by the state repair) -> {} primitives: {}", r.units.size(), repaired,
                   r.plan.steps.size(), fmt::join(r.plan.actions(), " "));
    plot_kl(ctx.results() / "kl.svg", r);  // the paper's Fig. 8b
    plot_force_types(ctx.artifacts() / "force_types", *p, *forces, r);
    ctx.set(kl, Matrix{r.kl});
    ctx.set(kl_table, std::move(t));
    ctx.set(plan, std::move(r.plan));
  }
};

void register_mirror_plan_stage(Registry& r) { r.stage<MirrorPlanStage>(); }

}  // namespace pipeline::baxter
