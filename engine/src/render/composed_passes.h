// The passes a shadow catcher scene reads composed from the film's catcher
// accumulators, as Cycles' film composes them (film/shadow_catcher.h): Combined, the
// Shadow Catcher pass, and path-class passes that see the world directly (the world
// behind the catcher goes into them too). Composed when read, so the accumulators stay
// plain sums that merge and average like any pass.
#pragma once

#include <cstddef>
#include <vector>

#include "render/pass_layout.h"
#include "strata/film/film.h"
#include "strata/film/shadow_catcher.h"
#include "strata/lpe/lpe_automaton.h"

namespace strata {

class ComposedPasses {
 public:
  /// `sources`: the film's (pass_sources); `classifier`: the path-class passes'
  /// automaton, or null.
  ComposedPasses(const Film& film, const std::vector<PassSource>& sources, const LpeAutomaton* classifier,
                 bool has_shadow_catcher, CatcherCombined catcher_combined)
      : film_(film),
        sources_(sources),
        classifier_(classifier),
        has_shadow_catcher_(has_shadow_catcher),
        catcher_combined_(catcher_combined) {}

  /// Whether film pass `index` is read composed (read()) instead of as stored.
  bool composed(int index) const;
  /// Combined, the Shadow Catcher pass, or a path-class pass that sees the world, as
  /// Film::read gives a pass: `float_count` floats, rows bottom-up.
  void read(int index, float* dst, std::size_t float_count) const;

 private:
  /// The film index of the first pass of `type` (-1: none).
  int film_index_of(PassType type) const;
  /// Whether the path-class pass at film index `index` holds the light of the path
  /// "C B" (the world seen directly), which gets the world behind a catcher.
  bool sees_backdrop(int index) const;
  std::vector<float> read_all(int index) const;

  const Film& film_;
  const std::vector<PassSource>& sources_;
  const LpeAutomaton* classifier_;
  bool has_shadow_catcher_;
  CatcherCombined catcher_combined_;
};

}  // namespace strata
