// How a path's light is shared among Cycles' Diffuse, Glossy and Transmission passes.
// Cycles classifies a path by its first bounce only, so the kernel decides the split
// once, at the camera vertex, and every later contribution of the path follows it.
#pragma once

#include <cstdint>

#include "strata/integrator/path_tracer.h"
#include "strata/lpe/path_event.h"
#include "strata/math/vec.h"

namespace strata {

/// Per channel, each closure type's part of the BSDF's value in the sampled direction
/// (Cycles' bsdf_eval_pass_diffuse_weight); all to the sampled lobe's family after a
/// delta lobe, or for light sampled at the first vertex (split there by the BsdfEval's
/// own components).
struct PassSplit {
  Rgb diffuse{0.0f}, glossy{0.0f}, transmission{0.0f};
  /// Bit f (kDiffuseDirect, kGlossyDirect, kTransmissionDirect): that share is not
  /// zero, so only those passes are added to.
  std::uint32_t families = 0;

  static PassSplit only(int family) {
    const auto share = [family](int f) { return Rgb(family == f ? 1.0f : 0.0f); };
    return {share(kDiffuseDirect), share(kGlossyDirect), share(kTransmissionDirect), 1u << family};
  }
  static PassSplit of(const Rgb& diffuse, const Rgb& glossy, const Rgb& transmission) {
    const Rgb total = diffuse + glossy + transmission;
    PassSplit p;
    for (int c = 0; c < 3; ++c)
      if (total[c] > 0) {
        p.diffuse[c] = diffuse[c] / total[c];
        p.glossy[c] = glossy[c] / total[c];
        p.transmission[c] = transmission[c] / total[c];
      }
    p.families = (is_black(p.diffuse) ? 0u : 1u << kDiffuseDirect) | (is_black(p.glossy) ? 0u : 1u << kGlossyDirect) |
                 (is_black(p.transmission) ? 0u : 1u << kTransmissionDirect);
    return p;
  }
};

/// The Cycles pass family of a scattering event.
inline int lobe_family(Scatter s, bool transmission) {
  if (s == Scatter::Diffuse) return kDiffuseDirect;
  return transmission ? kTransmissionDirect : kGlossyDirect;
}

}  // namespace strata
