// Shadow catcher compositing (see film/shadow_catcher.h).
#include "strata/film/shadow_catcher.h"

#include <algorithm>

namespace strata {

namespace {

float saturate(float x) { return std::clamp(x, 0.0f, 1.0f); }

}  // namespace

Rgb shadow_catcher_factor(const CatcherPixel& p) {
  if (p.caught == 0) return Rgb(1.0f);
  Rgb factor;
  for (int c = 0; c < 3; ++c) factor[c] = p.catcher[c] != 0 ? (p.combined[c] - p.matte[c]) / p.catcher[c] : 1.0f;
  // Over white by Combined's alpha: the edge of a catcher against a transparent film
  // fades to no shadow.
  const float a = saturate(p.alpha);
  return Rgb(1.0f - a) + factor * a;
}

CatcherComposite composite_combined(const CatcherPixel& p, CatcherCombined mode) {
  const float alpha = saturate(p.matte_alpha);
  if (mode == CatcherCombined::Matte) return {p.matte, alpha, Rgb(0.0f)};
  const Rgb factor = shadow_catcher_factor(p);
  const float shadow = 1.0f - saturate((factor.x + factor.y + factor.z) / 3.0f);
  const float shadow_alpha = (1.0f - alpha) * shadow + alpha;
  if (mode == CatcherCombined::ShadowInAlpha) return {p.matte, shadow_alpha, Rgb(0.0f)};
  const Rgb behind = p.backdrop * (1.0f - shadow_alpha);
  return {p.matte + behind, 1.0f, behind};
}

}  // namespace strata
