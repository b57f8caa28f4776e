// Greedy k-means++ for all restarts at once. Each step of every restart scans all points; doing
// the step of all restarts in the same scan reads each point from memory once instead of once
// per restart (a quarter of the seeding time on the benchmark's 16 kB force frames), and gives
// the threads enough work to be worth starting. Every restart draws from its own generator and
// does exactly the arithmetic it would do alone, so its centres do not depend on how many
// restarts share the scan.
#include "distance_kernels.h"
#include "kmeans_detail.h"

#include <pipe/error.h>
#include <pipe/parallel.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <vector>

namespace pipeline::cluster::detail {
namespace {

// 2 + log k local trials: 32 would take k > 10^13.
constexpr int kMaxTrials = 32;
// Memory for the per-point trial distances of the restarts seeded together.
constexpr double kScratchBytes = 64.0 * (1 << 20);

// One restart's seeding.
struct Seeding {
  std::mt19937_64* rng = nullptr;
  RowMatrix centres, candidates;
  Eigen::MatrixXd to_candidate;  // column j: squared distances from centre j to the candidates
  Eigen::VectorXd closest;       // squared distance of every point to its nearest chosen centre
  Eigen::VectorXd cumulative;    // running sum of closest, from which candidates are drawn
  Eigen::VectorXi owner;         // that nearest centre
  RowMatrix improved;            // min(closest, distance to candidate t), per point
  RowMatrix block_potentials;    // per block of points, the sum of improved per trial
};

void seed_group(const RowMatrix& points, int clusters, unsigned threads, std::mt19937_64* rngs, std::size_t count,
                const std::function<void()>* check_cancelled, Seeds* out) {
  const std::ptrdiff_t n = points.rows(), d = points.cols();
  const int trials = 2 + static_cast<int>(std::log(static_cast<double>(clusters)));
  const auto row = [d](const RowMatrix& m, std::ptrdiff_t i) { return m.data() + i * d; };
  const size_t blocks = block_count(n, kBlock);
  std::uniform_real_distribution<double> unit(0.0, 1.0);

  std::vector<Seeding> group(count);
  for (size_t r = 0; r < count; ++r) {
    Seeding& s = group[r];
    s.rng = &rngs[r];
    s.centres.resize(clusters, d);
    s.centres.row(0) = points.row(std::uniform_int_distribution<std::ptrdiff_t>(0, n - 1)(*s.rng));
    s.candidates.resize(trials, d);
    s.to_candidate.resize(trials, clusters);
    s.closest.resize(n);
    s.cumulative.resize(n);
    s.owner = Eigen::VectorXi::Zero(n);
    s.improved.resize(n, trials);
    s.block_potentials.resize(static_cast<Eigen::Index>(blocks), trials);
  }
  parallel_blocks(n, kBlock, threads, [&](BlockRange b) {
    for (std::ptrdiff_t i = b.begin; i < b.end; ++i)
      for (Seeding& s : group) s.closest[i] = squared_distance(row(points, i), row(s.centres, 0), d);
  });
  for (Seeding& s : group) std::partial_sum(s.closest.data(), s.closest.data() + n, s.cumulative.data());

  for (int c = 1; c < clusters; ++c) {
    if (check_cancelled && *check_cancelled) (*check_cancelled)();
    for (Seeding& s : group) {
      const double potential = s.cumulative[n - 1];
      if (!(potential > 0))
        throw Error(fmt::format("k-means: only {} distinct points, fewer than the {} clusters asked for", c, clusters));
      for (int t = 0; t < trials; ++t) {
        const double target = unit(*s.rng) * potential;
        const std::ptrdiff_t i = std::min<std::ptrdiff_t>(
            std::upper_bound(s.cumulative.data(), s.cumulative.data() + n, target) - s.cumulative.data(), n - 1);
        s.candidates.row(t) = points.row(i);
      }
      for (int j = 0; j < c; ++j)
        for (int t = 0; t < trials; ++t) s.to_candidate(t, j) = squared_distance(row(s.centres, j), row(s.candidates, t), d);
    }
    // A candidate at least twice as far from a point's centre as the point itself cannot come
    // closer to the point (triangle inequality): most distances of a clustered set are skipped,
    // and the result is the same as computing them all.
    parallel_blocks(n, kBlock, threads, [&](BlockRange b) {
      // Locals rather than the matrices' entries: the compiler cannot otherwise tell that
      // writing `improved` leaves them unchanged, and reloads them for every trial.
      std::vector<std::array<double, kMaxTrials>> sums(count, std::array<double, kMaxTrials>{});
      for (std::ptrdiff_t i = b.begin; i < b.end; ++i) {
        const double* x = row(points, i);  // read from memory once, for every restart
        for (size_t r = 0; r < count; ++r) {
          Seeding& s = group[r];
          const double current = s.closest[i];
          const double* to_candidate = &s.to_candidate(0, s.owner[i]);
          double* out = s.improved.row(i).data();
          for (int t = 0; t < trials; ++t) {
            double d2 = current;
            // In a few dimensions the distance costs less than a mispredicted test.
            if (d < kWideRow || to_candidate[t] < 4 * current) d2 = std::min(d2, squared_distance(x, row(s.candidates, t), d));
            out[t] = d2;
            sums[r][static_cast<size_t>(t)] += d2;
          }
        }
      }
      for (size_t r = 0; r < count; ++r)
        for (int t = 0; t < trials; ++t)
          group[r].block_potentials(static_cast<Eigen::Index>(b.index), t) = sums[r][static_cast<size_t>(t)];
    });
    parallel_blocks(static_cast<std::ptrdiff_t>(count), 1, threads, [&](BlockRange b) {
      Seeding& s = group[b.index];
      Eigen::RowVectorXd potentials = Eigen::RowVectorXd::Zero(trials);
      for (size_t block = 0; block < blocks; ++block) potentials += s.block_potentials.row(static_cast<Eigen::Index>(block));
      Eigen::Index best;
      potentials.minCoeff(&best);
      s.centres.row(c) = s.candidates.row(best);
      double running = 0;
      for (std::ptrdiff_t i = 0; i < n; ++i) {
        if (s.improved(i, best) < s.closest[i]) s.closest[i] = s.improved(i, best), s.owner[i] = c;
        s.cumulative[i] = running += s.closest[i];
      }
    });
  }
  for (size_t r = 0; r < count; ++r) out[r] = Seeds{std::move(group[r].centres), std::move(group[r].owner)};
}

}  // namespace

std::vector<Seeds> seed_restarts(const RowMatrix& points, int clusters, unsigned threads,
                                 std::vector<std::mt19937_64>& rngs, const std::function<void()>* check_cancelled) {
  const int trials = 2 + static_cast<int>(std::log(static_cast<double>(clusters)));
  if (trials > kMaxTrials) throw Error(fmt::format("k-means: {} clusters are too many to seed", clusters));
  // Short rows make the scan compute-bound: nothing to share, but whole blocks of points can be
  // ruled out at once.
  if (points.cols() < kWideRow) return seed_restarts_in_blocks(points, clusters, threads, rngs, check_cancelled);
  std::vector<Seeds> seeds(rngs.size());
  const double per_restart = static_cast<double>(points.rows()) * trials * sizeof(double);
  const std::size_t together =
      static_cast<std::size_t>(std::clamp(kScratchBytes / per_restart, 1.0, static_cast<double>(std::max<size_t>(1, rngs.size()))));
  for (std::size_t first = 0; first < rngs.size(); first += together)
    seed_group(points, clusters, threads, rngs.data() + first, std::min(together, rngs.size() - first), check_cancelled,
               seeds.data() + first);
  return seeds;
}

RowMatrix kmeans_plus_plus(const RowMatrix& points, int clusters, unsigned threads, std::mt19937_64& rng,
                           Eigen::VectorXi* nearest) {
  std::vector<std::mt19937_64> one{rng};
  std::vector<Seeds> seeds = seed_restarts(points, clusters, threads, one, nullptr);
  rng = one[0];
  if (nearest) *nearest = std::move(seeds[0].nearest);
  return std::move(seeds[0].centres);
}

}  // namespace pipeline::cluster::detail
