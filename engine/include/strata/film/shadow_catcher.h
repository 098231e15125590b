// Cycles' shadow catcher as its film composes it (Blender 3.4): a camera path that
// meets a catcher first splits there (integrator/path_tracer.h). The film keeps, per
// pixel, Combined with the catcher as an ordinary object, the matte (the light before
// any split, the catcher transparent), the catcher paths' light (the catcher as if
// alone, lit by the lamps marked Shadow Catcher) and the world seen along the camera
// rays. From them:
// - the Shadow Catcher pass: per channel, (Combined - matte) / catcher light: below 1
//   in shadows, 1 where no catcher is seen;
// - Combined: the matte, with the shadows folded into its alpha (the approximate
//   shadow catcher, when no Shadow Catcher pass is requested), and over an opaque film
//   composited over the world behind it.
#pragma once

#include "strata/math/vec.h"

namespace strata {

/// One pixel's averaged sums.
struct CatcherPixel {
  Rgb combined{0.0f};
  float alpha = 1;  ///< Combined's
  Rgb matte{0.0f};
  float matte_alpha = 1;
  Rgb catcher{0.0f};  ///< the catcher paths' light
  float caught = 0;   ///< the fraction of samples that met a catcher first
  Rgb backdrop{0.0f};
};

/// How Combined is composed: Cycles' matte when the Shadow Catcher pass is requested,
/// else its approximate shadow catcher, over the world on an opaque film.
enum class CatcherCombined { Matte, ShadowInAlpha, OverBackdrop };

struct CatcherComposite {
  Rgb rgb{0.0f};
  float alpha = 1;
  Rgb backdrop_added{0.0f};  ///< the part of rgb that is the world behind the catcher
};

/// The Shadow Catcher pass's value.
Rgb shadow_catcher_factor(const CatcherPixel& p);
/// Combined's value.
CatcherComposite composite_combined(const CatcherPixel& p, CatcherCombined mode);

}  // namespace strata
