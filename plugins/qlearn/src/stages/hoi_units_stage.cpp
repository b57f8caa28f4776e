#include "hoi_units_stage.h"

#include "hoi_diagram.h"
#include "hoi_extraction.h"

namespace pipeline::qlearn {

void HoiUnitsStage::run(Context& ctx) const {
  HoiOptions options;
  options.mode = ctx.param(mode) == "greedy" ? HoiMode::GreedyRollout : HoiMode::DemonstratedChanges;
  options.keep_unchanged = ctx.param(keep_unchanged);
  HoiResult result = extract_hoi_units(*ctx.get(problem), *ctx.get(q_table), options);
  for (const std::string& warning : result.warnings) ctx.log().warn("{}", warning);
  size_t units = 0;
  for (const auto& s : result.sequences.sequences) units += s.size();
  ctx.log().info("{} hoi sequences, {} units", result.sequences.sequences.size(), units);
  const DecisionProblem& p = *ctx.get(problem);
  write_hoi_diagram(ctx.artifacts() / "hoi_units.svg", result.sequences, [&](int s) { return p.is_goal(s); });
  ctx.set(hoi, std::move(result.sequences));
}

}  // namespace pipeline::qlearn
