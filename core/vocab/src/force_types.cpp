#include <pipe/vocab/force_types.h>

#include "integer_arrays.h"

#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/json_integers.h>

#include <fmt/format.h>

#include <filesystem>

namespace pipeline {
inline namespace v0 {

ForceTypes::~ForceTypes() = default;

namespace {

namespace fs = std::filesystem;

void write_force_types(const Value& value, const fs::path& dir) {
  const auto& t = dynamic_cast<const ForceTypes&>(value);
  fs::create_directories(dir);
  io::write_npy(dir / "centroids.npy", t.centroids);
  io::write_npy(dir / "segment_means.npy", t.segment_means);
  for (size_t i = 0; i < t.labels.size(); ++i)
    io::write_npy_vector(dir / fmt::format("labels_{}.npy", i), t.labels[i].cast<double>());
  nlohmann::json segments = nlohmann::json::array();
  for (const ForceSegment& s : t.segments)
    segments.push_back({{"demo", s.demo},
                        {"first_frame", s.first_frame},
                        {"last_frame", s.last_frame},
                        {"type", s.type},
                        {"t_begin", s.t_begin},
                        {"t_end", s.t_end}});
  io::write_json(dir / "index.json", {{"method", t.method},
                                      {"demo_ids", t.demo_ids},
                                      {"no_force_type", t.no_force_type},
                                      {"type_frames", t.type_frames},
                                      {"inertia", t.inertia},
                                      {"segments", segments}});
}

ValuePtr read_force_types(const fs::path& dir, int) {
  const fs::path index_file = dir / "index.json";
  const nlohmann::json index = io::read_json(index_file);
  auto t = std::make_shared<ForceTypes>();
  try {
    t->method = index.at("method").get<std::string>();
    t->demo_ids = index.at("demo_ids").get<std::vector<std::string>>();
    t->no_force_type = io::json_integer<int>(index.at("no_force_type"));
    t->type_frames = io::json_integers<int>(index.at("type_frames"));
    t->inertia = index.at("inertia").get<double>();
    for (const auto& s : index.at("segments"))
      t->segments.push_back({io::json_integer<int>(s.at("demo")), io::json_integer<int>(s.at("first_frame")), io::json_integer<int>(s.at("last_frame")),
                             io::json_integer<int>(s.at("type")), s.at("t_begin").get<double>(), s.at("t_end").get<double>()});
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: {}", index_file.string(), e.what()));
  }
  t->centroids = io::read_npy(dir / "centroids.npy");
  t->segment_means = io::read_npy(dir / "segment_means.npy");
  const int types = static_cast<int>(t->centroids.rows());
  for (size_t i = 0; i < t->demo_ids.size(); ++i) {
    const fs::path file = dir / fmt::format("labels_{}.npy", i);
    const Eigen::MatrixXd m = io::read_npy(file);
    if (m.cols() != 1) throw Error(fmt::format("{}: expected a vector of labels", file.string()));
    t->labels.push_back(vocab::integer_array(m, file.string()).col(0));
  }
  for (size_t i = 0; i < t->segments.size(); ++i) {
    const ForceSegment& s = t->segments[i];
    if (s.demo < 0 || s.demo >= static_cast<int>(t->demo_ids.size()) || s.type < 0 || s.type >= types ||
        s.first_frame < 0 || s.last_frame < s.first_frame || s.last_frame >= t->labels[s.demo].size())
      throw Error(fmt::format("{}: segment {} is out of range", index_file.string(), i));
  }
  if (t->segment_means.rows() != static_cast<Eigen::Index>(t->segments.size()))
    throw Error(fmt::format("{}: {} rows for {} segments", (dir / "segment_means.npy").string(), t->segment_means.rows(),
                            t->segments.size()));
  return t;
}

void register_force_types(Registry& r) {
  r.value_type<ForceTypes>("Force types (mirroring eq. 2-3): frame labels, segments, mean force per type.",
                           Codec{1, 1, "", write_force_types, read_force_types});
}

}  // namespace

PIPE_VOCAB_TYPES(register_force_types)

}  // namespace v0
}  // namespace pipeline
