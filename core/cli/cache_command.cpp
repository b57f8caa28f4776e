// `pipe cache ls|gc|clear`.
#include "session.h"

#include "engine/cache.h"

#include <cstdio>

namespace pipeline {
inline namespace v0 {

void add_cache_command(CLI::App& app, Session&, int& exit_code) {
  auto dir = std::make_shared<std::string>(".pipe/cache");
  CLI::App* cache = app.add_subcommand("cache", "Inspect or clean the stage cache");
  cache->add_option("--cache-dir", *dir, "Cache directory")->capture_default_str();
  cache->require_subcommand(1);
  cache->add_subcommand("ls", "List cache entries")->callback([dir] {
    Cache c(*dir);
    uintmax_t total = 0;
    for (const auto& e : c.list()) {
      std::printf("%s  %-28s %10ju bytes  %s\n", e.key.c_str(), e.stage_type.c_str(), e.bytes, e.created.c_str());
      total += e.bytes;
    }
    std::printf("%zu entries, %ju bytes in %s\n", c.list().size(), total, dir->c_str());
  });
  cache->add_subcommand("gc", "Remove entries that no pipeline's latest run uses")->callback([dir] {
    std::printf("removed %zu entries\n", Cache(*dir).gc());
  });
  cache->add_subcommand("clear", "Remove the whole cache")->callback([dir] {
    std::printf("removed %zu entries\n", Cache(*dir).clear());
  });
  (void)exit_code;
}

}  // namespace v0
}  // namespace pipeline
