// The Mix node's colour blends (Mix, Darken, ..., Value), as Cycles' kernel blends
// (svm/color_util.h): the factor t is used as given, clamped or not by the caller.
#pragma once

#include <cstdint>

#include "color_hsv.h"

namespace strata::shader {

/// Blender's blend types, in the order of their names (color_nodes.cpp).
enum class MixBlend : std::uint8_t {
  Mix, Darken, Multiply, Burn, Lighten, Screen, Dodge, Add, Overlay, SoftLight, LinearLight, Difference,
  Subtract, Divide, Hue, Saturation, Color, Value
};

inline Vec3 interp(const Vec3& a, const Vec3& b, float t) { return a + (b - a) * t; }

inline float overlay_channel(float t, float a, float b) {
  const float tm = 1.0f - t;
  return a < 0.5f ? a * (tm + 2.0f * t * b) : 1.0f - (tm + 2.0f * t * (1.0f - b)) * (1.0f - a);
}

inline float divide_channel(float t, float a, float b) { return b != 0.0f ? (1.0f - t) * a + t * a / b : a; }

inline float dodge_channel(float t, float a, float b) {
  if (a == 0.0f) return a;
  const float tmp = 1.0f - t * b;
  if (tmp <= 0.0f) return 1.0f;
  const float x = a / tmp;
  return x > 1.0f ? 1.0f : x;
}

inline float burn_channel(float t, float a, float b) {
  const float tmp = (1.0f - t) + t * b;
  if (tmp <= 0.0f) return 0.0f;
  const float x = 1.0f - (1.0f - a) / tmp;
  if (x < 0.0f) return 0.0f;
  return x > 1.0f ? 1.0f : x;
}

inline Vec3 per_channel(float t, const Vec3& a, const Vec3& b, float (*op)(float, float, float)) {
  return {op(t, a.x, b.x), op(t, a.y, b.y), op(t, a.z, b.z)};
}

/// Hue and Color: a's hue (and saturation) replaced by b's, unless b is grey.
inline Vec3 mix_hue(float t, const Vec3& a, const Vec3& b, bool with_saturation) {
  const Vec3 hsv2 = rgb_to_hsv(b);
  if (hsv2.y == 0.0f) return a;
  Vec3 hsv = rgb_to_hsv(a);
  hsv.x = hsv2.x;
  if (with_saturation) hsv.y = hsv2.y;
  return interp(a, hsv_to_rgb(hsv), t);
}

inline Vec3 mix_saturation(float t, const Vec3& a, const Vec3& b) {
  Vec3 hsv = rgb_to_hsv(a);
  if (hsv.y == 0.0f) return a;
  hsv.y = (1.0f - t) * hsv.y + t * rgb_to_hsv(b).y;
  return hsv_to_rgb(hsv);
}

inline Vec3 mix_value(float t, const Vec3& a, const Vec3& b) {
  Vec3 hsv = rgb_to_hsv(a);
  hsv.z = (1.0f - t) * hsv.z + t * rgb_to_hsv(b).z;
  return hsv_to_rgb(hsv);
}

inline Vec3 mix_colors(MixBlend blend, float t, const Vec3& a, const Vec3& b) {
  const Vec3 one(1.0f);
  switch (blend) {
    case MixBlend::Mix: return interp(a, b, t);
    case MixBlend::Add: return interp(a, a + b, t);
    case MixBlend::Multiply: return interp(a, a * b, t);
    case MixBlend::Screen: return one - (Vec3(1.0f - t) + (one - b) * t) * (one - a);
    case MixBlend::Overlay: return per_channel(t, a, b, overlay_channel);
    case MixBlend::Subtract: return interp(a, a - b, t);
    case MixBlend::Divide: return per_channel(t, a, b, divide_channel);
    case MixBlend::Difference: return interp(a, abs(a - b), t);
    case MixBlend::Darken: return interp(a, min_cmp(a, b), t);
    case MixBlend::Lighten: return interp(a, max_cmp(a, b), t);
    case MixBlend::Dodge: return per_channel(t, a, b, dodge_channel);
    case MixBlend::Burn: return per_channel(t, a, b, burn_channel);
    case MixBlend::Hue: return mix_hue(t, a, b, false);
    case MixBlend::Saturation: return mix_saturation(t, a, b);
    case MixBlend::Value: return mix_value(t, a, b);
    case MixBlend::Color: return mix_hue(t, a, b, true);
    case MixBlend::SoftLight: {
      const Vec3 screen = one - (one - b) * (one - a);
      return a * (1.0f - t) + ((one - a) * b * a + a * screen) * t;
    }
    case MixBlend::LinearLight: return a + (b * 2.0f + Vec3(-1.0f)) * t;
  }
  return Vec3(0.0f);
}

}  // namespace strata::shader
