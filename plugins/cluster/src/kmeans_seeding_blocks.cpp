// Greedy k-means++ in a few dimensions. There a seeding step is cheap per point but touches all
// of them; most points are nowhere near a new candidate. The points are sorted into blocks of
// neighbours (recursive median splits, as in a kd-tree) with a bounding box each, and a block
// whose box is farther from a candidate than the block's largest current distance is skipped
// whole: no point of it can come closer. Candidates are drawn with probability proportional to
// the squared distance, as always, through per-block sums instead of a running sum over all
// points; the candidate that lowers the potential most is kept.
#include "distance_kernels.h"
#include "kmeans_detail.h"

#include <pipe/error.h>
#include <pipe/parallel.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

namespace pipeline::cluster::detail {
namespace {

constexpr std::ptrdiff_t kBlockPoints = 64;

// The points reordered block by block, and every block's bounding box.
struct Blocks {
  std::vector<std::ptrdiff_t> order;  // original index of every sorted point
  std::vector<std::ptrdiff_t> start;  // block b holds sorted points start[b] .. start[b + 1] - 1
  RowMatrix sorted, low, high;
  std::ptrdiff_t count() const { return static_cast<std::ptrdiff_t>(start.size()) - 1; }
};

void split(const RowMatrix& points, std::vector<std::ptrdiff_t>& order, std::ptrdiff_t begin, std::ptrdiff_t end,
           std::vector<std::ptrdiff_t>& start) {
  if (end - begin <= kBlockPoints) {
    start.push_back(begin);
    return;
  }
  // Split across the widest side of the range's bounding box.
  const std::ptrdiff_t d = points.cols();
  std::vector<double> low(static_cast<size_t>(d), std::numeric_limits<double>::infinity());
  std::vector<double> high(static_cast<size_t>(d), -std::numeric_limits<double>::infinity());
  for (std::ptrdiff_t i = begin; i < end; ++i) {
    const double* x = points.row(order[static_cast<size_t>(i)]).data();
    for (std::ptrdiff_t j = 0; j < d; ++j) {
      low[static_cast<size_t>(j)] = std::min(low[static_cast<size_t>(j)], x[j]);
      high[static_cast<size_t>(j)] = std::max(high[static_cast<size_t>(j)], x[j]);
    }
  }
  std::ptrdiff_t axis = 0;
  for (std::ptrdiff_t j = 1; j < d; ++j)
    if (high[static_cast<size_t>(j)] - low[static_cast<size_t>(j)] > high[static_cast<size_t>(axis)] - low[static_cast<size_t>(axis)])
      axis = j;
  const std::ptrdiff_t middle = begin + (end - begin) / 2;
  std::nth_element(order.begin() + begin, order.begin() + middle, order.begin() + end,
                   [&](std::ptrdiff_t a, std::ptrdiff_t b) { return points(a, axis) < points(b, axis); });
  split(points, order, begin, middle, start);
  split(points, order, middle, end, start);
}

Blocks make_blocks(const RowMatrix& points) {
  Blocks b;
  b.order.resize(static_cast<size_t>(points.rows()));
  std::iota(b.order.begin(), b.order.end(), 0);
  split(points, b.order, 0, points.rows(), b.start);
  b.start.push_back(points.rows());
  b.sorted.resize(points.rows(), points.cols());
  for (std::ptrdiff_t p = 0; p < points.rows(); ++p) b.sorted.row(p) = points.row(b.order[static_cast<size_t>(p)]);
  b.low.resize(b.count(), points.cols());
  b.high.resize(b.count(), points.cols());
  for (std::ptrdiff_t k = 0; k < b.count(); ++k) {
    const auto rows = b.sorted.middleRows(b.start[static_cast<size_t>(k)], b.start[static_cast<size_t>(k) + 1] - b.start[static_cast<size_t>(k)]);
    b.low.row(k) = rows.colwise().minCoeff();
    b.high.row(k) = rows.colwise().maxCoeff();
  }
  return b;
}

// Squared distance from x to the nearest point of block k's box.
double box_distance(const Blocks& blocks, std::ptrdiff_t k, const double* x) {
  const double *low = blocks.low.row(k).data(), *high = blocks.high.row(k).data();
  double sum = 0;
  for (std::ptrdiff_t j = 0; j < blocks.low.cols(); ++j) {
    const double e = std::max({0.0, low[j] - x[j], x[j] - high[j]});
    sum += e * e;
  }
  return sum;
}

Seeds seed_one(const Blocks& blocks, int clusters, std::mt19937_64& rng, const std::function<void()>* check_cancelled) {
  const RowMatrix& points = blocks.sorted;
  const std::ptrdiff_t n = points.rows(), d = points.cols(), nb = blocks.count();
  const int trials = 2 + static_cast<int>(std::log(static_cast<double>(clusters)));
  const auto first = [&](std::ptrdiff_t k) { return blocks.start[static_cast<size_t>(k)]; };
  RowMatrix centres(clusters, d), candidates(trials, d);
  // The same draw as the full scan: a point uniformly at random, by original index.
  const std::ptrdiff_t origin = std::uniform_int_distribution<std::ptrdiff_t>(0, n - 1)(rng);
  centres.row(0) = points.row(std::find(blocks.order.begin(), blocks.order.end(), origin) - blocks.order.begin());

  // Per sorted point: squared distance to the nearest centre, and that centre. Per block: the
  // sum (for drawing) and the largest (for skipping) of those distances.
  Eigen::VectorXd closest(n), block_sum(nb), block_max(nb), cumulative(nb);
  Eigen::VectorXi owner = Eigen::VectorXi::Zero(n);
  const auto summarise = [&](std::ptrdiff_t k) {
    double sum = 0, largest = 0;
    for (std::ptrdiff_t p = first(k); p < first(k + 1); ++p) sum += closest[p], largest = std::max(largest, closest[p]);
    block_sum[k] = sum;
    block_max[k] = largest;
  };
  for (std::ptrdiff_t p = 0; p < n; ++p) closest[p] = squared_distance(points.row(p).data(), centres.row(0).data(), d);
  for (std::ptrdiff_t k = 0; k < nb; ++k) summarise(k);

  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> reduction(static_cast<size_t>(trials));
  for (int c = 1; c < clusters; ++c) {
    if (check_cancelled && *check_cancelled) (*check_cancelled)();
    std::partial_sum(block_sum.data(), block_sum.data() + nb, cumulative.data());
    const double potential = cumulative[nb - 1];
    if (!(potential > 0))
      throw Error(fmt::format("k-means: only {} distinct points, fewer than the {} clusters asked for", c, clusters));
    for (int t = 0; t < trials; ++t) {
      const double target = unit(rng) * potential;
      std::ptrdiff_t k = std::upper_bound(cumulative.data(), cumulative.data() + nb, target) - cumulative.data();
      while (k >= nb || block_sum[k] == 0) k = k >= nb ? nb - 1 : k - 1;  // rounding at the end
      double left = target - (k > 0 ? cumulative[k - 1] : 0.0);
      std::ptrdiff_t pick = first(k);
      for (std::ptrdiff_t p = first(k); p < first(k + 1); ++p) {
        if (closest[p] > 0) pick = p;
        if ((left -= closest[p]) < 0 && closest[p] > 0) break;
      }
      candidates.row(t) = points.row(pick);
    }
    // How much each candidate would lower the potential; blocks out of reach add nothing.
    std::fill(reduction.begin(), reduction.end(), 0.0);
    for (std::ptrdiff_t k = 0; k < nb; ++k)
      for (int t = 0; t < trials; ++t) {
        const double* z = candidates.row(t).data();
        if (box_distance(blocks, k, z) >= block_max[k]) continue;
        double gain = 0;
        for (std::ptrdiff_t p = first(k); p < first(k + 1); ++p)
          gain += std::max(0.0, closest[p] - squared_distance(points.row(p).data(), z, d));
        reduction[static_cast<size_t>(t)] += gain;
      }
    const int best = static_cast<int>(std::max_element(reduction.begin(), reduction.end()) - reduction.begin());
    centres.row(c) = candidates.row(best);
    const double* z = centres.row(c).data();
    for (std::ptrdiff_t k = 0; k < nb; ++k) {
      if (box_distance(blocks, k, z) >= block_max[k]) continue;
      for (std::ptrdiff_t p = first(k); p < first(k + 1); ++p) {
        const double d2 = squared_distance(points.row(p).data(), z, d);
        if (d2 < closest[p]) closest[p] = d2, owner[p] = c;
      }
      summarise(k);
    }
  }
  Seeds seeds{std::move(centres), Eigen::VectorXi(n)};
  for (std::ptrdiff_t p = 0; p < n; ++p) seeds.nearest[blocks.order[static_cast<size_t>(p)]] = owner[p];
  return seeds;
}

}  // namespace

std::vector<Seeds> seed_restarts_in_blocks(const RowMatrix& points, int clusters, unsigned threads,
                                           std::vector<std::mt19937_64>& rngs,
                                           const std::function<void()>* check_cancelled) {
  const Blocks blocks = make_blocks(points);
  std::vector<Seeds> seeds(rngs.size());
  // One restart per thread: a restart's step is too short to share.
  parallel_blocks(static_cast<std::ptrdiff_t>(rngs.size()), 1, threads, [&](BlockRange r) {
    seeds[r.index] = seed_one(blocks, clusters, rngs[r.index], check_cancelled);
  });
  return seeds;
}

}  // namespace pipeline::cluster::detail
