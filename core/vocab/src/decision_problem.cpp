#include <pipe/vocab/decision_problem.h>

#include "integer_arrays.h"

#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/json_integers.h>

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

namespace pipeline {
inline namespace v0 {

DecisionProblem::~DecisionProblem() = default;
QTable::~QTable() = default;

bool DecisionProblem::is_goal(int state) const {
  return std::find(goal_states.begin(), goal_states.end(), state) != goal_states.end();
}

namespace {

namespace fs = std::filesystem;

void write_problem(const Value& value, const fs::path& dir) {
  const auto& p = dynamic_cast<const DecisionProblem&>(value);
  fs::create_directories(dir);
  io::write_npy(dir / "next_state.npy", p.next_state.cast<double>());
  io::write_npy(dir / "state_values.npy", p.state_values);
  io::write_npy(dir / "force_means.npy", p.force_means);
  nlohmann::json demos = nlohmann::json::array();
  for (const DemoWalk& d : p.demos)
    demos.push_back({{"demo_id", d.demo_id},
                     {"states", d.states},
                     {"force_types", d.force_types},
                     {"reaches_goal", d.reaches_goal}});
  io::write_json(dir / "index.json", {{"distance_bins", p.distance_bins},
                                      {"angle_bins", p.angle_bins},
                                      {"goal_states", p.goal_states},
                                      {"start_states", p.start_states},
                                      {"goal_reward", p.goal_reward},
                                      {"failure_reward", p.failure_reward},
                                      {"step_reward", p.step_reward},
                                      {"max_steps", p.max_steps},
                                      {"demos", demos}});
}

ValuePtr read_problem(const fs::path& dir, int) {
  const fs::path index_file = dir / "index.json";
  const nlohmann::json index = io::read_json(index_file);
  auto p = std::make_shared<DecisionProblem>();
  p->next_state = vocab::integer_array(io::read_npy(dir / "next_state.npy"), (dir / "next_state.npy").string());
  p->state_values = io::read_npy(dir / "state_values.npy");
  p->force_means = io::read_npy(dir / "force_means.npy");
  try {
    p->distance_bins = io::json_integer<int>(index.at("distance_bins"));
    p->angle_bins = io::json_integer<int>(index.at("angle_bins"));
    p->goal_states = io::json_integers<int>(index.at("goal_states"));
    p->start_states = io::json_integers<int>(index.at("start_states"));
    p->goal_reward = index.at("goal_reward").get<double>();
    p->failure_reward = index.at("failure_reward").get<double>();
    p->step_reward = index.at("step_reward").get<double>();
    p->max_steps = io::json_integer<int>(index.at("max_steps"));
    for (const auto& d : index.at("demos"))
      p->demos.push_back({d.at("demo_id").get<std::string>(), io::json_integers<int>(d.at("states")),
                          io::json_integers<int>(d.at("force_types")), d.at("reaches_goal").get<bool>()});
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: {}", index_file.string(), e.what()));
  }
  const int states = p->states(), actions = p->actions();
  if (states != p->distance_bins * p->angle_bins || p->state_values.rows() != states)
    throw Error(fmt::format("{}: {} states do not match {} x {} bins", dir.string(), states, p->distance_bins, p->angle_bins));
  for (int s = 0; s < states; ++s)
    for (int a = 0; a < actions; ++a)
      if (p->next_state(s, a) < -1 || p->next_state(s, a) >= states)
        throw Error(fmt::format("{}: row {}, column {}: next state {} out of range",
                                (dir / "next_state.npy").string(), s, a, p->next_state(s, a)));
  auto in_range = [&](int s) { return s >= 0 && s < states; };
  for (int s : p->goal_states)
    if (!in_range(s)) throw Error(fmt::format("{}: goal state {} out of range", index_file.string(), s));
  for (int s : p->start_states)
    if (!in_range(s)) throw Error(fmt::format("{}: start state {} out of range", index_file.string(), s));
  return p;
}

void write_q_table(const Value& value, const fs::path& dir) {
  const auto& q = dynamic_cast<const QTable&>(value);
  fs::create_directories(dir);
  io::write_npy(dir / "q.npy", q.q);
  io::write_json(dir / "index.json", {{"learner", q.learner},
                                      {"policy", q.policy},
                                      {"converged_episode", q.converged_episode},
                                      {"greedy_return", q.greedy_return}});
}

ValuePtr read_q_table(const fs::path& dir, int) {
  const fs::path index_file = dir / "index.json";
  const nlohmann::json index = io::read_json(index_file);
  auto q = std::make_shared<QTable>();
  q->q = io::read_npy(dir / "q.npy");
  try {
    q->learner = index.at("learner").get<std::string>();
    q->policy = io::json_integers<int>(index.at("policy"));
    q->converged_episode = io::json_integer<int>(index.at("converged_episode"));
    q->greedy_return = index.at("greedy_return").get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: {}", index_file.string(), e.what()));
  }
  if (static_cast<Eigen::Index>(q->policy.size()) != q->q.rows())
    throw Error(fmt::format("{}: policy has {} entries for {} states", index_file.string(), q->policy.size(), q->q.rows()));
  return q;
}

void register_decision_types(Registry& r) {
  r.value_type<DecisionProblem>("Quantized-state decision problem: force types as actions, observed transitions.",
                                Codec{1, 1, "", write_problem, read_problem});
  r.value_type<QTable>("Action values over a DecisionProblem with the greedy policy they induce.",
                       Codec{1, 1, "", write_q_table, read_q_table});
}

}  // namespace

PIPE_VOCAB_TYPES(register_decision_types)

}  // namespace v0
}  // namespace pipeline
