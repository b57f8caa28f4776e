// Stage ids and pipeline names become directory and file names (runs/<pipeline>/,
// outputs/<stage>/, the cache index), so a graph file may only use names that cannot leave
// those directories: a letter or '_', then letters, digits, '_' or '-', at most 64 characters.
#pragma once

#include <string>

namespace pipeline {
inline namespace v0 {

constexpr size_t kMaxIdentifierLength = 64;

// "" when `name` is an identifier, else why not (for "stage id 'x' ..." messages).
std::string identifier_problem(const std::string& name);
// The same for a piece of an identifier, which may also start with a digit (a matrix label: "1"
// in td_1).
std::string identifier_part_problem(const std::string& part);

}  // namespace v0
}  // namespace pipeline
