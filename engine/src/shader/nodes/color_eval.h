// Colour and converter nodes: Mix, Invert, Gamma, Bright/Contrast, Hue/Saturation, RGB to BW, Color Ramp, curves, Separate/Combine Color, Blackbody, Wavelength: what their instructions compute (see shader/nodes/node_eval.h), as Cycles' kernel computes it.
#pragma once

#include <cmath>

#include "color_hsv.h"
#include "color_mix.h"
#include "color_ramp.h"
#include "color_spectrum.h"
#include "node_eval.h"

namespace strata::shader {

/// What a Mix instruction mixes (its mode2's low bits) and how it clamps (the flags).
enum class MixKind : std::uint8_t { Color, Float, Vector, VectorNonUniform };
inline constexpr std::uint8_t kMixKindMask = 3, kMixClampFactor = 4, kMixClampResult = 8;

/// Separate/Combine Color's modes, in the order of Blender's names.
enum class ColorModel : std::uint8_t { Rgb, Hsv, Hsl };

/// Cycles' luminance weights of scene linear Rec.709 (the Y row of Blender's sRGB to XYZ).
inline constexpr float kRgbToY[3] = {0.2126729f, 0.7151522f, 0.0721750f};

inline float saturatef(float x) { return clamp_cmp(x, 0.0f, 1.0f); }
inline Vec3 saturate(const Vec3& c) { return {saturatef(c.x), saturatef(c.y), saturatef(c.z)}; }

inline void run_mix(const ShaderInstruction& ins, Vec3* r) {
  const auto& in = ins.in;
  const auto kind = MixKind(ins.mode2 & kMixKindMask);
  const bool clamp_factor = (ins.mode2 & kMixClampFactor) != 0;
  if (kind == MixKind::VectorNonUniform) {
    const Vec3 t = clamp_factor ? saturate(v(r, in[0])) : v(r, in[0]);
    set(r, ins.out[0], v(r, in[1]) * (Vec3(1.0f) - t) + v(r, in[2]) * t);
    return;
  }
  const float t = clamp_factor ? saturatef(f(r, in[0])) : f(r, in[0]);
  switch (kind) {
    case MixKind::Float: set(r, ins.out[0], f(r, in[1]) * (1.0f - t) + f(r, in[2]) * t); break;
    case MixKind::Vector: set(r, ins.out[0], v(r, in[1]) * (1.0f - t) + v(r, in[2]) * t); break;
    default: {
      const Vec3 x = mix_colors(MixBlend(ins.mode), t, v(r, in[1]), v(r, in[2]));
      set(r, ins.out[0], (ins.mode2 & kMixClampResult) != 0 ? saturate(x) : x);
      break;
    }
  }
}

inline Vec3 gamma_color(Vec3 c, float gamma) {
  if (gamma == 0.0f) return Vec3(1.0f);
  for (int i = 0; i < 3; ++i)
    if (c[i] > 0.0f) c[i] = std::pow(c[i], gamma);
  return c;
}

inline Vec3 bright_contrast(const Vec3& c, float bright, float contrast) {
  const float a = 1.0f + contrast;
  const float b = bright - contrast * 0.5f;
  return {max_cmp(a * c.x + b, 0.0f), max_cmp(a * c.y + b, 0.0f), max_cmp(a * c.z + b, 0.0f)};
}

/// Hue/Saturation/Value: the hue turned (0.5 is none; fmod keeps a negative hue
/// negative, as in Cycles), the saturation scaled and clamped, the value scaled, then
/// mixed by the factor and clamped at 0.
inline Vec3 hue_saturation(const Vec3& color, float hue, float sat, float val, float fac) {
  Vec3 hsv = rgb_to_hsv(color);
  hsv.x = std::fmod(hsv.x + hue + 0.5f, 1.0f);
  hsv.y = saturatef(hsv.y * sat);
  hsv.z *= val;
  const Vec3 rgb = hsv_to_rgb(hsv);
  const Vec3 mixed = rgb * fac + color * (1.0f - fac);
  return max_cmp(mixed, Vec3(0.0f));
}

inline Vec3 separate_color(ColorModel model, const Vec3& c) {
  if (model == ColorModel::Hsv) return rgb_to_hsv(c);
  if (model == ColorModel::Hsl) return rgb_to_hsl(c);
  return c;
}

inline Vec3 combine_color(ColorModel model, const Vec3& c) {
  if (model == ColorModel::Hsv) return hsv_to_rgb(c);
  if (model == ColorModel::Hsl) return hsl_to_rgb(c);
  return c;
}

/// Color Ramp: data is the table (entry count, then RGBA entries); mode 1 interpolates.
inline void run_color_ramp(const ShaderInstruction& ins, const float* data, Vec3* r) {
  const RampTable table = ramp_table(data, ins.data);
  const float fac = f(r, ins.in[0]);
  const bool interpolate = ins.mode != 0;
  Vec3 color;
  for (int c = 0; c < 3; ++c) color[c] = ramp_lookup(table.entries, table.size, 4, c, fac, interpolate, false);
  set(r, ins.out[0], color);
  set(r, ins.out[1], ramp_lookup(table.entries, table.size, 4, 3, fac, interpolate, false));
}

/// A curve node's data: min x, max x, then the table (entry count, entries); mode 1
/// extrapolates outside the curves' x range.
inline float curve_position(const float* data, std::uint32_t offset, float x) {
  const float min_x = data[offset], max_x = data[offset + 1];
  return (x - min_x) / (max_x - min_x);
}

/// RGB Curves and Vector Curves: each component through its curve, mixed by the factor.
inline void run_curves(const ShaderInstruction& ins, const float* data, Vec3* r) {
  const RampTable table = ramp_table(data, ins.data + 2);
  const float fac = f(r, ins.in[0]);
  const Vec3& color = v(r, ins.in[1]);
  Vec3 mapped;
  for (int c = 0; c < 3; ++c)
    mapped[c] = ramp_lookup(table.entries, table.size, 3, c, curve_position(data, ins.data, color[c]), true,
                            ins.mode != 0);
  set(r, ins.out[0], color * (1.0f - fac) + mapped * fac);
}

inline void run_float_curve(const ShaderInstruction& ins, const float* data, Vec3* r) {
  const RampTable table = ramp_table(data, ins.data + 2);
  const float fac = f(r, ins.in[0]);
  const float x = f(r, ins.in[1]);
  const float y = ramp_lookup(table.entries, table.size, 1, 0, curve_position(data, ins.data, x), true,
                              ins.mode != 0);
  set(r, ins.out[0], (1.0f - fac) * x + fac * y);
}

inline void run_color_op(const ShaderInstruction& ins, const float* data, ShaderGlobals& g, Vec3* r) {
  (void)g;
  const auto& in = ins.in;
  switch (ins.op) {
    case ShaderOp::Mix: run_mix(ins, r); break;
    case ShaderOp::Invert: {
      const float fac = f(r, in[0]);
      const Vec3& c = v(r, in[1]);
      set(r, ins.out[0], (Vec3(1.0f) - c) * fac + c * (1.0f - fac));
      break;
    }
    case ShaderOp::Gamma: set(r, ins.out[0], gamma_color(v(r, in[0]), f(r, in[1]))); break;
    case ShaderOp::BrightContrast: set(r, ins.out[0], bright_contrast(v(r, in[0]), f(r, in[1]), f(r, in[2]))); break;
    case ShaderOp::HueSaturation:
      set(r, ins.out[0], hue_saturation(v(r, in[4]), f(r, in[0]), f(r, in[1]), f(r, in[2]), f(r, in[3])));
      break;
    case ShaderOp::RgbToBw: {
      const Vec3& c = v(r, in[0]);
      set(r, ins.out[0], c.x * kRgbToY[0] + c.y * kRgbToY[1] + c.z * kRgbToY[2]);
      break;
    }
    case ShaderOp::ColorRamp: run_color_ramp(ins, data, r); break;
    case ShaderOp::RgbCurves:
    case ShaderOp::VectorCurves: run_curves(ins, data, r); break;
    case ShaderOp::FloatCurve: run_float_curve(ins, data, r); break;
    case ShaderOp::SeparateColor: {
      const Vec3 c = separate_color(ColorModel(ins.mode), v(r, in[0]));
      set(r, ins.out[0], c.x);
      set(r, ins.out[1], c.y);
      set(r, ins.out[2], c.z);
      break;
    }
    case ShaderOp::CombineColor:
      set(r, ins.out[0], combine_color(ColorModel(ins.mode), Vec3(f(r, in[0]), f(r, in[1]), f(r, in[2]))));
      break;
    case ShaderOp::Blackbody: set(r, ins.out[0], max_cmp(blackbody_rec709(f(r, in[0])), Vec3(0.0f))); break;
    case ShaderOp::Wavelength: set(r, ins.out[0], wavelength_color(f(r, in[0]))); break;
    default: break;
  }
}

}  // namespace strata::shader
