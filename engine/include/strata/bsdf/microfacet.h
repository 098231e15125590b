// Microfacet distributions (GGX / Trowbridge-Reitz and Beckmann, anisotropic) with
// Smith masking, and sampling of GGX's visible normals (Heitz 2018). Roughness
// alpha is Blender's roughness squared, as Cycles maps it. Masking-shadowing is
// separable, G1(wo) G1(wi), as Cycles 3.4's single-scattering GGX and Beckmann
// compute it (Multiscatter GGX: bsdf/microfacet_walk.h).
#pragma once

#include <algorithm>
#include <cmath>

#include "strata/math/vec.h"

namespace strata {

enum class MicrofacetModel { GGX, Beckmann };

struct MicrofacetDistribution {
  MicrofacetModel model = MicrofacetModel::GGX;
  float alpha_x = 0.5f, alpha_y = 0.5f;

  /// Below this alpha the lobe is treated as a perfect mirror / smooth interface.
  static constexpr float kSmoothAlpha = 1e-4f;
  bool effectively_smooth() const { return std::max(alpha_x, alpha_y) < kSmoothAlpha; }

  /// Normal distribution D(h), h in the local frame (h.z > 0).
  float D(const Vec3& h) const {
    const float cos2 = h.z * h.z;
    if (cos2 <= 0) return 0;
    const float ax = h.x / alpha_x, ay = h.y / alpha_y;
    if (model == MicrofacetModel::GGX) {
      const float t = ax * ax + ay * ay + cos2;
      return 1.0f / (kPi * alpha_x * alpha_y * t * t);
    }
    const float tan2 = (ax * ax + ay * ay) / cos2;
    return std::exp(-tan2) / (kPi * alpha_x * alpha_y * cos2 * cos2);
  }
  /// Smith's Lambda(w).
  float Lambda(const Vec3& w) const {
    const float cos2 = w.z * w.z;
    const float sin2 = std::max(0.0f, 1.0f - cos2);
    if (sin2 <= 0) return 0;
    const float alpha2 = (w.x * w.x * alpha_x * alpha_x + w.y * w.y * alpha_y * alpha_y) / sin2;
    const float tan2 = sin2 / cos2;
    if (model == MicrofacetModel::GGX) return 0.5f * (std::sqrt(1.0f + alpha2 * tan2) - 1.0f);
    const float a = 1.0f / std::sqrt(alpha2 * tan2);
    if (a >= 1.6f) return 0;
    return (1.0f - 1.259f * a + 0.396f * a * a) / (3.535f * a + 2.181f * a * a);
  }
  float G1(const Vec3& w) const { return 1.0f / (1.0f + Lambda(w)); }
  /// Separable masking-shadowing (see the top of this file).
  float G(const Vec3& wo, const Vec3& wi) const { return G1(wo) * G1(wi); }

  /// Density of the normal that sample_normal(w, ...) returns. GGX samples visible
  /// normals, G1(w) max(0, w.h) D(h) / w.z; Beckmann samples D(h) cos(theta_h).
  float normal_pdf(const Vec3& w, const Vec3& h) const {
    if (model == MicrofacetModel::Beckmann) return D(h) * std::max(0.0f, h.z);
    return G1(w) * std::max(0.0f, dot(w, h)) * D(h) / std::abs(w.z);
  }

  /// A microfacet normal for a direction w with w.z > 0.
  Vec3 sample_normal(const Vec3& w, float u1, float u2) const {
    if (model == MicrofacetModel::Beckmann) {
      float phi, alpha2;
      if (alpha_x == alpha_y) {
        phi = 2.0f * kPi * u2;
        alpha2 = alpha_x * alpha_x;
      } else {
        phi = std::atan(alpha_y / alpha_x * std::tan(2.0f * kPi * u2 + 0.5f * kPi));
        if (u2 > 0.5f) phi += kPi;
        const float c = std::cos(phi), s = std::sin(phi);
        alpha2 = 1.0f / (c * c / (alpha_x * alpha_x) + s * s / (alpha_y * alpha_y));
      }
      const float tan2 = -alpha2 * std::log(std::max(1e-30f, 1.0f - u1));
      const float cos_t = 1.0f / std::sqrt(1.0f + tan2), sin_t = std::sqrt(std::max(0.0f, 1.0f - cos_t * cos_t));
      return {sin_t * std::cos(phi), sin_t * std::sin(phi), cos_t};
    }
    // GGX visible normals (Heitz 2018): stretch, sample the projected disk, unstretch.
    const Vec3 wh = normalize(Vec3{alpha_x * w.x, alpha_y * w.y, w.z});
    const float len2 = wh.x * wh.x + wh.y * wh.y;
    const Vec3 t1 = len2 > 0 ? Vec3{-wh.y, wh.x, 0} / std::sqrt(len2) : Vec3{1, 0, 0};
    const Vec3 t2 = cross(wh, t1);
    const float r = std::sqrt(u1), phi = 2.0f * kPi * u2;
    const float p1 = r * std::cos(phi);
    const float s = 0.5f * (1.0f + wh.z);
    const float p2 = (1.0f - s) * std::sqrt(std::max(0.0f, 1.0f - p1 * p1)) + s * r * std::sin(phi);
    const Vec3 nh = t1 * p1 + t2 * p2 + wh * std::sqrt(std::max(0.0f, 1.0f - p1 * p1 - p2 * p2));
    return normalize(Vec3{alpha_x * nh.x, alpha_y * nh.y, std::max(1e-7f, nh.z)});
  }
};

/// Fresnel reflectance of a dielectric interface; cos_i > 0 on the side with index
/// 1 when eta = n_inside / n_outside > 1. Total internal reflection gives 1.
inline float fresnel_dielectric(float cos_i, float eta) {
  cos_i = std::clamp(cos_i, -1.0f, 1.0f);
  if (cos_i < 0) {
    eta = 1.0f / eta;
    cos_i = -cos_i;
  }
  const float sin2_t = (1.0f - cos_i * cos_i) / (eta * eta);
  if (sin2_t >= 1.0f) return 1.0f;
  const float cos_t = std::sqrt(std::max(0.0f, 1.0f - sin2_t));
  const float rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
  const float rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  return 0.5f * (rs * rs + rp * rp);
}

/// Refracts w (pointing away from the surface on its side) about normal n (same side
/// as w) with relative index eta = n_transmitted / n_incident; false on total
/// internal reflection.
inline bool refract(const Vec3& w, const Vec3& n, float eta, Vec3& out) {
  const float cos_i = dot(n, w);
  const float sin2_t = std::max(0.0f, 1.0f - cos_i * cos_i) / (eta * eta);
  if (sin2_t >= 1.0f) return false;
  const float cos_t = std::sqrt(1.0f - sin2_t);
  out = -w / eta + n * (cos_i / eta - cos_t);
  return true;
}

inline Vec3 reflect(const Vec3& w, const Vec3& n) { return n * (2.0f * dot(w, n)) - w; }

}  // namespace strata
