// The path tracer is compiled once per combination of these bits, and each render
// runs the one its scene and passes need: a scene without textures, normal maps or
// glass, rendered without data passes, never tests for them per hit (issue 7's lean
// kernel). RenderSettings::general_kernel forces every scene bit on, for the bench
// and for the test that both variants render the same image.
#pragma once

#include <string>

#include "strata/settings/render_settings.h"
#include "strata/scene/render_scene.h"

namespace strata {

enum KernelBit : unsigned {
  kKernelClassify = 1u << 0,       ///< path-class passes: the light path expression automaton
  kKernelSplitLight = 1u << 1,     ///< Cycles' light passes, by first bounce
  kKernelFirstHit = 1u << 2,       ///< data and Color passes read the camera ray's first hit
  kKernelSurfaceDetail = 1u << 3,  ///< SceneFeatures::has_surface_detail
  kKernelDielectrics = 1u << 4,    ///< SceneFeatures::has_dielectrics
};
inline constexpr unsigned kKernelVariants = 1u << 5;

/// The variant for a scene's features and the passes a render writes.
inline unsigned kernel_variant(const SceneFeatures& f, bool classify, bool split_light, bool first_hit,
                               bool general) {
  unsigned v = (classify ? kKernelClassify : 0u) | (split_light ? kKernelSplitLight : 0u);
  if (general || first_hit) v |= kKernelFirstHit;
  if (general || f.has_surface_detail) v |= kKernelSurfaceDetail;
  if (general || f.has_dielectrics) v |= kKernelDielectrics;
  return v;
}

/// The variant's bits by name, for the render's metadata ("none" for the leanest).
inline std::string kernel_variant_name(unsigned v) {
  static constexpr const char* kNames[] = {"path classes", "light passes", "first hit", "surface detail",
                                           "dielectrics"};
  std::string out;
  for (unsigned b = 0; b < 5; ++b) {
    if (!(v & (1u << b))) continue;
    if (!out.empty()) out += ", ";
    out += kNames[b];
  }
  return out.empty() ? "none" : out;
}

}  // namespace strata
