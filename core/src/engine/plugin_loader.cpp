#include "plugin_loader.h"

#include <pipe/plugin.h>

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <dlfcn.h>
#include <set>
#include <sstream>
#include <unistd.h>

namespace pipeline {
inline namespace v0 {

namespace fs = std::filesystem;

static fs::path executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

std::vector<fs::path> plugin_search_path(const std::vector<fs::path>& extra_dirs) {
  std::vector<fs::path> dirs = extra_dirs;
  if (const char* env = std::getenv("PIPE_PLUGIN_PATH")) {
    std::stringstream list(env);
    for (std::string dir; std::getline(list, dir, ':');)
      if (!dir.empty()) dirs.emplace_back(dir);
  }
  // The build tree and the install tree share one layout: bin/pipe and lib/pipe/plugins/.
  dirs.push_back((executable_dir() / ".." / PIPE_PLUGIN_SUBDIR).lexically_normal());
  return dirs;
}

bool load_plugin_file(HostRegistry& registry, const fs::path& file, PluginSet& set) {
  const std::string path = file.string();
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    set.errors.push_back(fmt::format("{}: cannot load plugin: {}", path, ::dlerror()));
    return false;
  }
  ::dlerror();
  void* symbol = ::dlsym(handle, PIPE_PLUGIN_ENTRY_SYMBOL);
  if (!symbol) {
    const char* why = ::dlerror();
    set.errors.push_back(fmt::format("{}: not a pipe plugin, no '{}' symbol: {}", path, PIPE_PLUGIN_ENTRY_SYMBOL, why ? why : "?"));
    return false;
  }
  using Entry = const pipe_plugin_descriptor* (*)();
  const pipe_plugin_descriptor* d = reinterpret_cast<Entry>(symbol)();
  if (!d) {
    set.errors.push_back(fmt::format("{}: '{}' returned no descriptor", path, PIPE_PLUGIN_ENTRY_SYMBOL));
    return false;
  }
  if (d->abi_version != PIPE_ABI_VERSION) {
    set.errors.push_back(fmt::format("{}: plugin ABI version {}, but this pipe has ABI version {}; rebuild the plugin", path,
                                     d->abi_version, PIPE_ABI_VERSION));
    return false;
  }
  if (d->descriptor_size != sizeof(pipe_plugin_descriptor) || d->descriptor_align != alignof(pipe_plugin_descriptor)) {
    set.errors.push_back(fmt::format("{}: plugin descriptor is {} bytes aligned to {}, this pipe's is {} aligned to {}", path,
                                     d->descriptor_size, d->descriptor_align, sizeof(pipe_plugin_descriptor),
                                     alignof(pipe_plugin_descriptor)));
    return false;
  }
  if (std::strcmp(d->sdk_build_id, PIPE_SDK_BUILD_ID) != 0) {
    set.errors.push_back(fmt::format("{}: plugin built with SDK '{}', but this pipe is '{}'; rebuild the plugin", path,
                                     d->sdk_build_id, PIPE_SDK_BUILD_ID));
    return false;
  }
  for (const auto& p : set.loaded)
    if (p.name == d->name) {
      set.errors.push_back(fmt::format("plugin '{}' is in both {} and {}; the second is ignored", d->name, p.file, path));
      return false;
    }
  const auto before = registry.stage_names();
  const size_t errors_before = registry.errors().size();
  registry.begin_plugin(d->name, d->version, path);
  try {
    d->register_all(registry);
  } catch (const std::exception& e) {
    registry.add_error(fmt::format("{}: registration failed: {}", path, e.what()));
  }
  registry.end_plugin();
  for (size_t i = errors_before; i < registry.errors().size(); ++i) set.errors.push_back(registry.errors()[i]);
  PluginInfo info{d->name, d->version, path, {}};
  for (const auto& [name, type] : registry.stages())
    if (type.file == path) info.stages.push_back(name);
  set.loaded.push_back(std::move(info));
  return true;
}

PluginSet load_plugins(HostRegistry& registry, const std::vector<fs::path>& dirs) {
  PluginSet set;
  std::set<fs::path> seen;
  for (const auto& dir : dirs) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.is_regular_file() && e.path().extension() == ".so") files.push_back(fs::canonical(e.path()));
    std::sort(files.begin(), files.end());
    for (const auto& f : files)
      if (seen.insert(f).second) load_plugin_file(registry, f, set);
  }
  return set;
}

}  // namespace v0
}  // namespace pipeline
