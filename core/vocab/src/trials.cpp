#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/json_integers.h>
#include <pipe/vocab/trials.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace pipeline {
inline namespace v0 {

TrialRecords::~TrialRecords() = default;

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

void write_trials(const Value& value, const fs::path& path) {
  const auto& t = dynamic_cast<const TrialRecords&>(value);
  json trials = json::array();
  for (const auto& r : t.trials)
    trials.push_back({{"bottle", r.bottle}, {"method", r.method}, {"index", r.index}, {"seed", r.seed},
                      {"actions", r.actions}, {"opened", r.opened}, {"opens_nominally", r.opens_nominally},
                      {"events", r.events}, {"duration", r.duration}});
  io::write_json(path, {{"trials", trials}});
}

ValuePtr read_trials(const fs::path& path, int) {
  try {
    json j = io::read_json(path);
    auto t = std::make_shared<TrialRecords>();
    for (const auto& rj : j.at("trials")) {
      TrialRecord r;
      r.bottle = rj.at("bottle").get<std::string>();
      r.method = rj.at("method").get<std::string>();
      r.index = io::json_integer<int>(rj.at("index"));
      r.seed = io::json_integer<uint64_t>(rj.at("seed"));
      r.actions = rj.at("actions").get<std::vector<std::string>>();
      r.opened = rj.at("opened").get<bool>();
      r.opens_nominally = rj.at("opens_nominally").get<bool>();
      r.events = rj.at("events").get<std::vector<std::string>>();
      r.duration = rj.at("duration").get<double>();
      t->trials.push_back(std::move(r));
    }
    return ValuePtr(std::move(t));
  } catch (const json::exception& e) {
    throw Error(fmt::format("{}: {}", path.string(), e.what()));
  }
}

void register_trial_types(Registry& r) {
  r.value_type<TrialRecords>("Executed robot trials: bottle, method, actions, outcome and physical events",
                             Codec{1, 1, "json", write_trials, read_trials});
}

}  // namespace

PIPE_VOCAB_TYPES(register_trial_types)

}  // namespace v0
}  // namespace pipeline
