#include "session.h"

#include <fmt/format.h>

#include <cstdio>

namespace pipeline {
inline namespace v0 {

void Session::load() {
  if (registry_) return;
  registry_ = std::make_unique<HostRegistry>();
  std::vector<std::filesystem::path> dirs(plugin_dirs.begin(), plugin_dirs.end());
  plugins_ = load_plugins(*registry_, plugin_search_path(dirs));
  for (const auto& e : registry_->errors())
    if (std::find(plugins_.errors.begin(), plugins_.errors.end(), e) == plugins_.errors.end()) plugins_.errors.push_back(e);
  for (const auto& e : plugins_.errors) std::fprintf(stderr, "pipe: error: %s\n", e.c_str());
}

HostRegistry& Session::registry() {
  load();
  return *registry_;
}

const PluginSet& Session::plugins() {
  load();
  return plugins_;
}

nlohmann::json Session::plugins_json() {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : plugins().loaded) out.push_back({{"name", p.name}, {"version", p.version}, {"file", p.file}});
  return out;
}

}  // namespace v0
}  // namespace pipeline
