#include "stages.h"

#include <pipe/context.h>
#include <pipe/error.h>

#include <fmt/format.h>

namespace pipeline::grammar {

HoiFromSentencesStage::HoiFromSentencesStage()
    : Stage("grammar.hoi_from_sentences",
            "Turns sentences over hoi terminals back into hoi-unit sequences (the inverse of grammar.corpus_from_hoi): "
            "a parse tree sampled from the T-AOG becomes the sequence of hoi units the robot must reproduce (mirroring "
            "paper, section 3.3), with the demonstrations' mean force F_k of every force type and the value of every "
            "state.") {}

void HoiFromSentencesStage::run(Context& ctx) const {
  const auto corpus = ctx.get(sentences);
  const auto demonstrated = ctx.get(hoi);
  if (corpus->sentences.empty()) throw Error("input 'sentences': no sentences");
  HoiSequences out;
  out.force_means = demonstrated->force_means;
  out.state_values = demonstrated->state_values;
  for (size_t i = 0; i < corpus->sentences.size(); ++i) {
    std::vector<HoiUnit> units;
    for (const int w : corpus->sentences[i]) {
      const size_t k = static_cast<size_t>(w);
      if (k >= corpus->hoi.size() || !corpus->hoi[k])
        throw Error(fmt::format("input 'sentences': sentence {}: terminal '{}' carries no hoi unit (sample a grammar "
                                "induced from grammar.corpus_from_hoi)",
                                i + 1, corpus->symbols.at(k)));
      const HoiUnit& u = *corpus->hoi[k];
      if (u.force_type < 0 || u.force_type >= out.force_means.rows() || u.pre_state < 0 ||
          u.pre_state >= out.state_values.rows() || u.post_state < 0 || u.post_state >= out.state_values.rows())
        throw Error(fmt::format("input 'sentences': sentence {}: unit '{}' is outside input 'hoi' ({} force types, "
                                "{} states)",
                                i + 1, u.symbol(), out.force_means.rows(), out.state_values.rows()));
      units.push_back(u);
    }
    if (units.empty()) throw Error(fmt::format("input 'sentences': sentence {} is empty", i + 1));
    out.demo_ids.push_back(fmt::format("sample_{}", i));
    out.sequences.push_back(std::move(units));
  }
  ctx.log().info("{} parse trees, {} hoi units in the first", out.sequences.size(), out.sequences.front().size());
  ctx.set(parse, std::move(out));
}

}  // namespace pipeline::grammar
