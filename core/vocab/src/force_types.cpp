#include <pipe/vocab/force_types.h>

namespace pipe {
inline namespace v0 {

ForceTypes::~ForceTypes() = default;

}  // namespace v0
}  // namespace pipe
