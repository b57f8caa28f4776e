// Small stages the engine tests run in-process, registered as built-ins.
#pragma once

#include "engine/graph.h"
#include "engine/host_registry.h"
#include "engine/runner.h"

#include <pipe/sdk.h>

#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <string>

namespace pipe_test {

// How many times test.count ran, to tell cache hits from reruns.
extern std::atomic<int> count_runs;

// A registry with the core types and the test stages (test.*).
std::unique_ptr<pipeline::HostRegistry> make_test_registry();

// Parses and validates a graph from text; throws pipeline::ConfigError.
pipeline::Graph graph_from_text(const pipeline::HostRegistry& registry, const std::string& yaml,
                                const std::vector<std::string>& overrides = {});

// The errors building this graph reports, one string each; none when it builds.
std::vector<std::string> errors_of(const std::string& yaml, const std::vector<std::string>& overrides = {});

// Success when one of `errors` contains `text`; otherwise a failure that lists them all.
::testing::AssertionResult has_error(const std::vector<std::string>& errors, const std::string& text);

// Runs quietly with the cache in `dir`/cache and the run directory in `dir`/run-<n>.
pipeline::RunReport run_quietly(const pipeline::Graph& graph, const pipeline::HostRegistry& registry,
                                const std::filesystem::path& dir, pipeline::RunOptions options = {});

}  // namespace pipe_test
