// The filtering algorithm (Kanungo, Mount, Netanyahu, Piatko, Silverman, Wu: "An efficient
// k-means clustering algorithm: analysis and implementation", PAMI 24(7), 2002).
//
// A kd-tree over the points stores, per node, its bounding box, point count and coordinate
// sum. Each Lloyd step walks the tree with a candidate set of centroids: at a node, the
// candidate z* nearest the box centre is kept and every candidate z that is farther than z*
// from all of the box (tested at the box corner furthest in the direction z - z*) is dropped;
// once one candidate is left, the whole node goes to it in O(d). In low dimension most nodes
// are settled high up, so a step costs far less than n * k distances.
#include "distance_kernels.h"
#include "kmeans_detail.h"

#include <pipe/parallel.h>

#include <algorithm>
#include <limits>
#include <numeric>

namespace pipeline::cluster::detail {

class KdTree {
 public:
  struct Node {
    Eigen::VectorXd low, high, sum;
    double count = 0;
    double scatter = 0;  // sum of squared distances of the node's points to their mean
    std::ptrdiff_t begin = 0, end = 0;  // into order
    int left = -1, right = -1;
    bool leaf() const { return left < 0; }
  };

  explicit KdTree(const RowMatrix& points) : order_(static_cast<size_t>(points.rows())) {
    std::iota(order_.begin(), order_.end(), 0);
    nodes_.reserve(static_cast<size_t>(2 * points.rows() / kLeafSize + 2));
    build(points, 0, points.rows(), 0);
  }

  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<std::ptrdiff_t>& order() const { return order_; }

  // Nodes at a fixed depth (or shallower leaves): the units of parallel work.
  std::vector<int> frontier(int depth) const {
    std::vector<int> current{0};
    for (int level = 0; level < depth; ++level) {
      std::vector<int> next;
      for (int id : current) {
        const Node& node = nodes_[static_cast<size_t>(id)];
        if (node.leaf()) {
          next.push_back(id);
        } else {
          next.push_back(node.left);
          next.push_back(node.right);
        }
      }
      current.swap(next);
    }
    return current;
  }

  static constexpr std::ptrdiff_t kLeafSize = 16;
  static constexpr int kMaxDepth = 64;

 private:
  int build(const RowMatrix& points, std::ptrdiff_t begin, std::ptrdiff_t end, int depth) {
    const int id = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    Node node;
    node.begin = begin;
    node.end = end;
    node.count = static_cast<double>(end - begin);
    node.low = node.high = points.row(order_[static_cast<size_t>(begin)]).transpose();
    node.sum = Eigen::VectorXd::Zero(points.cols());
    for (std::ptrdiff_t i = begin; i < end; ++i) {
      const auto x = points.row(order_[static_cast<size_t>(i)]).transpose();
      node.low = node.low.cwiseMin(x);
      node.high = node.high.cwiseMax(x);
      node.sum += x;
    }
    const Eigen::VectorXd mean = node.sum / node.count;
    for (std::ptrdiff_t i = begin; i < end; ++i)
      node.scatter += squared_distance(points.row(order_[static_cast<size_t>(i)]).data(), mean.data(), points.cols());
    Eigen::Index axis;
    const double width = (node.high - node.low).maxCoeff(&axis);
    if (end - begin > kLeafSize && width > 0 && depth < kMaxDepth) {
      // Median split on the widest side keeps the tree balanced whatever the distribution.
      const std::ptrdiff_t middle = begin + (end - begin) / 2;
      std::nth_element(order_.begin() + begin, order_.begin() + middle, order_.begin() + end,
                       [&](std::ptrdiff_t a, std::ptrdiff_t b) { return points(a, axis) < points(b, axis); });
      node.left = build(points, begin, middle, depth + 1);
      node.right = build(points, middle, end, depth + 1);
    }
    nodes_[static_cast<size_t>(id)] = std::move(node);
    return id;
  }

  std::vector<Node> nodes_;
  std::vector<std::ptrdiff_t> order_;
};

std::shared_ptr<const KdTree> build_kdtree(const RowMatrix& points) { return std::make_shared<KdTree>(points); }

namespace {

struct Accumulator {
  RowMatrix sums;
  Eigen::VectorXd counts;
  double inertia = 0;
};

class Filter {
 public:
  Filter(const RowMatrix& points, const KdTree& tree, const RowMatrix& centroids)
      : points_(points), tree_(tree), centroids_(centroids), dimension_(points.cols()) {}

  // Longest candidate list chain a walk can need: one list per level of the tree.
  static std::size_t scratch_size(int clusters) { return static_cast<std::size_t>(clusters) * (KdTree::kMaxDepth + 2); }

  // `candidates` holds `count` centroid ids; each level writes the candidates it keeps right
  // after its parent's list, so the walk allocates nothing.
  void run(int node_id, int* candidates, int count, Accumulator& acc) const {
    const KdTree::Node& node = tree_.nodes()[static_cast<size_t>(node_id)];
    if (node.leaf()) {
      for (std::ptrdiff_t p = node.begin; p < node.end; ++p) {
        const double* x = points_.row(tree_.order()[static_cast<size_t>(p)]).data();
        int best = candidates[0];
        double best_d2 = std::numeric_limits<double>::infinity();
        for (int c = 0; c < count; ++c) {
          const double d2 = squared_distance(centroid(candidates[c]), x, dimension_);
          if (d2 < best_d2) best_d2 = d2, best = candidates[c];
        }
        double* sum = acc.sums.row(best).data();
        for (std::ptrdiff_t j = 0; j < dimension_; ++j) sum[j] += x[j];
        acc.counts[best] += 1;
        acc.inertia += best_d2;
      }
      return;
    }
    const double *low = node.low.data(), *high = node.high.data();
    int nearest = candidates[0];
    double nearest_d2 = std::numeric_limits<double>::infinity();
    for (int c = 0; c < count; ++c) {
      const double* z = centroid(candidates[c]);
      double d2 = 0;
      for (std::ptrdiff_t j = 0; j < dimension_; ++j) {
        const double e = z[j] - 0.5 * (low[j] + high[j]);
        d2 += e * e;
      }
      if (d2 < nearest_d2) nearest_d2 = d2, nearest = candidates[c];
    }
    int* kept = candidates + count;
    int kept_count = 0;
    for (int c = 0; c < count; ++c)
      if (candidates[c] == nearest || !farther_everywhere(candidates[c], nearest, node)) kept[kept_count++] = candidates[c];
    if (kept_count == 1) {
      acc.sums.row(nearest) += node.sum.transpose();
      acc.counts[nearest] += node.count;
      // Sum of |x - c|^2 = scatter about the mean + count |mean - c|^2: no cancellation.
      const double* c = centroid(nearest);
      double offset = 0;
      for (std::ptrdiff_t j = 0; j < dimension_; ++j) {
        const double e = node.sum[j] / node.count - c[j];
        offset += e * e;
      }
      acc.inertia += node.scatter + node.count * offset;
      return;
    }
    run(node.left, kept, kept_count, acc);
    run(node.right, kept, kept_count, acc);
  }

 private:
  const double* centroid(int z) const { return centroids_.data() + z * dimension_; }

  // Whether z is farther than z_star from every point of the node's box: tested at the box
  // corner furthest in the direction z - z_star.
  bool farther_everywhere(int z, int z_star, const KdTree::Node& node) const {
    const double *cz = centroid(z), *cs = centroid(z_star);
    double to_z = 0, to_star = 0;
    for (std::ptrdiff_t j = 0; j < dimension_; ++j) {
      const double corner = cz[j] > cs[j] ? node.high[j] : node.low[j];
      to_z += (cz[j] - corner) * (cz[j] - corner);
      to_star += (cs[j] - corner) * (cs[j] - corner);
    }
    return to_z >= to_star;
  }

  const RowMatrix& points_;
  const KdTree& tree_;
  const RowMatrix& centroids_;
  const std::ptrdiff_t dimension_;
};

}  // namespace

RunResult run_kdtree(const RowMatrix& points, const Eigen::VectorXd& point_norms, const KdTree& tree,
                     RowMatrix centroids, const RunSettings& settings) {
  RunResult run;
  const int k = static_cast<int>(centroids.rows());
  const std::vector<int> work = tree.frontier(6);  // up to 64 subtrees, whatever the thread count
  std::vector<Accumulator> partial(work.size());
  // One filtering pass: per-centroid sums, counts and the inertia of the nearest-centroid
  // assignment, reduced in subtree order.
  const auto walk = [&](Accumulator& total) {
    const Filter filter(points, tree, centroids);
    parallel_blocks(static_cast<std::ptrdiff_t>(work.size()), 1, settings.threads, [&](BlockRange r) {
      Accumulator& acc = partial[r.index];
      acc.sums = RowMatrix::Zero(k, points.cols());
      acc.counts = Eigen::VectorXd::Zero(k);
      acc.inertia = 0;
      std::vector<int> candidates(Filter::scratch_size(k));
      std::iota(candidates.begin(), candidates.begin() + k, 0);
      filter.run(work[r.index], candidates.data(), k, acc);
    });
    total.sums = RowMatrix::Zero(k, points.cols());
    total.counts = Eigen::VectorXd::Zero(k);
    total.inertia = 0;
    for (const Accumulator& acc : partial) {
      total.sums += acc.sums;
      total.counts += acc.counts;
      total.inertia += acc.inertia;
    }
  };
  Accumulator total;
  for (run.iterations = 1; run.iterations <= settings.max_iterations; ++run.iterations) {
    if (settings.check_cancelled && *settings.check_cancelled) (*settings.check_cancelled)();
    walk(total);
    if ((total.counts.array() == 0).any()) {
      // Rare: fall back to explicit labels to find the points farthest from their centroid.
      Eigen::VectorXi labels;
      Eigen::VectorXd distance_sq;
      assign_all(points, point_norms, centroids, settings.threads, labels, distance_sq);
      cluster_sums(points, labels, k, settings.threads, total.sums, total.counts);
      run.repairs += repair_empty_clusters(points, labels, distance_sq, total.sums, total.counts);
    }
    RowMatrix updated = means(total.sums, total.counts);
    const double shift = (updated - centroids).squaredNorm();
    centroids = std::move(updated);
    if (shift <= settings.shift_tolerance) {
      run.converged = true;
      break;
    }
  }
  run.iterations = std::min(run.iterations, settings.max_iterations);
  if (!settings.labels) {
    walk(total);  // the inertia of the final centroids, without labelling every point
    run.inertia = total.inertia;
  }
  run.centroids = std::move(centroids);
  if (settings.labels) finish(points, point_norms, settings.threads, run);
  return run;
}

}  // namespace pipeline::cluster::detail
