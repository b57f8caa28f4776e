#include "term_codec.h"

#include "bottom_up_term.h"

#include <pipe/vocab/models.h>

namespace pipeline::nn {

void register_term_codec(Registry& registry) {
  registry.implementation<BottomUpTerm, NeuralBottomUpTerm>(
      kBottomUpTermImplementation,
      Codec{1, 1, "",
            [](const Value& value, const std::filesystem::path& dir) {
              const auto& term = dynamic_cast<const NeuralBottomUpTerm&>(value);
              vocab::write_network(term.planner_network(), dir / "planner");
              vocab::write_network(term.mapping_network(), dir / "mapping");
            },
            [](const std::filesystem::path& dir, int) -> ValuePtr {
              return std::make_shared<NeuralBottomUpTerm>(vocab::read_network(dir / "planner"), vocab::read_network(dir / "mapping"));
            }});
}

}  // namespace pipeline::nn
