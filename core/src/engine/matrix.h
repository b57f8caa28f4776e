// Fan-out in graph files: a stage with `matrix:` stands for one stage per combination of its
// axes' values, each an ordinary node with its own id, seed and cache key.
//
//   td:
//     use: baxter.execute
//     matrix: {bottle: {"1": compatibility/1, "2": compatibility/2}}   # td_1, td_2
//   tables: {use: baxter.evaluate, in: {trials: td.trials}}           # [td_1.trials, td_2.trials]
//
// An element's id is the stage's id and its labels joined by '_' (first axis outermost), or
// what `ids: "td{bottle}"` makes of them; the seed comes from the id as for any stage, so an
// element draws the same wherever and in whichever order it runs. A reference to a matrix stage
// in a list input takes every element in matrix order; in a one-value input of another matrix
// stage, it takes the element whose labels match on the producer's axes. An axis `seed:` of
// non-negative integers seeds each element as a graph with that seed would (a seed sweep).
#pragma once

#include "diagnostics.h"
#include "pipeline_file.h"

#include <pipe/spec.h>

#include <functional>
#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

struct MatrixGroup {
  std::string stage;                             // the id the graph file gives the matrix stage
  std::vector<std::string> axes;                 // in the order written
  std::vector<std::vector<std::string>> labels;  // per axis
  std::vector<std::string> ids;                  // the elements, first axis outermost
  // "td[bottle: 1..5]", or with the labels listed when they are not a run of integers.
  std::string str() const;
  // "5 stages, td_1 .. td_5": how many elements, and which (elements_text).
  std::string elements() const;
};

// "1 stage", "5 stages".
std::string stage_count_text(size_t n);
// The count, then "td_1, td_2, td_3", or "td_1 .. td_5" for more than three: the one wording of a
// matrix's elements, for `pipe validate` and the report.
std::string elements_text(const std::vector<std::string>& ids);

struct ExpandedPipeline {
  PipelineDecl pipeline;  // no stage has a matrix any more
  std::vector<MatrixGroup> groups;
};

// The stage type's spec, or null when the type is unknown (reported elsewhere).
using SpecLookup = std::function<const StageSpec*(const std::string& use)>;

// The ids a matrix stage's elements get (none for a plain stage, or a pattern in error).
std::vector<std::string> element_ids(const StageDecl& stage);

// Replaces every matrix stage by its elements, in its place, and points references to it at
// them. Errors (an axis the type lacks, a pattern missing an axis, an id that is not an
// identifier or is taken, a one-value input naming a matrix it cannot pair with) go to `d`.
ExpandedPipeline expand_matrices(const PipelineDecl& pipeline, const SpecLookup& spec_of, Diagnostics& d);

}  // namespace v0
}  // namespace pipeline
