#include <pipe/vocab/planning.h>

namespace pipeline {
inline namespace v0 {

TopDownTerm::~TopDownTerm() = default;
BottomUpTerm::~BottomUpTerm() = default;

}  // namespace v0
}  // namespace pipeline
