#include "pipeline_file.h"

#include "identifier.h"
#include "matrix.h"

#include <pipe/io.h>
#include <pipe/yaml_bounds.h>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <set>

namespace pipeline {
inline namespace v0 {
namespace {

Mark mark_of(const YAML::Node& node, const std::string& file) {
  const YAML::Mark m = node.Mark();
  return Mark{file, m.line + 1, m.column + 1};
}

// Keys of a YAML map in order, reporting duplicates (yaml-cpp keeps both silently).
std::vector<std::pair<YAML::Node, YAML::Node>> entries(const YAML::Node& map, const std::string& file, const char* what,
                                                       Diagnostics& d) {
  std::vector<std::pair<YAML::Node, YAML::Node>> out;
  std::map<std::string, Mark> seen;
  for (const auto& kv : map) {
    const Mark here = mark_of(kv.first, file);
    if (!kv.first.IsScalar()) {
      d.error(here, fmt::format("a {} is a plain name, not {}", what, kv.first.IsNull() ? "empty" : "a list or map"));
      continue;
    }
    const std::string key = kv.first.Scalar();
    if (auto it = seen.find(key); it != seen.end()) {
      d.error(here, fmt::format("duplicate {} '{}' (first defined at {})", what, key, it->second.str()));
      continue;
    }
    seen.emplace(key, here);
    out.emplace_back(kv.first, kv.second);
  }
  return out;
}

// `limits: {time: 10m, memory: 8G}`, either key optional.
void parse_limits(const YAML::Node& value, const std::string& file, StageDecl& s, Diagnostics& d) {
  s.limits_mark = mark_of(value, file);
  if (!value.IsMap()) {
    d.error(s.limits_mark, "'limits' takes a map such as {time: 10m, memory: 8G}");
    return;
  }
  static const std::vector<std::string> keys = {"time", "memory"};
  for (const auto& [k, v] : entries(value, file, "limit", d)) {
    const std::string key = k.Scalar();
    const Mark vm = mark_of(v, file);
    std::string problem;
    if (key != "time" && key != "memory") {
      d.error(mark_of(k, file), fmt::format("unknown limit '{}'{}; a stage's limits are time and memory", key, did_you_mean(key, keys)));
      continue;
    }
    if (!v.IsScalar()) {
      d.error(vm, fmt::format("limit '{}' takes a value such as {}", key, key == "time" ? "10m" : "8G"));
      continue;
    }
    if (key == "time") {
      if (auto seconds = parse_time_limit(v.Scalar(), problem)) s.limits.seconds = seconds, s.limits.time_text = v.Scalar();
    } else if (auto bytes = parse_memory_limit(v.Scalar(), problem)) {
      s.limits.bytes = bytes, s.limits.memory_text = v.Scalar();
    }
    if (!problem.empty()) d.error(vm, fmt::format("stage '{}': {}", s.id, problem));
  }
}

// `matrix: {axis: {label: value, ...} | [value, ...], ...}`: which parameter or input an axis
// names is the stage type's business, checked when the graph is built (matrix.cpp).
void parse_matrix(const YAML::Node& value, const std::string& file, const std::filesystem::path& base_dir, StageDecl& s,
                  Diagnostics& d) {
  s.matrix_mark = mark_of(value, file);
  if (value.IsNull()) {
    s.dropped_matrix = true;
    return;
  }
  if (!value.IsMap() || value.size() == 0) {
    d.error(s.matrix_mark, "'matrix' takes a map of axis: values, such as {bottle: {\"1\": compatibility/1, \"2\": compatibility/2}}");
    return;
  }
  for (const auto& [k, v] : entries(value, file, "matrix axis", d)) {
    MatrixAxis axis{k.Scalar(), mark_of(k, file), {}};
    const Mark vm = mark_of(v, file);
    std::map<std::string, Mark> labels;
    auto add = [&](const std::string& label, const YAML::Node& item, const Mark& label_mark) {
      if (auto it = labels.find(label); it != labels.end())
        d.error(label_mark, fmt::format("matrix axis '{}' has the label '{}' twice (first at {})", axis.name, label, it->second.str()));
      else labels.emplace(label, label_mark), axis.values.push_back({label, item, mark_of(item, file), base_dir});
    };
    if (v.IsMap()) {
      for (const auto& [lk, lv] : entries(v, file, "label", d)) {
        const Mark lm = mark_of(lk, file);
        if (const std::string problem = identifier_part_problem(lk.Scalar()); !problem.empty())
          d.error(lm, fmt::format("label '{}' of matrix axis '{}' {} (it becomes part of the elements' stage ids)", lk.Scalar(),
                                  axis.name, problem));
        else if (lv.IsNull())
          d.error(lm, fmt::format("label '{}' of matrix axis '{}' has no value", lk.Scalar(), axis.name));
        else
          add(lk.Scalar(), lv, lm);
      }
    } else if (v.IsSequence()) {
      for (const auto& item : v) {
        const Mark im = mark_of(item, file);
        const std::string problem = item.IsScalar() ? identifier_part_problem(item.Scalar()) : "is a list or map";
        if (!problem.empty())
          d.error(im, fmt::format("value '{}' of matrix axis '{}' cannot be its own label: it {}; write the axis as a map of "
                                  "label: value, such as {{\"1\": compatibility/1}}",
                                  item.IsScalar() ? item.Scalar() : "...", axis.name, problem));
        else
          add(item.Scalar(), item, im);
      }
    } else {
      d.error(vm, fmt::format("matrix axis '{}' takes a list of values or a map of label: value", axis.name));
      continue;
    }
    if (v.size() == 0) d.error(vm, fmt::format("matrix axis '{}' is empty: the stage would stand for no stage at all", axis.name));
    s.matrix.push_back(std::move(axis));
  }
}

StageDecl parse_stage(const std::string& id, const Mark& id_mark, const YAML::Node& body, const std::string& file,
                      const std::filesystem::path& base_dir, Diagnostics& d) {
  StageDecl s;
  s.id = id;
  s.mark = id_mark;
  if (!body.IsMap()) {
    d.error(id_mark, fmt::format("stage '{}' must be a map with 'use:' and optional 'with:' and 'in:'", id));
    return s;
  }
  static const std::vector<std::string> keys = {"use", "with", "in", "limits", "matrix", "ids", "doc"};
  for (const auto& [k, v] : entries(body, file, "key", d)) {
    const std::string key = k.Scalar();
    const Mark km = mark_of(k, file);
    if (key == "use") {
      if (!v.IsScalar()) d.error(mark_of(v, file), "'use' takes a stage type name such as 'glove.simulate'");
      else s.use = v.Scalar(), s.use_mark = mark_of(v, file);
    } else if (key == "with") {
      if (v.IsNull()) continue;
      if (!v.IsMap()) {
        d.error(mark_of(v, file), "'with' takes a map of parameter values");
        continue;
      }
      for (const auto& [pk, pv] : entries(v, file, "parameter", d)) {
        if (pv.IsNull()) s.dropped_params[pk.Scalar()] = mark_of(pk, file);
        else s.with[pk.Scalar()] = ParamInput{pv, mark_of(pk, file), base_dir};
      }
    } else if (key == "in") {
      if (v.IsNull()) continue;
      if (!v.IsMap()) {
        d.error(mark_of(v, file), "'in' takes a map of input port: stage.port");
        continue;
      }
      for (const auto& [ik, iv] : entries(v, file, "input", d)) {
        if (iv.IsNull()) {
          s.dropped_inputs[ik.Scalar()] = mark_of(ik, file);
          continue;
        }
        std::vector<InputRef> refs;
        parse_input_refs(iv, file, refs, d);
        s.in[ik.Scalar()] = std::move(refs);
        s.in_marks[ik.Scalar()] = mark_of(ik, file);
      }
    } else if (key == "limits") {
      parse_limits(v, file, s, d);
    } else if (key == "matrix") {
      parse_matrix(v, file, base_dir, s, d);
    } else if (key == "ids") {
      if (!v.IsScalar() || v.Scalar().empty()) d.error(mark_of(v, file), "'ids' takes the elements' id pattern, such as \"run{bottle}\"");
      else s.ids = v.Scalar(), s.ids_mark = mark_of(v, file);
    } else if (key != "doc") {
      d.error(km, fmt::format("unknown key '{}' in stage '{}'{}; a stage has use, with, in, limits, matrix, ids, doc", key, id,
                              did_you_mean(key, keys)));
    }
  }
  if (s.use.empty() && !body["use"]) s.use_mark = id_mark;
  return s;
}

void merge_stage(StageDecl& base, StageDecl&& over) {
  if (!over.use.empty() && over.use != base.use) {
    base.use = over.use;
    base.use_mark = over.use_mark;
    base.with.clear();
  }
  base.mark = over.mark;
  for (const auto& [k, m] : over.dropped_params) base.with.erase(k);
  for (const auto& [k, m] : over.dropped_inputs) base.in.erase(k), base.in_marks.erase(k);
  for (auto& [k, v] : over.with) base.with[k] = std::move(v);
  for (auto& [k, v] : over.in) base.in[k] = std::move(v);
  for (auto& [k, v] : over.in_marks) base.in_marks[k] = v;
  if (over.dropped_matrix) base.matrix.clear(), base.ids.clear();
  if (!over.matrix.empty()) base.matrix = std::move(over.matrix), base.matrix_mark = over.matrix_mark;
  if (!over.ids.empty()) base.ids = over.ids, base.ids_mark = over.ids_mark;
  if (over.limits_mark.line) base.limits_mark = over.limits_mark;
  if (over.limits.seconds) base.limits.seconds = over.limits.seconds, base.limits.time_text = over.limits.time_text;
  if (over.limits.bytes) base.limits.bytes = over.limits.bytes, base.limits.memory_text = over.limits.memory_text;
}

PipelineDecl parse_document(const YAML::Node& root, const std::string& file, const std::filesystem::path& base_dir,
                            std::vector<std::string> chain, Diagnostics& d);

// The matrix stage whose element `id` is, or "": an element is changed through its matrix stage.
// Only stages named in `among` count (a parent's; all when empty).
std::string matrix_of_element(const PipelineDecl& p, const std::string& id, const std::set<std::string>& among = {}) {
  for (const auto& s : p.stages) {
    if (!among.empty() && !among.count(s.id)) continue;
    const std::vector<std::string> ids = element_ids(s);
    if (std::find(ids.begin(), ids.end(), id) != ids.end()) return s.id;
  }
  return "";
}

// Parses and bounds-checks one document; `chain` already ends with `file`.
PipelineDecl parse_text(const std::string& text, const std::string& file, const std::filesystem::path& base_dir,
                        std::vector<std::string> chain, Diagnostics& d) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    d.error(Mark{file, e.mark.line + 1, e.mark.column + 1}, fmt::format("YAML syntax: {}", e.msg));
    return {};
  }
  YAML::Mark at;
  if (const std::string problem = io::yaml_bounds_problem(root, at); !problem.empty()) {
    d.error(Mark{file, at.line + 1, at.column + 1}, fmt::format("graph file refused: {}", problem));
    return {};
  }
  return parse_document(root, file, base_dir, std::move(chain), d);
}

PipelineDecl load_file(const std::filesystem::path& path, std::vector<std::string> chain, Diagnostics& d, const Mark& from) {
  const std::string file = path.lexically_normal().string();
  if (std::find(chain.begin(), chain.end(), file) != chain.end()) {
    d.error(from, fmt::format("'extends' loops back to {}", file));
    return {};
  }
  const Mark where = from.file.empty() ? Mark{file} : from;
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) {
    d.error(where, ec && ec != std::errc::no_such_file_or_directory
                       ? fmt::format("cannot open graph file {}: {}", file, ec.message())
                       : fmt::format("graph file {} does not exist", file));
    return {};
  }
  if (!std::filesystem::is_regular_file(status)) {
    d.error(where, fmt::format("graph file {} is not a file", file));
    return {};
  }
  std::string text;
  try {
    text = io::read_file(path);
  } catch (const std::exception& e) {
    d.error(where, fmt::format("cannot read graph file {}: {}", file, e.what()));
    return {};
  }
  const std::filesystem::path base_dir = std::filesystem::absolute(path, ec).parent_path();
  chain.push_back(file);
  return parse_text(text, file, base_dir, std::move(chain), d);
}

PipelineDecl parse_document(const YAML::Node& root, const std::string& file, const std::filesystem::path& base_dir,
                            std::vector<std::string> chain, Diagnostics& d) {
  PipelineDecl p;
  if (!root.IsMap()) {
    d.error(Mark{file, 1, 1}, "a graph file is a map with 'pipeline', 'seed' and 'stages'");
    return p;
  }
  if (const YAML::Node ext = root["extends"]) {
    if (!ext.IsScalar()) d.error(mark_of(ext, file), "'extends' takes the path of another graph file");
    else p = load_file(base_dir / ext.Scalar(), chain, d, mark_of(ext, file));
  }
  p.files.insert(p.files.begin(), file);
  std::set<std::string> inherited;  // the parent's stages, which this file changes by name
  for (const auto& s : p.stages) inherited.insert(s.id);
  static const std::vector<std::string> keys = {"pipeline", "seed", "extends", "stages", "description"};
  bool has_stages = false;
  for (const auto& [k, v] : entries(root, file, "key", d)) {
    const std::string key = k.Scalar();
    if (key == "pipeline") {
      if (!v.IsScalar()) d.error(mark_of(v, file), "'pipeline' takes a name");
      else if (const std::string problem = identifier_problem(v.Scalar()); !problem.empty())
        d.error(mark_of(v, file), fmt::format("pipeline name '{}' {} (it names the directory under runs/)", v.Scalar(), problem));
      else p.name = v.Scalar();
    } else if (key == "seed") {
      uint64_t seed;
      if (!v.IsScalar() || !YAML::convert<uint64_t>::decode(v, seed)) d.error(mark_of(v, file), "'seed' takes a non-negative integer");
      else p.seed = seed;
    } else if (key == "stages") {
      has_stages = true;
      if (v.IsNull()) continue;
      if (!v.IsMap()) {
        d.error(mark_of(v, file), "'stages' takes a map of stage id: {use: ..., with: ..., in: ...}");
        continue;
      }
      for (const auto& [sk, sv] : entries(v, file, "stage id", d)) {
        const std::string id = sk.Scalar();
        const Mark sm = mark_of(sk, file);
        if (const std::string problem = identifier_problem(id); !problem.empty()) {
          d.error(sm, fmt::format("stage id '{}' {} (it names the stage's output and artifact directories)", id, problem));
          continue;
        }
        auto existing = std::find_if(p.stages.begin(), p.stages.end(), [&](const StageDecl& s) { return s.id == id; });
        const std::string matrix = existing == p.stages.end() && !inherited.empty() ? matrix_of_element(p, id, inherited) : "";
        if (!matrix.empty()) {
          d.error(sm, fmt::format("stage '{}' is an element of matrix stage '{}' of a parent graph: change or remove '{}' (every "
                                  "element), or its matrix",
                                  id, matrix, matrix));
          continue;
        }
        if (sv.IsNull()) {
          if (existing != p.stages.end()) p.stages.erase(existing);
          else d.error(sm, fmt::format("stage '{}' is removed (~) but no parent graph defines it", id));
          continue;
        }
        StageDecl decl = parse_stage(id, sm, sv, file, base_dir, d);
        if (existing != p.stages.end()) merge_stage(*existing, std::move(decl));
        else {
          if (decl.use.empty()) d.error(sm, fmt::format("stage '{}' has no 'use:' naming its stage type", id));
          for (const auto& [k, m] : decl.dropped_inputs)
            d.error(m, fmt::format("input '{}' of stage '{}' is dropped (~) but no parent graph connects it", k, id));
          if (decl.dropped_matrix)
            d.error(decl.matrix_mark, fmt::format("the matrix of stage '{}' is dropped (~) but no parent graph gives it one", id));
          for (const auto& [k, m] : decl.dropped_params)
            d.error(m, fmt::format("parameter '{}' of stage '{}' is dropped (~) but no parent graph sets it", k, id));
          p.stages.push_back(std::move(decl));
        }
      }
    } else if (key != "extends" && key != "description") {
      d.error(mark_of(k, file), fmt::format("unknown top-level key '{}'{}", key, did_you_mean(key, keys)));
    }
  }
  if (!has_stages && !root["extends"]) d.error(Mark{file, 1, 1}, "graph file has no 'stages'");
  if (p.name.empty()) p.name = std::filesystem::path(file).stem().string();
  return p;
}

}  // namespace

void parse_input_refs(const YAML::Node& value, const std::string& file, std::vector<InputRef>& refs, Diagnostics& d) {
  auto one = [&](const YAML::Node& node) {
    const Mark m = mark_of(node, file);
    if (!node.IsScalar()) {
      d.error(m, "an input is written 'stage.port'");
      return;
    }
    const std::string text = node.Scalar();
    const auto dot = text.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == text.size()) {
      d.error(m, fmt::format("input '{}' is not of the form 'stage.port'", text));
      return;
    }
    refs.push_back({text.substr(0, dot), text.substr(dot + 1), m});
  };
  if (value.IsSequence())
    for (const auto& item : value) one(item);
  else
    one(value);
}

StageDecl* PipelineDecl::find(const std::string& id) {
  auto it = std::find_if(stages.begin(), stages.end(), [&](const StageDecl& s) { return s.id == id; });
  return it == stages.end() ? nullptr : &*it;
}

// A name taken from a file name (no 'pipeline:' anywhere) must be an identifier too.
static PipelineDecl checked_name(PipelineDecl p, const std::string& file, Diagnostics& d) {
  if (!p.files.empty() && !p.name.empty())
    if (const std::string problem = identifier_problem(p.name); !problem.empty())
      d.error(Mark{file, 1, 1}, fmt::format("the pipeline is named after its file, but '{}' {}; name it with 'pipeline:'", p.name, problem));
  return p;
}

PipelineDecl load_pipeline(const std::filesystem::path& file, Diagnostics& diagnostics) {
  return checked_name(load_file(file, {}, diagnostics, Mark{}), file.lexically_normal().string(), diagnostics);
}

PipelineDecl parse_pipeline(const std::string& text, const std::string& origin, const std::filesystem::path& base_dir,
                            Diagnostics& diagnostics) {
  return checked_name(parse_text(text, origin, base_dir, {origin}, diagnostics), origin, diagnostics);
}

void apply_overrides(PipelineDecl& pipeline, const std::vector<std::string>& assignments, Diagnostics& d) {
  for (const auto& a : assignments) {
    const Mark m{"--set " + a};
    const auto eq = a.find('=');
    const auto dot = a.find('.');
    if (eq == std::string::npos || dot == std::string::npos || dot > eq) {
      d.error(m, "expected stage.param=value");
      continue;
    }
    const std::string stage = a.substr(0, dot), param = a.substr(dot + 1, eq - dot - 1);
    StageDecl* s = pipeline.find(stage);
    if (!s) {
      std::vector<std::string> ids;
      for (const auto& st : pipeline.stages) ids.push_back(st.id);
      if (const std::string matrix = matrix_of_element(pipeline, stage); !matrix.empty())
        pipeline.find(matrix)->element_with[stage].insert_or_assign(
            param, ParamInput{parse_cli_value(a.substr(eq + 1)), m, std::filesystem::current_path()});
      else
        d.error(m, fmt::format("no stage '{}' in pipeline '{}'{}", stage, pipeline.name, did_you_mean(stage, ids)));
      continue;
    }
    s->with[param] = ParamInput{parse_cli_value(a.substr(eq + 1)), m, std::filesystem::current_path()};
  }
}

}  // namespace v0
}  // namespace pipeline
