#include <pipe/vocab/glove.h>

namespace pipeline {
inline namespace v0 {

GloveStreams::~GloveStreams() = default;
HandForces::~HandForces() = default;
HandPoses::~HandPoses() = default;

}  // namespace v0
}  // namespace pipeline
