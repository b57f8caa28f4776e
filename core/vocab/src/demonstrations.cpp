#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/vocab/demonstrations.h>

#include <fmt/format.h>

namespace pipeline {
inline namespace v0 {

Demonstrations::~Demonstrations() = default;

namespace {

void write_demos(const Value& v, const std::filesystem::path& dir) {
  const auto& d = dynamic_cast<const Demonstrations&>(v);
  std::filesystem::create_directories(dir);
  nlohmann::json list = nlohmann::json::array();
  for (size_t i = 0; i < d.demos.size(); ++i) {
    const Demonstration& x = d.demos[i];
    nlohmann::json segments = nlohmann::json::array();
    for (const ActionSegment& s : x.segments) segments.push_back({s.action, s.t_begin, s.t_end});
    list.push_back({{"id", x.id},
                    {"bottle", x.bottle},
                    {"strategy", x.strategy},
                    {"segments", segments},
                    {"glove", vocab_io::write_glove_recording(dir, fmt::format("{:04d}_glove", i), x.glove)},
                    {"mocap", vocab_io::write_mocap_recording(dir, fmt::format("{:04d}_mocap", i), x.mocap)}});
  }
  io::write_json(dir / "index.json", {{"type", "Demonstrations"}, {"demos", list}});
}

ValuePtr read_demos(const std::filesystem::path& dir, int) {
  const nlohmann::json j = io::read_json(dir / "index.json");
  if (j.value("type", "") != "Demonstrations") throw Error(fmt::format("{}: not a Demonstrations directory", dir.string()));
  auto out = std::make_shared<Demonstrations>();
  for (const auto& e : j.at("demos")) {
    Demonstration d;
    d.id = e.at("id").get<std::string>();
    d.bottle = e.value("bottle", "");
    d.strategy = e.value("strategy", "");
    for (const auto& s : e.value("segments", nlohmann::json::array()))
      d.segments.push_back({s.at(0).get<std::string>(), s.at(1).get<double>(), s.at(2).get<double>()});
    d.glove = vocab_io::read_glove_recording(dir, e.at("glove"));
    d.mocap = vocab_io::read_mocap_recording(dir, e.at("mocap"));
    out->demos.push_back(std::move(d));
  }
  return out;
}

void register_demonstration_types(Registry& r) {
  r.value_type<Demonstrations>("Glove and mocap recordings of the same trials on one clock, with ground-truth segments.",
                               Codec{1, 1, "", write_demos, read_demos});
}

}  // namespace

PIPE_VOCAB_TYPES(register_demonstration_types)

}  // namespace v0
}  // namespace pipeline
