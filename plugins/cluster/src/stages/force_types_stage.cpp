#include "force_types_stage.h"

#include "force_categorization.h"
#include "force_frames.h"

#include <pipe/plot.h>

namespace pipeline::cluster {

namespace {

// The paper's Fig. 7c: the force types one exemplary demonstration goes through, as steps.
void plot_force_types(const std::filesystem::path& file, const ForceTypes& types) {
  plot::Series steps{"force type", {}, {}, "#d62728", 2.0, plot::Series::Style::steps};
  for (const ForceSegment& seg : types.segments) {
    if (seg.demo != 0) continue;
    steps.x.insert(steps.x.end(), {seg.t_begin, seg.t_end});
    steps.y.insert(steps.y.end(), {double(seg.type), double(seg.type)});
  }
  plot::line_chart(file, "Force types in demonstration " + types.demo_ids.front(), "time (s)", "force type", {steps});
}

}  // namespace

void ForceTypesStage::run(Context& ctx) const {
  const auto in = ctx.get(forces);
  stack_frames(*in);  // the same input checks as the clustering stages: NaN, shapes, all zero
  CategorizationOptions options;
  options.min_segment_frames = ctx.param(min_segment_frames);
  options.no_force_threshold = ctx.param(no_force_threshold);
  Categorization result = categorize_forces(*in, *ctx.get(clustering), options);
  for (const std::string& warning : result.warnings) ctx.log().warn("{}", warning);
  ctx.log().info("{} segments over {} demonstrations, {} force types, no-force type {}", result.types.segments.size(),
                 result.types.demo_ids.size(), result.types.centroids.rows(), result.types.no_force_type);
  if (!result.types.demo_ids.empty()) plot_force_types(ctx.artifacts() / "force_types.svg", result.types);
  ctx.set(force_types, std::move(result.types));
}

}  // namespace pipeline::cluster
