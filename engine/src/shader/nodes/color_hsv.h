// RGB to and from HSV and HSL as Cycles converts them (util/color.h), for Hue/Saturation,
// the Mix node's Hue, Saturation, Value and Color blends, and Separate/Combine Color.
// They take any values: negative colours and hues outside [0, 1] give what Cycles gives.
#pragma once

#include <cmath>

#include "math_eval.h"

namespace strata::shader {

inline Vec3 rgb_to_hsv(const Vec3& rgb) {
  const float cmax = std::fmax(rgb.x, std::fmax(rgb.y, rgb.z));
  const float cmin = min_cmp(rgb.x, min_cmp(rgb.y, rgb.z));
  const float cdelta = cmax - cmin;
  const float s = cmax != 0.0f ? cdelta / cmax : 0.0f;
  float h = 0.0f;
  if (s != 0.0f) {
    const Vec3 c = (Vec3(cmax) - rgb) / cdelta;
    if (rgb.x == cmax) {
      h = c.z - c.y;
    } else if (rgb.y == cmax) {
      h = 2.0f + c.x - c.z;
    } else {
      h = 4.0f + c.y - c.x;
    }
    h /= 6.0f;
    if (h < 0.0f) h += 1.0f;
  }
  return {h, s, cmax};
}

inline Vec3 hsv_to_rgb(const Vec3& hsv) {
  float h = hsv.x;
  const float s = hsv.y, v = hsv.z;
  if (s == 0.0f) return Vec3(v);
  if (h == 1.0f) h = 0.0f;
  h *= 6.0f;
  const float i = std::floor(h);
  const float f = h - i;
  const float p = v * (1.0f - s);
  const float q = v * (1.0f - (s * f));
  const float t = v * (1.0f - (s * (1.0f - f)));
  if (i == 0.0f) return {v, t, p};
  if (i == 1.0f) return {q, v, p};
  if (i == 2.0f) return {p, v, t};
  if (i == 3.0f) return {p, q, v};
  if (i == 4.0f) return {t, p, v};
  return {v, p, q};  // i == 5, and any hue outside [0, 1]
}

inline Vec3 rgb_to_hsl(const Vec3& rgb) {
  const float cmax = std::fmax(rgb.x, std::fmax(rgb.y, rgb.z));
  const float cmin = min_cmp(rgb.x, min_cmp(rgb.y, rgb.z));
  const float l = min_cmp(1.0f, (cmax + cmin) / 2.0f);
  float h = 0.0f, s = 0.0f;
  if (cmax != cmin) {
    const float cdelta = cmax - cmin;
    s = l > 0.5f ? cdelta / (2.0f - cmax - cmin) : cdelta / (cmax + cmin);
    if (cmax == rgb.x) {
      h = (rgb.y - rgb.z) / cdelta + (rgb.y < rgb.z ? 6.0f : 0.0f);
    } else if (cmax == rgb.y) {
      h = (rgb.z - rgb.x) / cdelta + 2.0f;
    } else {
      h = (rgb.x - rgb.y) / cdelta + 4.0f;
    }
  }
  return {h / 6.0f, s, l};
}

inline Vec3 hsl_to_rgb(const Vec3& hsl) {
  const float h = hsl.x, s = hsl.y, l = hsl.z;
  const auto saturate = [](float x) { return clamp_cmp(x, 0.0f, 1.0f); };
  const float nr = saturate(std::fabs(h * 6.0f - 3.0f) - 1.0f);
  const float ng = saturate(2.0f - std::fabs(h * 6.0f - 2.0f));
  const float nb = saturate(2.0f - std::fabs(h * 6.0f - 4.0f));
  const float chroma = (1.0f - std::fabs(2.0f * l - 1.0f)) * s;
  return {(nr - 0.5f) * chroma + l, (ng - 0.5f) * chroma + l, (nb - 0.5f) * chroma + l};
}

}  // namespace strata::shader
