#include "integer_arrays.h"

#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/types.h>
#include <pipe/vocab/windows.h>

#include <fmt/format.h>

namespace pipeline {
inline namespace v0 {

int human_action_index(const std::string& name) {
  for (size_t i = 0; i < kHumanActions.size(); ++i)
    if (name == kHumanActions[i]) return static_cast<int>(i);
  return -1;
}

HumanWindows::~HumanWindows() = default;

namespace {

template <class V>
std::vector<double> to_doubles(const V& v) {
  std::vector<double> out(static_cast<size_t>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) out[static_cast<size_t>(i)] = static_cast<double>(v(i));
  return out;
}

// pre.npy and post.npy (pairs x 159) and labels.csv, one row per pair.
void write_windows(const Value& v, const std::filesystem::path& dir) {
  const auto& w = dynamic_cast<const HumanWindows&>(v);
  std::filesystem::create_directories(dir);
  io::write_npy(dir / "pre.npy", w.pre);
  io::write_npy(dir / "post.npy", w.post);
  Table t;
  std::vector<std::string> action, next;
  for (Eigen::Index i = 0; i < w.pairs(); ++i) {
    action.push_back(kHumanActions.at(static_cast<size_t>(w.action(i))));
    next.push_back(kHumanActions.at(static_cast<size_t>(w.next_action(i))));
  }
  t.add("action", action).add("next_action", next).add("action_index", to_doubles(w.action))
      .add("next_action_index", to_doubles(w.next_action)).add("pre_time", to_doubles(w.pre_time))
      .add("post_time", to_doubles(w.post_time)).add("pre_frame", to_doubles(w.pre_frame))
      .add("post_frame", to_doubles(w.post_frame)).add("source", w.source);
  if (!w.demonstration.empty()) t.add("demonstration", w.demonstration);
  io::write_csv(dir / "labels.csv", t);
}

ValuePtr read_windows(const std::filesystem::path& dir, int) {
  auto w = std::make_shared<HumanWindows>();
  w->pre = io::read_npy(dir / "pre.npy");
  w->post = io::read_npy(dir / "post.npy");
  const Table t = io::read_csv(dir / "labels.csv");
  const auto n = static_cast<Eigen::Index>(t.rows());
  if (w->pre.rows() != n || w->post.rows() != n)
    throw Error(fmt::format("{}: pre.npy, post.npy and labels.csv differ in length", dir.string()));
  auto ints = [&](const char* name) {
    const auto& col = t.numbers(name);
    const Eigen::VectorXi v = vocab::integer_array(Eigen::Map<const Eigen::VectorXd>(col.data(), n),
                                                   fmt::format("{}, column '{}'", (dir / "labels.csv").string(), name)).col(0);
    return v;
  };
  auto doubles = [&](const char* name) {
    const auto& col = t.numbers(name);
    return Eigen::Map<const Eigen::VectorXd>(col.data(), n).eval();
  };
  w->action = ints("action_index");
  w->next_action = ints("next_action_index");
  w->pre_frame = ints("pre_frame");
  w->post_frame = ints("post_frame");
  w->pre_time = doubles("pre_time");
  w->post_time = doubles("post_time");
  w->source = t.strings("source");
  if (t.has("demonstration")) w->demonstration = t.strings("demonstration");
  return w;
}

void register_window_types(Registry& r) {
  r.value_type<HumanWindows>(
      "Labelled pre/post-condition glove windows: 159 features each, current and next action (13-entry index).",
      Codec{1, 1, "", write_windows, read_windows});
}

}  // namespace

PIPE_VOCAB_TYPES(register_window_types)

}  // namespace v0
}  // namespace pipeline
