#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/json_integers.h>
#include <pipe/vocab/object_state.h>

#include <fmt/format.h>

namespace pipeline {
inline namespace v0 {

ObjectStates::~ObjectStates() = default;

namespace {

nlohmann::json to_json(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
nlohmann::json to_json(const Eigen::VectorXi& v) { return std::vector<int>(v.data(), v.data() + v.size()); }
Eigen::VectorXd doubles(const nlohmann::json& j) {
  const auto v = j.get<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}
Eigen::VectorXi ints(const nlohmann::json& j) {
  const auto v = io::json_integers<int>(j);
  return Eigen::Map<const Eigen::VectorXi>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// Small per-segment series: one JSON file (per-frame series are larger but still modest).
void write_states(const Value& v, const std::filesystem::path& path) {
  const auto& s = dynamic_cast<const ObjectStates&>(v);
  nlohmann::json demos = nlohmann::json::array();
  for (const ObjectStateSeries& d : s.demos)
    demos.push_back({{"demo_id", d.demo_id},
                     {"time", to_json(d.time)},
                     {"distance", to_json(d.distance)},
                     {"angle", to_json(d.angle)},
                     {"first_frame", to_json(d.first_frame)},
                     {"last_frame", to_json(d.last_frame)},
                     {"force_type", to_json(d.force_type)}});
  io::write_json(path, {{"per_segment", s.per_segment},
                        {"normalised", s.normalised},
                        {"distance_range", {s.distance_min, s.distance_max}},
                        {"angle_range", {s.angle_min, s.angle_max}},
                        {"demos", demos}});
}

ValuePtr read_states(const std::filesystem::path& path, int) {
  const nlohmann::json j = io::read_json(path);
  auto s = std::make_shared<ObjectStates>();
  try {
    s->per_segment = j.at("per_segment").get<bool>();
    s->normalised = j.at("normalised").get<bool>();
    s->distance_min = j.at("distance_range").at(0).get<double>();
    s->distance_max = j.at("distance_range").at(1).get<double>();
    s->angle_min = j.at("angle_range").at(0).get<double>();
    s->angle_max = j.at("angle_range").at(1).get<double>();
    for (const auto& d : j.at("demos"))
      s->demos.push_back({d.at("demo_id").get<std::string>(), doubles(d.at("time")), doubles(d.at("distance")),
                          doubles(d.at("angle")), ints(d.at("first_frame")), ints(d.at("last_frame")),
                          ints(d.at("force_type"))});
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: not an ObjectStates file: {}", path.string(), e.what()));
  }
  return s;
}

void register_object_state_types(Registry& r) {
  r.value_type<ObjectStates>("Lid-bottle distance and unwrapped angle (mirroring eq. 4), per frame or per segment.",
                             Codec{1, 1, "json", write_states, read_states});
}

}  // namespace

PIPE_VOCAB_TYPES(register_object_state_types)

}  // namespace v0
}  // namespace pipeline
