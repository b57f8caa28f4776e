#include "force_categorization.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <algorithm>

namespace pipeline::cluster {
namespace {

struct Run {
  int first, last, type;
  int length() const { return last - first + 1; }
};

std::vector<Run> runs_of(const Eigen::VectorXi& labels) {
  std::vector<Run> runs;
  for (int f = 0; f < labels.size(); ++f) {
    if (!runs.empty() && runs.back().type == labels[f]) {
      runs.back().last = f;
    } else {
      runs.push_back({f, f, labels[f]});
    }
  }
  return runs;
}

// Absorbs runs shorter than min_frames into their predecessor (or successor at the start),
// then merges neighbours that now share a type.
std::vector<Run> absorb_short_runs(std::vector<Run> runs, int min_frames) {
  if (min_frames <= 1 || runs.size() <= 1) return runs;
  std::vector<Run> kept;
  for (const Run& run : runs) {
    if (!kept.empty() && (run.length() < min_frames || run.type == kept.back().type)) {
      kept.back().last = run.last;
    } else if (!kept.empty() && kept.size() == 1 && kept.front().length() < min_frames) {
      kept.front() = {kept.front().first, run.last, run.type};  // a short first run joins its successor
    } else {
      kept.push_back(run);
    }
  }
  return kept;
}

}  // namespace

Categorization categorize_forces(const VertexForces& forces, const ForceClustering& clustering,
                                 const CategorizationOptions& options) {
  const int types = static_cast<int>(clustering.centroids.rows());
  if (clustering.labels.size() != forces.demos.size())
    throw Error(fmt::format("clustering has {} demonstrations, forces have {}", clustering.labels.size(),
                            forces.demos.size()));
  if (options.min_segment_frames < 1)
    throw Error(fmt::format("min_segment_frames must be at least 1, got {}", options.min_segment_frames));
  Categorization out;
  ForceTypes& t = out.types;
  t.method = clustering.method;
  t.inertia = clustering.inertia;
  const Eigen::Index vertices = forces.demos.empty() ? 0 : forces.demos.front().magnitude.cols();
  if (clustering.centroids.cols() != vertices)
    throw Error(fmt::format("clustering centroids have {} vertices, forces have {}", clustering.centroids.cols(), vertices));

  Eigen::MatrixXd type_sums = Eigen::MatrixXd::Zero(types, vertices);
  Eigen::VectorXd type_counts = Eigen::VectorXd::Zero(types);
  std::vector<Eigen::RowVectorXd> segment_means;
  for (size_t d = 0; d < forces.demos.size(); ++d) {
    const VertexForceSeries& demo = forces.demos[d];
    const Eigen::VectorXi& labels = clustering.labels[d];
    if (labels.size() != demo.magnitude.rows())
      throw Error(fmt::format("clustering labels {} frames of demonstration '{}', which has {}", labels.size(),
                              demo.demo_id, demo.magnitude.rows()));
    for (Eigen::Index f = 0; f < labels.size(); ++f)
      if (labels[f] < 0 || labels[f] >= types)
        throw Error(fmt::format("clustering: demonstration '{}' frame {} has label {} outside 0..{}", demo.demo_id, f,
                                labels[f], types - 1));
    t.demo_ids.push_back(demo.demo_id);
    // The segment means are taken over a column-major copy so that their additions, hence their
    // bits, keep the order of the column-major storage earlier versions used.
    const Eigen::MatrixXd by_vertex = demo.magnitude;
    for (const Run& run : absorb_short_runs(runs_of(labels), options.min_segment_frames)) {
      ForceSegment segment;
      segment.demo = static_cast<int>(d);
      segment.first_frame = run.first;
      segment.last_frame = run.last;
      segment.type = run.type;
      segment.t_begin = demo.time[run.first];
      segment.t_end = demo.time[run.last];
      t.segments.push_back(segment);
      segment_means.push_back(by_vertex.middleRows(run.first, run.length()).colwise().mean());
    }
    // F_k follows eq. 3 literally: the frames the clustering gave type k, merged runs or not.
    for (Eigen::Index f = 0; f < labels.size(); ++f) {
      type_sums.row(labels[f]) += demo.magnitude.row(f);
      type_counts[labels[f]] += 1;
    }
    t.labels.push_back(labels);
  }

  // F_k (eq. 3): the mean of every frame of type k. A type no frame carries keeps its centroid.
  t.centroids = clustering.centroids;
  t.type_frames.assign(static_cast<size_t>(types), 0);
  for (int k = 0; k < types; ++k) {
    t.type_frames[static_cast<size_t>(k)] = static_cast<int>(type_counts[k]);
    if (type_counts[k] > 0) {
      t.centroids.row(k) = type_sums.row(k) / type_counts[k];
    } else {
      out.warnings.push_back(fmt::format("force type {} labels no frame", k));
    }
  }
  t.segment_means.resize(static_cast<Eigen::Index>(segment_means.size()), vertices);
  for (size_t s = 0; s < segment_means.size(); ++s) t.segment_means.row(static_cast<Eigen::Index>(s)) = segment_means[s];

  // "No force" (the paper's type 3 in Fig. 3a): the type of smallest mean magnitude, if small.
  Eigen::Index weakest = 0;
  const double weakest_mean = (t.centroids.rowwise().sum() / static_cast<double>(std::max<Eigen::Index>(1, vertices)))
                                  .minCoeff(&weakest);
  if (weakest_mean <= options.no_force_threshold) {
    t.no_force_type = static_cast<int>(weakest);
  } else {
    out.warnings.push_back(fmt::format(
        "no force type: the weakest type ({}) has a mean magnitude of {:.4g} N per vertex, above no_force_threshold "
        "{:.4g} N; the demonstrations may never release the object",
        weakest, weakest_mean, options.no_force_threshold));
  }
  return out;
}

}  // namespace pipeline::cluster
