#include <pipe/vocab/hoi.h>

#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/json_integers.h>

#include <fmt/format.h>

#include <filesystem>

namespace pipeline {
inline namespace v0 {

std::string HoiUnit::symbol() const { return fmt::format("s{}_f{}_s{}", pre_state, force_type, post_state); }

HoiSequences::~HoiSequences() = default;

namespace {

namespace fs = std::filesystem;

// index.json holds each sequence as [[pre, type, post], ...] and, for readers that only want
// the corpus, the same units as terminal symbols.
void write_hoi(const Value& value, const fs::path& dir) {
  const auto& h = dynamic_cast<const HoiSequences&>(value);
  fs::create_directories(dir);
  nlohmann::json sequences = nlohmann::json::array(), symbols = nlohmann::json::array();
  for (const auto& sequence : h.sequences) {
    nlohmann::json units = nlohmann::json::array(), words = nlohmann::json::array();
    for (const HoiUnit& u : sequence) {
      units.push_back({u.pre_state, u.force_type, u.post_state});
      words.push_back(u.symbol());
    }
    sequences.push_back(units);
    symbols.push_back(words);
  }
  io::write_npy(dir / "force_means.npy", h.force_means);
  io::write_npy(dir / "state_values.npy", h.state_values);
  io::write_json(dir / "index.json", {{"demo_ids", h.demo_ids}, {"sequences", sequences}, {"symbols", symbols}});
}

ValuePtr read_hoi(const fs::path& dir, int) {
  const fs::path index_file = dir / "index.json";
  const nlohmann::json index = io::read_json(index_file);
  auto h = std::make_shared<HoiSequences>();
  h->force_means = io::read_npy(dir / "force_means.npy");
  const Eigen::MatrixXd states = io::read_npy(dir / "state_values.npy");
  if (states.rows() > 0 && states.cols() != 2)
    throw Error(fmt::format("{}: expected 2 columns (d, theta), found {}", (dir / "state_values.npy").string(), states.cols()));
  h->state_values = states;
  try {
    h->demo_ids = index.at("demo_ids").get<std::vector<std::string>>();
    const auto& sequences = index.at("sequences");
    if (sequences.size() != h->demo_ids.size())
      throw Error(fmt::format("{}: {} sequences for {} demonstrations", index_file.string(), sequences.size(), h->demo_ids.size()));
    for (size_t i = 0; i < sequences.size(); ++i) {
      std::vector<HoiUnit> units;
      for (const auto& u : sequences[i]) {
        HoiUnit unit{io::json_integer<int>(u.at(0)), io::json_integer<int>(u.at(1)), io::json_integer<int>(u.at(2))};
        if (unit.force_type < 0 || unit.force_type >= h->force_means.rows() || unit.pre_state < 0 ||
            unit.pre_state >= h->state_values.rows() || unit.post_state < 0 || unit.post_state >= h->state_values.rows())
          throw Error(fmt::format("{}: sequence {} unit {} is out of range", index_file.string(), i, units.size()));
        units.push_back(unit);
      }
      h->sequences.push_back(std::move(units));
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: {}", index_file.string(), e.what()));
  }
  return h;
}

void register_hoi_types(Registry& r) {
  r.value_type<HoiSequences>("Per demonstration, its hoi units (pre-state, force type, post-state) in order.",
                             Codec{1, 1, "", write_hoi, read_hoi});
}

}  // namespace

PIPE_VOCAB_TYPES(register_hoi_types)

}  // namespace v0
}  // namespace pipeline
