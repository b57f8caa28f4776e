// Outcome classes of the papers and their tables. Compatibility paper (section VI-B): success
// with a sequence exactly matching a human demonstration; success with extra or wrong actions;
// failure from a wrong action sequence; failure from execution. The thesis (7.1) splits the
// second into extra (unnecessary, e.g. one more twist) and wrong (an action for another lock,
// e.g. a push on a bottle without a lock, which still grasps). The mirroring paper's Table 1
// reports success rates only.
#pragma once

#include <pipe/types.h>
#include <pipe/vocab/bottle_world.h>
#include <pipe/vocab/trials.h>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace pipeline::baxter {

enum class Outcome { Success, SuccessExtra, SuccessWrong, FailureAction, FailureExecution };
const char* outcome_name(Outcome o);

using Demonstrations = std::set<std::vector<std::string>>;

// The human demonstrations of a jAOG corpus folder (sentences.txt, annotation_mapping.txt).
Demonstrations read_demonstrations(const std::filesystem::path& grammar_dir);

// Actions that operate another lock than this bottle's (their use is a "wrong" action).
std::set<std::string> wrong_actions(LockType lock);

Outcome classify(const TrialRecord& trial, LockType lock, const Demonstrations& demos);

struct Proportion {
  double rate = 0, low = 0, high = 0;
};
// Wilson score interval at 95 %.
Proportion wilson(size_t successes, size_t trials);

struct Tables {
  Table cells;           // one row per method x bottle x class
  std::string markdown;  // the papers' table shapes
};
Tables make_tables(const TrialRecords& trials, const BottleWorld& world, const Demonstrations& demos);

}  // namespace pipeline::baxter
