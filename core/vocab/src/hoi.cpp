#include <pipe/vocab/hoi.h>

#include <fmt/format.h>

namespace pipeline {
inline namespace v0 {

std::string HoiUnit::symbol() const { return fmt::format("s{}_f{}_s{}", pre_state, force_type, post_state); }

HoiSequences::~HoiSequences() = default;

}  // namespace v0
}  // namespace pipeline
