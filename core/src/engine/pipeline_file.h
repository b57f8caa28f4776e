// Graph files: YAML pipelines as the user wrote them, with `extends:` inheritance and
// command-line overrides applied, every node keeping its file:line:column.
//
//   pipeline: mirroring
//   seed: 7
//   extends: base.yaml            # optional; this file's stages override the parent's
//   stages:
//     demos:  {use: glove.simulate, with: {count: 10}}
//     forces: {use: glove.project_forces, in: {demos: demos.demonstrations}}
//     mesh:   {use: fem.mesh, limits: {time: 10m, memory: 8G}}   # optional budget (limits.h)
//     run:    {use: baxter.execute, matrix: {bottle: {"1": b/1, "2": b/2}}}  # run_1, run_2 (matrix.h)
//
// Overriding a stage merges `with`, `in` and `limits` key by key; a new `use` replaces the stage type and
// drops the parent's `with` (its parameters belonged to the old type), a new `matrix:` replaces
// the parent's axes (`matrix: ~` drops them); `name: ~` removes a stage, with all its elements.
#pragma once

#include "diagnostics.h"
#include "stage_limits.h"
#include "params.h"

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

struct InputRef {
  std::string stage;
  std::string port;
  Mark mark;
};

// One value of a matrix axis: the label it adds to the element's id, and the parameter value
// (or input reference) as written.
struct MatrixValue {
  std::string label;
  YAML::Node value;
  Mark mark;
  std::filesystem::path base_dir;  // of the file that wrote it: relative path values resolve here
};

// `axis: {label: value, ...}` or `axis: [value, ...]` under a stage's `matrix:`.
struct MatrixAxis {
  std::string name;  // a parameter or an input of the stage type
  Mark mark;
  std::vector<MatrixValue> values;
};

struct StageDecl {
  std::string id;
  Mark mark;
  std::string use;
  Mark use_mark;
  std::map<std::string, ParamInput> with;
  std::map<std::string, std::vector<InputRef>> in;
  std::map<std::string, Mark> in_marks;
  // `port: ~` under `in:` and `name: ~` under `with:`: drop what a parent graph set.
  std::map<std::string, Mark> dropped_inputs, dropped_params;
  StageLimits limits;
  Mark limits_mark;  // where `limits:` was written; line 0 if it was not
  // Axes in the order written: the stage stands for one node per combination (matrix.h).
  std::vector<MatrixAxis> matrix;
  Mark matrix_mark;
  bool dropped_matrix = false;  // `matrix: ~` in an extending file
  std::string ids;              // `ids:`, the elements' id pattern such as "run{bottle}"; "" for the default
  Mark ids_mark;
  // `--set element.param=value` for one element of this matrix stage, by element id.
  std::map<std::string, std::map<std::string, ParamInput>> element_with;
  // Set by a matrix over `seed:`: the element is seeded as in a graph with this seed.
  std::optional<uint64_t> seed;
};

struct PipelineDecl {
  std::string name;
  uint64_t seed = 0;
  std::vector<std::string> files;  // the file and every file it extends
  std::vector<StageDecl> stages;   // in order of first declaration
  StageDecl* find(const std::string& id);
};

// Reads a graph file and everything it extends. Errors go to `diagnostics`.
PipelineDecl load_pipeline(const std::filesystem::path& file, Diagnostics& diagnostics);
// The same from text; `origin` names it in messages, `base_dir` resolves relative paths.
PipelineDecl parse_pipeline(const std::string& text, const std::string& origin, const std::filesystem::path& base_dir,
                            Diagnostics& diagnostics);
// Appends the references `value` writes ('stage.port' or a list of them) to `refs`.
void parse_input_refs(const YAML::Node& value, const std::string& file, std::vector<InputRef>& refs, Diagnostics& diagnostics);
// Applies "stage.param=value" overrides (--set).
void apply_overrides(PipelineDecl& pipeline, const std::vector<std::string>& assignments, Diagnostics& diagnostics);

}  // namespace v0
}  // namespace pipeline
