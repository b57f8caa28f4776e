#include "select_k_stage.h"

#include "force_frames.h"
#include "kmeans.h"
#include "silhouette.h"

#include <pipe/error.h>
#include <pipe/plot.h>

#include <fmt/format.h>

#include <algorithm>
#include <numeric>

namespace pipeline::cluster {

void SelectKStage::run(Context& ctx) const {
  const int low = ctx.param(k_min), high = ctx.param(k_max);
  if (low > high) throw Error(fmt::format("k_min ({}) is larger than k_max ({})", low, high));
  const RowMatrix points = stack_frames(*ctx.get(forces));
  if (points.rows() < high)
    throw Error(fmt::format("k_max ({}) is larger than the number of frames ({})", high, points.rows()));

  // One sample for every N, so the scores differ by the clustering only.
  std::vector<std::ptrdiff_t> rows(static_cast<size_t>(points.rows()));
  std::iota(rows.begin(), rows.end(), 0);
  std::shuffle(rows.begin(), rows.end(), ctx.rng());
  rows.resize(std::min<size_t>(rows.size(), static_cast<size_t>(ctx.param(silhouette_sample))));
  std::sort(rows.begin(), rows.end());
  const SilhouetteSample sample(points, std::move(rows));

  std::vector<double> ks, inertias, silhouettes;
  for (int k = low; k <= high; ++k) {
    ctx.check_cancelled();
    KMeansOptions options;
    options.clusters = k;
    options.restarts = ctx.param(restarts);
    options.threads = ctx.threads();
    options.seed = ctx.rng()();
    options.check_cancelled = [&ctx] { ctx.check_cancelled(); };
    const KMeansResult result = kmeans(points, options);
    ks.push_back(k);
    inertias.push_back(result.inertia);
    silhouettes.push_back(sample.score(result.labels, k));
    ctx.progress(static_cast<double>(k - low + 1) / (high - low + 1), fmt::format("N = {}", k));
  }
  const auto best = std::max_element(silhouettes.begin(), silhouettes.end()) - silhouettes.begin();
  ctx.log().info("highest silhouette {:.4f} at N = {}", silhouettes[static_cast<size_t>(best)],
                 ks[static_cast<size_t>(best)]);
  plot::line_chart(ctx.artifacts() / "select_k_inertia.svg", "K-means inertia against N", "number of force types N",
                   "inertia (N^2)", {{"inertia", ks, inertias, "#1f77b4"}});
  plot::line_chart(ctx.artifacts() / "select_k_silhouette.svg", "Silhouette against N", "number of force types N",
                   "silhouette", {{"silhouette", ks, silhouettes, "#d62728"}});
  Table table;
  table.add("clusters", ks).add("inertia", inertias).add("silhouette", silhouettes);
  ctx.set(scores, std::move(table));
}

}  // namespace pipeline::cluster
