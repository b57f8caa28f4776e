#include <pipe/vocab/force_types.h>

namespace pipeline {
inline namespace v0 {

ForceTypes::~ForceTypes() = default;

}  // namespace v0
}  // namespace pipeline
