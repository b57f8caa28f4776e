#include "chromium.h"

#include <pipe/process.h>

#include <chrono>
#include <sstream>

namespace fs = std::filesystem;

namespace pipe_test {

bool chromium_installed() { return !pipeline::find_program("chromium").empty(); }

CommandResult chromium(const fs::path& scratch, const std::vector<std::string>& arguments) {
  static int launches = 0;
  const fs::path home = scratch / "home", profile = scratch / ("profile-" + std::to_string(launches++));
  fs::create_directories(home);
  std::vector<std::string> argv = {"env",
                                   "HOME=" + home.string(),
                                   "XDG_CONFIG_HOME=" + (home / ".config").string(),
                                   "XDG_CACHE_HOME=" + (home / ".cache").string(),
                                   "XDG_DATA_HOME=" + (home / ".local").string(),
                                   "chromium",
                                   "--headless",
                                   "--no-sandbox",
                                   // WebGL (the replay pages) in software, chosen rather than fallen back to: with
                                   // --disable-gpu Chromium reports the fallback and every read-back of the canvas
                                   // on the page's console.
                                   "--use-angle=swiftshader",
                                   "--enable-unsafe-swiftshader",
                                   "--user-data-dir=" + profile.string(),
                                   "--no-first-run",
                                   "--no-default-browser-check",
                                   "--disable-extensions",
                                   "--disable-sync",
                                   "--disable-background-networking",
                                   "--disable-component-update",
                                   "--host-resolver-rules=MAP * ~NOTFOUND",
                                   "--enable-logging=stderr",
                                   "--v=0"};
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  const pipeline::ProcessResult r = pipeline::run_process(argv, scratch, std::chrono::seconds(60));
  return {r.signal ? 128 + r.signal : r.exit_code, r.output};
}

std::vector<std::string> console_lines(const std::string& output) {
  std::vector<std::string> lines;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);)
    if (line.find(":CONSOLE") != std::string::npos) lines.push_back(line);
  return lines;
}

std::pair<uint32_t, uint32_t> png_size(const std::string& bytes) {
  if (bytes.size() < 24 || bytes.substr(0, 8) != "\x89PNG\r\n\x1a\n") return {0, 0};
  auto be32 = [&](size_t at) {
    return uint32_t(uint8_t(bytes[at])) << 24 | uint32_t(uint8_t(bytes[at + 1])) << 16 | uint32_t(uint8_t(bytes[at + 2])) << 8 |
           uint32_t(uint8_t(bytes[at + 3]));
  };
  return {be32(16), be32(20)};
}

}  // namespace pipe_test
