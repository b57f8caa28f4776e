#include "autoencoder.h"
#include "embodiment.h"
#include "planner.h"
#include "stages.h"

#include <pipe/context.h>

namespace pipeline::nn {

LoadNetworks::LoadNetworks()
    : Stage("nn.load",
            "Loads the three networks instead of training them: a folder with autoencoder/, planner/ and mapping/, "
            "each holding network.pt (a TorchScript archive, e.g. exported from Python with torch.jit.save) and "
            "network.json (its architecture, sizes and action vocabulary), as the training stages write them. Each "
            "network is checked by loading it: a wrong architecture, missing methods or mismatched sizes fail here.") {}

void LoadNetworks::run(Context& ctx) const {
  const std::filesystem::path dir = ctx.param(directory);
  auto ae = std::make_shared<TactileAutoencoder>();
  ae->network = vocab::read_network(dir / "autoencoder");
  auto pl = std::make_shared<NextActionPlanner>();
  pl->network = vocab::read_network(dir / "planner");
  auto map = std::make_shared<EmbodimentMapping>();
  map->network = vocab::read_network(dir / "mapping");

  const Autoencoder a(ae->network, (dir / "autoencoder").string());
  const Planner p(pl->network, (dir / "planner").string());
  const Embodiment e(map->network, (dir / "mapping").string());
  if (a.embedding_size() != p.embedding_size() || e.embedding_size() != p.embedding_size())
    throw Error(fmt::format("'{}': embedding sizes disagree (autoencoder {}, planner {}, mapping {})", dir.string(),
                            a.embedding_size(), p.embedding_size(), e.embedding_size()));
  ctx.set(autoencoder, std::shared_ptr<const TactileAutoencoder>(ae));
  ctx.set(planner, std::shared_ptr<const NextActionPlanner>(pl));
  ctx.set(mapping, std::shared_ptr<const EmbodimentMapping>(map));
}

}  // namespace pipeline::nn
