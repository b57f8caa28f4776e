// `pipe`: run, validate, inspect and test dataflow graphs of plugin stages.
#include "session.h"

#include "engine/data_root.h"
#include "engine/diagnostics.h"

#include <pipe/plugin.h>

#include <spdlog/spdlog.h>
#include <yaml-cpp/exceptions.h>

#include <cstdio>
#include <new>

namespace {

// An argument as a POSIX shell reads it back: plain words as they are, others single-quoted.
std::string shell_quote(const std::string& arg) {
  const bool plain = !arg.empty() && arg.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                                           "0123456789_-+=.,/:@%") == std::string::npos;
  if (plain) return arg;
  std::string out = "'";
  for (char c : arg) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// The one place where an exception that a verb did not handle becomes a message and an exit
// code: 2 for what the user configured (graph files, YAML, options), 1 for anything at run time.
// The engine's and the SDK's errors name the file (and line) at fault; they are printed as they are.
int report_exception(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const pipeline::ConfigError& e) {
    std::fputs(e.diagnostics().str().c_str(), stderr);
    return pipeline::kExitConfig;
  } catch (const YAML::Exception& e) {
    std::fprintf(stderr, "pipe: error: YAML at line %d, column %d: %s\n", e.mark.line + 1, e.mark.column + 1, e.msg.c_str());
    return pipeline::kExitConfig;
  } catch (const std::bad_alloc&) {
    std::fputs("pipe: error: out of memory\n", stderr);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pipe: error: %s\n", e.what());
  } catch (...) {
    std::fputs("pipe: error: an exception that is not a std::exception\n", stderr);
  }
  return pipeline::kExitFailure;
}

}  // namespace

int main(int argc, char** argv) {
  pipeline::Session session;
  for (int i = 0; i < argc; ++i) session.command_line += (i ? " " : "") + shell_quote(argv[i]);
  int exit_code = pipeline::kExitOk;
  CLI::App app{"pipe: plugin dataflow pipelines from human demonstrations to robot manipulation"};
  app.set_version_flag("--version", std::string("pipe " PIPE_VERSION " (") + PIPE_SDK_BUILD_ID + ")");
  app.add_option("--plugin-path", session.plugin_dirs, "Directory to load plugins from, before PIPE_PLUGIN_PATH and the built-in ones")
      ->type_name("DIR");
  app.add_option_function<std::string>(
         "--data", [](const std::string& dir) { pipeline::set_data_root(dir); },
         "Folder of the recordings that $data/... paths name (default: PIPE_DATA, else ../shared/data)")
      ->type_name("DIR");
  app.add_flag("-v,--verbose", session.verbose, "More log output (repeat for debug)");
  app.add_flag("-q,--quiet", session.quiet, "Only warnings and errors");
  app.require_subcommand(1);
  app.fallthrough();

  pipeline::add_run_commands(app, session, exit_code);
  pipeline::add_inspect_commands(app, session, exit_code);
  pipeline::add_graph_command(app, session, exit_code);
  pipeline::add_exec_command(app, session, exit_code);
  pipeline::add_cache_command(app, session, exit_code);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : pipeline::kExitConfig;
  } catch (...) {
    return report_exception(std::current_exception());
  }
  return exit_code;
}
