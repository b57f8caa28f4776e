#include "force_types_stage.h"

#include "force_categorization.h"
#include "force_frames.h"

namespace pipeline::cluster {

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
  ctx.set(force_types, std::move(result.types));
}

}  // namespace pipeline::cluster
