// Which pair of sample dimensions each random decision of a path uses. The camera
// takes the first pairs (pixel filter, lens); each path vertex then has a fixed
// block of pairs, one per purpose, as Cycles assigns its dimensions per bounce. A
// vertex that skips a draw (no light sample on a mirror, no facet choice without a
// microfacet normal map) leaves its pair unused instead of shifting every later
// draw: with sequential draws, paths through glass or mirrors used a different pair
// for each purpose from sample to sample, which lost the stratification.
#pragma once

#include <cstdint>

namespace strata {

inline constexpr std::uint32_t kCameraPairs = 2;  ///< pixel filter, lens

enum class PathSlot : std::uint32_t {
  LightSelect,    ///< x: which emitter
  LightPosition,  ///< where on it
  Facet,          ///< microfacet normal mapping: which facet, and the walk between them
  LobeChoice,     ///< x: the picked lobe's own discrete choice (reflect or refract by Fresnel)
  BsdfDirection,  ///< x, y: the direction within the lobe; z (SampleStream::at_3d): which lobe
  Roulette,       ///< x: Russian roulette
  Count
};

inline constexpr std::uint32_t kSlotsPerBounce = std::uint32_t(PathSlot::Count);

}  // namespace strata
