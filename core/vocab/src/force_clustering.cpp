#include <pipe/vocab/force_clustering.h>

#include "integer_arrays.h"

#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/json_integers.h>

#include <fmt/format.h>

#include <filesystem>

namespace pipeline {
inline namespace v0 {

ForceClustering::~ForceClustering() = default;

namespace {

namespace fs = std::filesystem;

void write_force_clustering(const Value& value, const fs::path& dir) {
  const auto& c = dynamic_cast<const ForceClustering&>(value);
  fs::create_directories(dir);
  io::write_npy(dir / "centroids.npy", c.centroids);
  for (size_t i = 0; i < c.labels.size(); ++i)
    io::write_npy_vector(dir / fmt::format("labels_{}.npy", i), c.labels[i].cast<double>());
  io::write_json(dir / "index.json", {{"method", c.method},
                                      {"demo_ids", c.demo_ids},
                                      {"inertia", c.inertia},
                                      {"iterations", c.iterations},
                                      {"converged", c.converged}});
}

ValuePtr read_force_clustering(const fs::path& dir, int) {
  const nlohmann::json index = io::read_json(dir / "index.json");
  auto c = std::make_shared<ForceClustering>();
  try {
    c->method = index.at("method").get<std::string>();
    c->demo_ids = index.at("demo_ids").get<std::vector<std::string>>();
    c->inertia = index.at("inertia").get<double>();
    c->iterations = io::json_integer<int>(index.at("iterations"));
    c->converged = index.at("converged").get<bool>();
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: {}", (dir / "index.json").string(), e.what()));
  }
  c->centroids = io::read_npy(dir / "centroids.npy");
  for (size_t i = 0; i < c->demo_ids.size(); ++i) {
    const fs::path file = dir / fmt::format("labels_{}.npy", i);
    const Eigen::MatrixXd m = io::read_npy(file);
    if (m.cols() != 1) throw Error(fmt::format("{}: expected a vector of labels", file.string()));
    const Eigen::VectorXi labels = vocab::integer_array(m, file.string()).col(0);
    for (Eigen::Index f = 0; f < labels.size(); ++f)
      if (labels[f] < 0 || labels[f] >= c->centroids.rows())
        throw Error(fmt::format("{}: row {}: label {} outside 0..{}", file.string(), f, labels[f], c->centroids.rows() - 1));
    c->labels.push_back(labels);
  }
  return c;
}

void register_force_clustering_types(Registry& r) {
  r.value_type<ForceClustering>("Cluster labels of every force frame and the cluster centroids.",
                                Codec{1, 1, "", write_force_clustering, read_force_clustering});
}

}  // namespace

PIPE_VOCAB_TYPES(register_force_clustering_types)

}  // namespace v0
}  // namespace pipeline
