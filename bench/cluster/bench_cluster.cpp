// K-means benchmarks on realistic force data (10 demonstrations x 1000 frames x 2000 vertices,
// 21 types) and on a low-dimensional set (100000 points in 3-D, 21 clusters).
//
//   bench_cluster                          Google Benchmark cases
//   bench_cluster --write-data DIR         writes DIR/forces.npy and DIR/lowdim.npy
//   bench_cluster --fit FILE.npy [--clusters 21] [--restarts 10] [--method auto] [--threads 2]
//                                          one timed fit, printed as JSON (for compare_sklearn.py)
#include "kmeans.h"
#include "synthetic_forces.h"

#include <pipe/io.h>

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

namespace pc = pipeline::cluster;

namespace {

const pc::RowMatrix& force_frames() {
  static const pc::RowMatrix frames = pc::bench::synthetic_force_frames(10, 1000, 2000, 21, 1);
  return frames;
}
const pc::RowMatrix& low_dimensional() {
  static const pc::RowMatrix points = pc::bench::synthetic_blobs(100000, 3, 21, 2);
  return points;
}

void fit(benchmark::State& state, const pc::RowMatrix& points, pc::KMeansMethod method) {
  pc::KMeansOptions options;
  options.clusters = 21;
  options.restarts = static_cast<int>(state.range(0));
  options.threads = 2;
  options.method = method;
  double inertia = 0;
  for (auto _ : state) inertia = pc::kmeans(points, options).inertia;
  state.counters["inertia"] = inertia;
}

void BM_Forces_Hamerly(benchmark::State& s) { fit(s, force_frames(), pc::KMeansMethod::Hamerly); }
void BM_Forces_Lloyd(benchmark::State& s) { fit(s, force_frames(), pc::KMeansMethod::Lloyd); }
void BM_LowDim_KdTree(benchmark::State& s) { fit(s, low_dimensional(), pc::KMeansMethod::KdTree); }
void BM_LowDim_Hamerly(benchmark::State& s) { fit(s, low_dimensional(), pc::KMeansMethod::Hamerly); }
void BM_LowDim_Lloyd(benchmark::State& s) { fit(s, low_dimensional(), pc::KMeansMethod::Lloyd); }

BENCHMARK(BM_Forces_Hamerly)->Arg(1)->Arg(10)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Forces_Lloyd)->Arg(1)->Arg(10)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LowDim_KdTree)->Arg(1)->Arg(10)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LowDim_Hamerly)->Arg(1)->Arg(10)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LowDim_Lloyd)->Arg(1)->Arg(10)->Unit(benchmark::kMillisecond);

int fit_file(int argc, char** argv) {
  std::string file, method = "auto";
  pc::KMeansOptions options;
  options.threads = 2;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--fit") file = value;
    else if (flag == "--clusters") options.clusters = std::stoi(value);
    else if (flag == "--restarts") options.restarts = std::stoi(value);
    else if (flag == "--method") method = value;
    else if (flag == "--threads") options.threads = static_cast<unsigned>(std::stoi(value));
    else if (flag == "--seed") options.seed = std::stoull(value);
    else if (flag == "--tolerance") options.tolerance = std::stod(value);
    else { std::fprintf(stderr, "unknown flag %s\n", flag.c_str()); return 2; }
  }
  options.method = pc::parse_kmeans_method(method);
  const pc::RowMatrix points = pipeline::io::read_npy_rows(file);
  const auto start = std::chrono::steady_clock::now();
  const pc::KMeansResult result = pc::kmeans(points, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("{\"inertia\": %.17g, \"seconds\": %.6f, \"method\": \"%s\", \"iterations\": %d, \"converged\": %s}\n",
              result.inertia, seconds, pc::to_string(result.method).c_str(), result.iterations,
              result.converged ? "true" : "false");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 3 && std::strcmp(argv[1], "--write-data") == 0) {
    const std::filesystem::path dir = argv[2];
    std::filesystem::create_directories(dir);
    pipeline::io::write_npy_rows(dir / "forces.npy", force_frames());
    pipeline::io::write_npy_rows(dir / "lowdim.npy", low_dimensional());
    return 0;
  }
  if (argc >= 3 && std::strcmp(argv[1], "--fit") == 0) return fit_file(argc, argv);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
