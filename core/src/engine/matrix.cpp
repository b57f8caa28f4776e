#include "matrix.h"

#include "identifier.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <optional>
#include <set>

namespace pipeline {
inline namespace v0 {
namespace {

// "1..5" for a run of consecutive integers written as such, else the labels listed.
std::string labels_text(const std::vector<std::string>& labels) {
  auto integer = [](const std::string& s) {
    return !s.empty() && s.size() < 10 && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }) &&
           (s == "0" || s[0] != '0');
  };
  bool run = labels.size() > 2 && std::all_of(labels.begin(), labels.end(), integer);
  for (size_t i = 1; run && i < labels.size(); ++i) run = std::stol(labels[i]) == std::stol(labels[i - 1]) + 1;
  return run ? fmt::format("{}..{}", labels.front(), labels.back()) : fmt::format("{}", fmt::join(labels, ", "));
}

// An `ids:` pattern: literal text and {axis} places, each axis exactly once.
struct IdPattern {
  std::vector<std::string> literals;  // one more than places
  std::vector<size_t> places;         // axis index of each {axis}

  std::string fill(const std::vector<std::string>& labels) const {
    std::string out = literals[0];
    for (size_t k = 0; k < places.size(); ++k) out += labels[places[k]] + literals[k + 1];
    return out;
  }
};

std::optional<IdPattern> parse_pattern(const StageDecl& s, Diagnostics& d) {
  IdPattern p;
  if (s.ids.empty()) {  // the default: td_1, td_top_down_1, ...
    p.literals.push_back(s.id + "_");
    for (size_t a = 0; a < s.matrix.size(); ++a) p.places.push_back(a), p.literals.push_back(a + 1 < s.matrix.size() ? "_" : "");
    return p;
  }
  std::vector<std::string> names;
  for (const auto& axis : s.matrix) names.push_back(axis.name);
  std::string literal;
  for (size_t i = 0; i < s.ids.size(); ++i) {
    if (s.ids[i] != '{') {
      literal += s.ids[i];
      continue;
    }
    const size_t close = s.ids.find('}', i);
    if (close == std::string::npos) {
      d.error(s.ids_mark, fmt::format("ids pattern '{}' of stage '{}' has a '{{' without its '}}'", s.ids, s.id));
      return std::nullopt;
    }
    const std::string name = s.ids.substr(i + 1, close - i - 1);
    const auto axis = std::find(names.begin(), names.end(), name);
    if (axis == names.end()) {
      d.error(s.ids_mark, fmt::format("ids pattern '{}' of stage '{}' names '{{{}}}', which is not one of its matrix axes{}", s.ids,
                                      s.id, name, did_you_mean(name, names)));
      return std::nullopt;
    }
    p.literals.push_back(literal), literal.clear();
    p.places.push_back(static_cast<size_t>(axis - names.begin()));
    i = close;
  }
  p.literals.push_back(literal);
  for (size_t a = 0; a < names.size(); ++a) {
    const auto n = std::count(p.places.begin(), p.places.end(), a);
    if (n != 1) {
      d.error(s.ids_mark, fmt::format("ids pattern '{}' of stage '{}' must name axis '{}' once as {{{}}}, not {} times: every "
                                      "combination needs an id of its own",
                                      s.ids, s.id, names[a], names[a], n));
      return std::nullopt;
    }
  }
  return p;
}

// Every combination of value indices, the first axis outermost (an odometer whose last digit
// turns fastest); none when an axis is empty.
std::vector<std::vector<size_t>> combinations(const std::vector<MatrixAxis>& axes) {
  std::vector<std::vector<size_t>> out;
  if (std::any_of(axes.begin(), axes.end(), [](const MatrixAxis& a) { return a.values.empty(); })) return out;
  std::vector<size_t> c(axes.size(), 0);
  for (bool more = true; more;) {
    out.push_back(c);
    more = false;
    for (size_t a = axes.size(); a-- > 0 && !more;) {
      if (++c[a] < axes[a].values.size()) more = true;
      else c[a] = 0;
    }
  }
  return out;
}

std::vector<std::string> labels_of(const std::vector<MatrixAxis>& axes, const std::vector<size_t>& combination) {
  std::vector<std::string> labels;
  for (size_t a = 0; a < axes.size(); ++a) labels.push_back(axes[a].values[combination[a]].label);
  return labels;
}

// Where an element came from: its matrix stage (an index into groups) and its combination.
struct Element {
  size_t group = 0;
  std::vector<size_t> combination;  // a value index per axis
};

}  // namespace

std::string MatrixGroup::str() const {
  std::vector<std::string> parts;
  for (size_t a = 0; a < axes.size(); ++a) parts.push_back(fmt::format("{}: {}", axes[a], labels_text(labels[a])));
  return fmt::format("{}[{}]", stage, fmt::join(parts, "; "));
}

std::vector<std::string> element_ids(const StageDecl& s) {
  Diagnostics ignored;  // reported when the graph is built
  const std::optional<IdPattern> pattern = s.matrix.empty() ? std::nullopt : parse_pattern(s, ignored);
  std::vector<std::string> ids;
  if (pattern)
    for (const auto& combination : combinations(s.matrix)) ids.push_back(pattern->fill(labels_of(s.matrix, combination)));
  return ids;
}

std::string stage_count_text(size_t n) { return fmt::format("{} stage{}", n, n == 1 ? "" : "s"); }

std::string elements_text(const std::vector<std::string>& ids) {
  const std::string count = stage_count_text(ids.size());
  if (ids.empty()) return count;
  return fmt::format("{}, {}", count, ids.size() > 3 ? fmt::format("{} .. {}", ids.front(), ids.back()) : fmt::format("{}", fmt::join(ids, ", ")));
}

std::string MatrixGroup::elements() const { return elements_text(ids); }

ExpandedPipeline expand_matrices(const PipelineDecl& pipeline, const SpecLookup& spec_of, Diagnostics& d) {
  ExpandedPipeline out;
  out.pipeline.name = pipeline.name;
  out.pipeline.seed = pipeline.seed;
  out.pipeline.files = pipeline.files;
  std::vector<StageDecl>& stages = out.pipeline.stages;
  std::vector<std::optional<Element>> element_of;  // parallel to `stages`
  std::map<std::string, size_t> group_of;          // matrix stage id -> index into out.groups

  for (const StageDecl& s : pipeline.stages) {
    if (s.matrix.empty()) {
      if (!s.ids.empty())
        d.error(s.ids_mark, fmt::format("'ids' names the elements of a matrix, but stage '{}' has no 'matrix:'", s.id));
      stages.push_back(s);
      element_of.emplace_back();
      continue;
    }
    const StageSpec* spec = spec_of(s.use);
    // Which axes set a parameter and which an input; an axis the type lacks still fans out, so
    // that references to the stage resolve and only the axis is reported.
    enum class Kind { Param, Input, Seed, Unknown };
    std::vector<Kind> kinds;
    std::vector<std::vector<std::vector<InputRef>>> refs(s.matrix.size());  // per axis, per value
    for (size_t a = 0; a < s.matrix.size(); ++a) {
      const MatrixAxis& axis = s.matrix[a];
      if (axis.name == "seed") {
        kinds.push_back(Kind::Seed);
        if (spec && spec->param("seed"))
          d.error(axis.mark, fmt::format("matrix axis 'seed' of stage '{}' sets the stage's seed, but stage type '{}' also has a "
                                         "parameter 'seed'; sweep the parameter under another stage",
                                         s.id, spec->name));
        for (const MatrixValue& v : axis.values) {
          uint64_t seed = 0;
          if (!v.value.IsScalar() || !YAML::convert<uint64_t>::decode(v.value, seed))
            d.error(v.mark, fmt::format("matrix axis 'seed' of stage '{}' takes non-negative integers, not '{}'", s.id,
                                        v.value.IsScalar() ? v.value.Scalar() : "a list or map"));
        }
      } else if (!spec) {
        kinds.push_back(Kind::Unknown);
      } else if (spec->param(axis.name)) {
        kinds.push_back(Kind::Param);
        if (s.with.count(axis.name))
          d.error(axis.mark, fmt::format("parameter '{}' of stage '{}' is set both under 'with:' and by its matrix; drop one (an "
                                         "extending file drops the inherited one with '{}: ~' under 'with:')",
                                         axis.name, s.id, axis.name));
      } else if (const PortSpec* in = spec->input(axis.name)) {
        kinds.push_back(Kind::Input);
        if (s.in.count(axis.name))
          d.error(axis.mark, fmt::format("input '{}' of stage '{}' is connected both under 'in:' and by its matrix; drop one",
                                         axis.name, s.id));
        for (const MatrixValue& v : axis.values) {
          refs[a].emplace_back();
          parse_input_refs(v.value, v.mark.file, refs[a].back(), d);
          if (refs[a].back().size() > 1 && !in->multiple)
            d.error(v.mark, fmt::format("input '{}' of '{}' takes one value, {} are given", axis.name, spec->name, refs[a].back().size()));
        }
      } else {
        kinds.push_back(Kind::Unknown);
        std::vector<std::string> names;
        for (const auto& p : spec->params) names.push_back(p.name);
        for (const auto& p : spec->inputs) names.push_back(p.name);
        d.error(axis.mark, fmt::format("matrix axis '{}' of stage '{}': stage type '{}' has no parameter or input '{}'{}", axis.name,
                                       s.id, spec->name, axis.name, did_you_mean(axis.name, names)));
      }
    }
    const std::optional<IdPattern> pattern = parse_pattern(s, d);
    MatrixGroup group{s.id, {}, {}, {}};
    for (const auto& axis : s.matrix) {
      group.axes.push_back(axis.name);
      group.labels.emplace_back();
      for (const auto& v : axis.values) group.labels.back().push_back(v.label);
    }
    const size_t group_index = out.groups.size();
    group_of[s.id] = group_index;
    for (const std::vector<size_t>& combination : pattern ? combinations(s.matrix) : std::vector<std::vector<size_t>>{}) {
      StageDecl e = s;
      e.id = pattern->fill(labels_of(s.matrix, combination));
      e.matrix.clear();
      e.ids.clear();
      e.element_with.clear();
      if (const std::string problem = identifier_problem(e.id); !problem.empty())
        d.error(s.ids.empty() ? s.mark : s.ids_mark,
                fmt::format("the id '{}' of an element of matrix stage '{}' {} (it names the stage's output and artifact directories)",
                            e.id, s.id, problem));
      for (size_t a = 0; a < s.matrix.size(); ++a) {
        const MatrixValue& v = s.matrix[a].values[combination[a]];
        if (kinds[a] == Kind::Param)
          e.with.erase(s.matrix[a].name), e.with.emplace(s.matrix[a].name, ParamInput{v.value, v.mark, v.base_dir});
        if (kinds[a] == Kind::Input) e.in[s.matrix[a].name] = refs[a][combination[a]], e.in_marks[s.matrix[a].name] = v.mark;
        uint64_t seed = 0;
        if (kinds[a] == Kind::Seed && YAML::convert<uint64_t>::decode(v.value, seed)) e.seed = seed;
      }
      // `--set` of this element alone, over the matrix's own value. Replaced, not assigned: the
      // copied YAML::Node is shared with the other elements, and assigning one writes through it.
      if (auto own = s.element_with.find(e.id); own != s.element_with.end())
        for (const auto& [name, value] : own->second) e.with.erase(name), e.with.emplace(name, value);
      group.ids.push_back(e.id);
      stages.push_back(std::move(e));
      element_of.push_back(Element{group_index, combination});
    }
    out.groups.push_back(std::move(group));
  }

  // Every id names one stage; a matrix stage's own id stays free for the references to it.
  std::map<std::string, size_t> first;
  for (size_t i = 0; i < stages.size(); ++i) {
    auto what = [&](size_t k) {
      return element_of[k] ? fmt::format("an element of matrix stage '{}'", out.groups[element_of[k]->group].stage)
                           : fmt::format("stage '{}'", stages[k].id);
    };
    if (auto matrix = group_of.find(stages[i].id); matrix != group_of.end())
      d.error(stages[i].mark, fmt::format("the id '{}' of {} is also the name of a matrix stage", stages[i].id, what(i)));
    else if (auto [it, fresh] = first.emplace(stages[i].id, i); !fresh)
      d.error(stages[i].mark, fmt::format("the id '{}' of {} is taken by {} (at {})", stages[i].id, what(i), what(it->second),
                                          stages[it->second].mark.str()));
  }

  // References to a matrix stage: every element in a list input, the matching one in a one-value input.
  for (size_t i = 0; i < stages.size(); ++i) {
    StageDecl& s = stages[i];
    const StageSpec* spec = spec_of(s.use);
    const std::string consumer =
        element_of[i] ? fmt::format("matrix stage '{}'", out.groups[element_of[i]->group].stage) : fmt::format("stage '{}'", s.id);
    for (auto& [port, refs] : s.in) {
      const PortSpec* in = spec ? spec->input(port) : nullptr;
      std::vector<InputRef> resolved;
      for (const InputRef& ref : refs) {
        const auto g = group_of.find(ref.stage);
        if (g == group_of.end() || !in) {  // an ordinary stage, or an input the build reports as unknown
          resolved.push_back(ref);
          continue;
        }
        const MatrixGroup& producer = out.groups[g->second];
        if (in->multiple) {
          for (const std::string& id : producer.ids) resolved.push_back(InputRef{id, ref.port, ref.mark});
          continue;
        }
        // Pairing: the consumer has every axis of the producer, with the same labels in the same order.
        std::optional<size_t> element;
        if (element_of[i]) {
          const MatrixGroup& own = out.groups[element_of[i]->group];
          size_t index = 0;
          bool match = true;
          for (size_t a = 0; match && a < producer.axes.size(); ++a) {
            const auto same = std::find(own.axes.begin(), own.axes.end(), producer.axes[a]);
            match = same != own.axes.end() && own.labels[static_cast<size_t>(same - own.axes.begin())] == producer.labels[a];
            if (match)
              index = index * producer.labels[a].size() + element_of[i]->combination[static_cast<size_t>(same - own.axes.begin())];
          }
          if (match) element = index;
        }
        if (element) {
          resolved.push_back(InputRef{producer.ids[*element], ref.port, ref.mark});
          continue;
        }
        d.error(ref.mark, fmt::format("input '{}' of {} takes one value, but '{}' is a matrix of {} ({}); name one element such "
                                      "as '{}.{}', or give {} the axes {} with the same labels to take the element of its own "
                                      "combination",
                                      port, consumer, producer.stage, stage_count_text(producer.ids.size()),
                                      producer.str(),
                                      producer.ids.empty() ? producer.stage : producer.ids.front(), ref.port, consumer,
                                      fmt::join(producer.axes, ", ")));
      }
      refs = std::move(resolved);
    }
  }
  return out;
}

}  // namespace v0
}  // namespace pipeline
