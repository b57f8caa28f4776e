#include <pipe/vocab/register.h>

#include <vector>

namespace pipeline {
inline namespace v0 {
namespace vocab {
namespace {

std::vector<TypeRegistration>& registrations() {
  static std::vector<TypeRegistration> all;
  return all;
}

}  // namespace

AutoRegister::AutoRegister(TypeRegistration registration) { registrations().push_back(registration); }

void register_all(Registry& registry) {
  for (TypeRegistration registration : registrations()) registration(registry);
}

}  // namespace vocab
}  // namespace v0
}  // namespace pipeline
