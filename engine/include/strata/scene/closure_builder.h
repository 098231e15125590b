// Blender's BSDF nodes (ClosureDesc) turned into the lobes Cycles 3.4 builds for them.
// It lives on the scene side: the add-on's description of a material is the scene's
// vocabulary, and bsdf/ knows only lobes and their mixture.
#pragma once

#include <cstddef>
#include <vector>

#include "strata/bsdf/bsdf.h"
#include "strata/scene/scene_desc.h"

namespace strata {

/// Builds the lobes of a material's closures as Cycles 3.4 builds them (Principled v1
/// included). Multiscatter GGX reflection and glass are Cycles' random walks
/// (bsdf/microfacet_walk.h). `blur_alpha` > 0: Cycles' Filter Glossy, every microfacet
/// closure (smooth ones as GGX) of at least that alpha.
Bsdf build_bsdf(const ClosureDesc* closures, std::size_t count, float blur_alpha = 0);
inline Bsdf build_bsdf(const std::vector<ClosureDesc>& closures, float blur_alpha = 0) {
  return build_bsdf(closures.data(), closures.size(), blur_alpha);
}

}  // namespace strata
