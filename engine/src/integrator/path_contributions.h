// Where a path's light goes: Combined always; the path-class passes and Cycles' light
// passes only in the kernel variants that compute them, so that a render without them
// pays nothing (the checks are compile-time).
#pragma once

#include <bit>
#include <cstdint>
#include <span>

#include "integrator/pass_split.h"
#include "strata/integrator/path_tracer.h"
#include "strata/lpe/lpe_automaton.h"
#include "strata/lpe/path_event.h"

namespace strata {

/// When classifying: every path-class pass whose expression accepts the path's events
/// followed by the light's own event; when splitting: the Cycles-compatible pass of
/// the path's first bounce.
template <bool kClassify, bool kSplit>
struct Contributions {
  Rgb combined{0.0f};
  const LpeAutomaton* lpe;
  std::span<Rgb> classes;
  PathResult* result;  ///< its light and light_added, when splitting
  /// After a shadow catcher split, and on catcher paths: light goes to Combined only
  /// (Cycles writes no light passes for it).
  bool caught = false;

  /// `scatters`: scattering events before the light's event; `split`: how the first
  /// vertex shares it among the Cycles pass families.
  void add(const Rgb& value, std::int32_t state, PathSymbol terminal, int scatters, const PassSplit& split) {
    combined += value;
    if (caught) return;
    if constexpr (kClassify) {
      if (state != LpeAutomaton::kDeadState)
        for (RuleMask m = lpe->accepted(lpe->advance(state, terminal)); m; m &= m - 1)
          classes[std::size_t(std::countr_zero(m))] += value;
    }
    if constexpr (kSplit) {
      if (scatters == 0) {
        const int k = terminal == kSymbolBackground ? kEnvironment : kEmit;
        result->light[k] += value;
        result->light_added |= 1u << k;
        return;
      }
      // The film divides the pixel's sum by the pixel's sum of the lobe's Color, as
      // Cycles does, so (Direct + Indirect) x Color gives the light back exactly.
      const int indirect = scatters == 1 ? 0 : 1;  // each Indirect follows its Direct
      if (split.families & (1u << kDiffuseDirect)) result->light[kDiffuseDirect + indirect] += value * split.diffuse;
      if (split.families & (1u << kGlossyDirect)) result->light[kGlossyDirect + indirect] += value * split.glossy;
      if (split.families & (1u << kTransmissionDirect))
        result->light[kTransmissionDirect + indirect] += value * split.transmission;
      result->light_added |= split.families << indirect;
    }
  }
};

}  // namespace strata
