// Integer fields of JSON files (codecs' indexes, the registry cache). nlohmann's get<int>() casts
// a floating-point number it finds there (1e20, or an integer too long for 64 bits, which it
// parses as one) to the integer type, which is undefined behaviour beyond the type's range
// (fuzz_value_codecs found it, fuzz/README.md). Read integer fields with these instead: a field
// must hold an integer within T's range, anything else throws nlohmann's type_error, which the
// codecs' callers report naming the file.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <limits>
#include <vector>

namespace pipeline {
inline namespace v0 {
namespace io {

template <class T>
T json_integer(const nlohmann::json& j) {
  static_assert(std::numeric_limits<T>::is_integer, "json_integer reads integer types");
  bool in_range = false;
  if (j.is_number_unsigned()) {
    in_range = j.get<uint64_t>() <= static_cast<uint64_t>(std::numeric_limits<T>::max());
  } else if (j.is_number_integer()) {
    const int64_t v = j.get<int64_t>();
    in_range = v >= 0 ? static_cast<uint64_t>(v) <= static_cast<uint64_t>(std::numeric_limits<T>::max())
                      : std::numeric_limits<T>::is_signed && v >= static_cast<int64_t>(std::numeric_limits<T>::min());
  }
  if (!in_range)
    throw nlohmann::json::type_error::create(
        302, "an integer field holds " + j.dump() + ", not an integer within the range of its type", &j);
  return j.get<T>();
}

// An array of such integers.
template <class T>
std::vector<T> json_integers(const nlohmann::json& j) {
  if (!j.is_array()) throw nlohmann::json::type_error::create(302, "an integer list holds " + j.dump(), &j);
  std::vector<T> out;
  out.reserve(j.size());
  for (const auto& e : j) out.push_back(json_integer<T>(e));
  return out;
}

}  // namespace io
}  // namespace v0
}  // namespace pipeline
