// Textured BSDF inputs and normal-map math (see scene/shading.h).
#include "strata/scene/shading.h"

#include <algorithm>
#include <array>
#include <cmath>


namespace strata {

namespace {

float* float_input(ClosureDesc& c, ClosureInput input) {
  switch (input) {
    case ClosureInput::Roughness: return &c.roughness;
    case ClosureInput::Metallic: return &c.metallic;
    case ClosureInput::Specular: return &c.specular;
    case ClosureInput::SpecularTint: return &c.specular_tint;
    case ClosureInput::Sheen: return &c.sheen;
    case ClosureInput::Clearcoat: return &c.clearcoat;
    case ClosureInput::ClearcoatRoughness: return &c.clearcoat_roughness;
    case ClosureInput::Transmission: return &c.transmission;
    case ClosureInput::TransmissionRoughness: return &c.transmission_roughness;
    case ClosureInput::Subsurface: return &c.subsurface;
    case ClosureInput::Color:
    case ClosureInput::SubsurfaceColor:
    case ClosureInput::Weight:
    case ClosureInput::WeightComplement: break;
  }
  return nullptr;
}

bool is_weight(ClosureInput input) { return input == ClosureInput::Weight || input == ClosureInput::WeightComplement; }

/// A texture's colour as an output gives it.
Rgb color_of(const TextureSample& s, TextureOutput output) {
  return output == TextureOutput::Alpha             ? Rgb(s.alpha)
         : output == TextureOutput::ColorAssociated ? s.associated()
                                                    : s.color;
}

/// A texture's value as a float input takes it: its alpha, or its colour's luminance.
float scalar_of(const TextureSample& s, TextureOutput output) {
  return output == TextureOutput::Alpha ? s.alpha : luminance(color_of(s, output));
}

/// The factor a weight binding scales its closure's weight by.
float weight_factor(const TextureSample& s, const TextureBinding& b) {
  const float x = scalar_of(s, b.output);
  const float f = x > 0.0f ? std::min(x, 1.0f) : 0.0f;  // NaN: 0, as Cycles' saturate
  return b.input == ClosureInput::WeightComplement ? 1.0f - f : f;
}

}  // namespace

Bsdf material_bsdf_at(const TextureSet& textures, const RenderMaterial& material, float u, float v,
                      const UvFootprint& footprint, float blur_alpha) {
  std::array<ClosureDesc, kMaxTexturedClosures> closures;
  const std::size_t n = std::min(material.closures.size(), closures.size());
  std::copy_n(material.closures.begin(), n, closures.begin());
  for (const MaterialTexture& t : material.textures) {
    if (t.closure >= n) continue;
    ClosureDesc& c = closures[t.closure];
    const TextureSample s = textures.lookup(t.binding.texture, u, v, footprint);
    if (is_weight(t.binding.input)) {
      const float f = weight_factor(s, t.binding);
      c.weight = {c.weight.r * f, c.weight.g * f, c.weight.b * f};
    } else if (t.binding.input == ClosureInput::Color || t.binding.input == ClosureInput::SubsurfaceColor) {
      const Rgb rgb = color_of(s, t.binding.output);
      Color3& dst = t.binding.input == ClosureInput::Color ? c.color : c.subsurface_color;
      dst = {rgb.x, rgb.y, rgb.z};
    } else if (float* dst = float_input(c, t.binding.input)) {
      const float value = scalar_of(s, t.binding.output);
      // Inputs with a [0, 1] range in Blender are clamped as the node clamps them.
      const bool unit = t.binding.input != ClosureInput::Specular && t.binding.input != ClosureInput::Sheen &&
                        t.binding.input != ClosureInput::Clearcoat;
      *dst = unit ? std::clamp(value, 0.0f, 1.0f) : std::max(value, 0.0f);
    }
  }
  return build_bsdf(closures.data(), n, blur_alpha);
}

SurfaceMasks pass_through_of(const ClosureDesc* closures, std::size_t count) {
  SurfaceMasks m;
  for (std::size_t i = 0; i < count; ++i) {
    const ClosureDesc& c = closures[i];
    if (c.type != ClosureType::Transparent && c.type != ClosureType::Holdout) continue;
    const Rgb part = max(Rgb(c.weight.r * c.color.r, c.weight.g * c.color.g, c.weight.b * c.color.b), Rgb(0.0f));
    (c.type == ClosureType::Transparent ? m.transparency : m.holdout) += part;
  }
  return m;
}

SurfaceMasks surface_masks_at(const TextureSet& textures, const RenderMaterial& material, float u, float v,
                              const UvFootprint& footprint) {
  SurfaceMasks masks;
  for (std::uint32_t i = 0; i < material.closures.size(); ++i) {
    const ClosureDesc& c = material.closures[i];
    if (c.type != ClosureType::Transparent && c.type != ClosureType::Holdout) continue;
    float f = 1;
    for (const MaterialTexture& t : material.textures)
      if (t.closure == i && is_weight(t.binding.input))
        f *= weight_factor(textures.lookup(t.binding.texture, u, v, footprint), t.binding);
    const Rgb part = max(Rgb(c.weight.r * c.color.r, c.weight.g * c.color.g, c.weight.b * c.color.b), Rgb(0.0f)) * f;
    (c.type == ClosureType::Transparent ? masks.transparency : masks.holdout) += part;
  }
  return masks;
}

Vec3 ensure_valid_reflection(const Vec3& ng, const Vec3& wo, const Vec3& n) {
  const Vec3 r = n * (2.0f * dot(n, wo)) - wo;
  const float threshold = std::min(0.9f * dot(ng, wo), 0.01f);
  if (dot(ng, r) >= threshold) return n;

  // In the plane of ng (z) and n (x), find n' whose reflection has dot(ng, R') = threshold:
  // 4 a z^4 - 2 b z^2 + c = 0 in z = n'.z (Cycles' derivation).
  const float n_dot_ng = dot(n, ng);
  const Vec3 x_raw = n - ng * n_dot_ng;
  const float x_len = length(x_raw);
  if (!(x_len > 1e-7f)) return ng;
  const Vec3 x = x_raw / x_len;
  const float ix = dot(wo, x), iz = dot(wo, ng);
  const float ix2 = ix * ix, iz2 = iz * iz;
  const float a = ix2 + iz2;
  if (!(a > 0)) return ng;
  const float b = std::sqrt(std::max(0.0f, ix2 * (a - threshold * threshold)));
  const float c = iz * threshold + a;
  const float fac = 0.5f / a;
  const float n1_z2 = fac * (b + c), n2_z2 = fac * (-b + c);
  bool valid1 = n1_z2 > 1e-5f && n1_z2 <= 1.0f + 1e-5f;
  bool valid2 = n2_z2 > 1e-5f && n2_z2 <= 1.0f + 1e-5f;
  float nx, nz;
  const auto root = [](float z2, float& rx, float& rz) {
    rx = std::sqrt(std::max(0.0f, 1.0f - z2));
    rz = std::sqrt(std::max(0.0f, z2));
  };
  if (valid1 && valid2) {
    float n1x, n1z, n2x, n2z;
    root(n1_z2, n1x, n1z);
    root(n2_z2, n2x, n2z);
    const float r1 = 2 * (n1x * ix + n1z * iz) * n1z - iz;
    const float r2 = 2 * (n2x * ix + n2z * iz) * n2z - iz;
    valid1 = r1 >= 1e-5f;
    valid2 = r2 >= 1e-5f;
    const bool pick1 = (valid1 && valid2) ? r1 < r2 : r1 > r2;
    nx = pick1 ? n1x : n2x;
    nz = pick1 ? n1z : n2z;
  } else if (valid1 || valid2) {
    root(valid1 ? n1_z2 : n2_z2, nx, nz);
  } else {
    return ng;
  }
  // At views within ~1e-3 of the horizon the closed form loses its digits (n' nearly
  // bisects two grazing directions) and can land below the surface after all: then ng,
  // whose reflection of wo is always above it.
  const Vec3 bent = normalize(x * nx + ng * nz);
  return dot(ng, bent * (2.0f * dot(bent, wo)) - wo) > 0 ? bent : ng;
}

float bump_shadowing_term(Vec3 n0, const Vec3& n, const Vec3& wi) {
  const float cos_ni = dot(n, wi);
  if (cos_ni < 0) n0 = -n0;
  const float denom = cos_ni * dot(n0, n);
  const float g = denom != 0 ? dot(n0, wi) / denom : 0.0f;
  if (g >= 1.0f) return 1.0f;
  if (g < 0.0f) return 0.0f;
  const float g2 = g * g;
  return -g2 * g + g2 + g;
}

Vec3 tangent_space_normal(const Vec3& n, const Vec3& t, float sign, const Rgb& color, float strength) {
  const float s = std::max(strength, 0.0f);
  const float x = (2.0f * color.x - 1.0f) * s, y = (2.0f * color.y - 1.0f) * s;
  const float z = 1.0f + s * ((2.0f * color.z - 1.0f) - 1.0f);
  const Vec3 b = cross(n, t) * sign;
  const Vec3 p = t * x + b * y + n * z;
  const float len = length(p);
  if (!(len > 0) || !std::isfinite(len)) return n;
  return p / len;
}

}  // namespace strata
