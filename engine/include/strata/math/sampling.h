// Warps from the unit square, each with its pdf beside it, the discrete
// distribution used for light selection, and the MIS heuristic.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "strata/math/fast_trig.h"
#include "strata/math/vec.h"

namespace strata {

struct Point2 {
  float x = 0, y = 0;
};
/// Three sample dimensions drawn together (SobolSampler::triple).
struct Point3 {
  float x = 0, y = 0, z = 0;
};

/// Concentric map of Shirley & Chiu: uniform on the unit disk, pdf 1/pi.
inline Point2 sample_uniform_disk(float u1, float u2) {
  const float a = 2.0f * u1 - 1.0f, b = 2.0f * u2 - 1.0f;
  if (a == 0 && b == 0) return {0, 0};
  float r, phi;
  if (std::abs(a) > std::abs(b)) {
    r = a;
    phi = (kPi / 4) * (b / a);
  } else {
    r = b;
    phi = kPi / 2 - (kPi / 4) * (a / b);
  }
  float sin_phi, cos_phi;
  fast_sincos(phi, sin_phi, cos_phi);  // libm's sincosf was 1.5 % of a Cornell box render
  return {r * cos_phi, r * sin_phi};
}
constexpr float uniform_disk_pdf() { return kInvPi; }

/// Cosine-weighted hemisphere around +z (Malley's method): pdf cos(theta)/pi.
inline Vec3 sample_cosine_hemisphere(float u1, float u2) {
  const Point2 d = sample_uniform_disk(u1, u2);
  const float z = std::sqrt(std::max(0.0f, 1.0f - d.x * d.x - d.y * d.y));
  return {d.x, d.y, z};
}
constexpr float cosine_hemisphere_pdf(float cos_theta) { return cos_theta > 0 ? cos_theta * kInvPi : 0.0f; }

/// Uniform in the cone of directions around +z with 1 - cos(theta) <= one_minus_cos_max.
/// Parameterised by 1 - cos(theta_max) so cones of a fraction of a degree (the sun)
/// keep their precision in float.
inline Vec3 sample_uniform_cone(float u1, float u2, float one_minus_cos_max) {
  const float x = u1 * one_minus_cos_max;  // 1 - cos(theta)
  const float cos_theta = 1.0f - x;
  const float sin_theta = std::sqrt(std::max(0.0f, x * (2.0f - x)));
  const float phi = 2.0f * kPi * u2;
  return {std::cos(phi) * sin_theta, std::sin(phi) * sin_theta, cos_theta};
}
inline float uniform_cone_pdf(float one_minus_cos_max) { return 1.0f / (2.0f * kPi * one_minus_cos_max); }

/// Uniform on a triangle: barycentrics (b1, b2) of p = p0 + b1 (p1-p0) + b2 (p2-p0).
/// Pdf 1/area. Heitz's low-distortion map (2019).
inline Point2 sample_uniform_triangle(float u1, float u2) {
  float b0, b1;
  if (u1 < u2) {
    b0 = u1 / 2;
    b1 = u2 - b0;
  } else {
    b1 = u2 / 2;
    b0 = u1 - b1;
  }
  return {b1, 1.0f - b0 - b1};
}

/// Uniform on a regular polygon with `blades` corners inscribed in the unit circle,
/// rotated by `rotation`: pdf 1/area(polygon). Used for bokeh.
inline Point2 sample_regular_polygon(int blades, float rotation, float u1, float u2) {
  // Pick a triangle (centre, corner k, corner k+1) uniformly: all have equal area.
  const float scaled = u1 * float(blades);
  const int k = std::min(blades - 1, int(scaled));
  const float u1r = scaled - float(k);
  const float step = 2.0f * kPi / float(blades);
  const float a0 = rotation + step * float(k), a1 = a0 + step;
  const Point2 b = sample_uniform_triangle(u1r, u2);
  return {b.x * std::cos(a0) + b.y * std::cos(a1), b.x * std::sin(a0) + b.y * std::sin(a1)};
}

/// Power heuristic (beta = 2) written as 1/(1 + r^2) so no square can overflow.
inline float power_heuristic(float pdf_this, float pdf_other) {
  if (!(pdf_this > 0)) return 0.0f;
  const float r = pdf_other / pdf_this;
  return std::isinf(r) ? 0.0f : 1.0f / (1.0f + r * r);
}

/// A discrete distribution proportional to non-negative weights, sampled by
/// binary search of its CDF. pmf(i) = weight_i / sum.
class DiscreteDistribution {
 public:
  DiscreteDistribution() = default;
  explicit DiscreteDistribution(std::span<const double> weights) {
    cdf_.resize(weights.size() + 1);
    cdf_[0] = 0;
    double sum = 0;
    for (std::size_t i = 0; i < weights.size(); ++i) {
      sum += std::max(0.0, weights[i]);
      cdf_[i + 1] = sum;
    }
    total_ = sum;
    pmf_.resize(weights.size());
    for (std::size_t i = 0; i < weights.size(); ++i)
      pmf_[i] = sum > 0 ? float(std::max(0.0, weights[i]) / sum) : 0.0f;
    for (double& c : cdf_) c = sum > 0 ? c / sum : 0.0;
  }
  std::size_t size() const { return pmf_.size(); }
  bool empty() const { return total_ <= 0; }
  double total() const { return total_; }
  float pmf(std::size_t i) const { return pmf_[i]; }
  /// Index with cdf[i] <= u < cdf[i+1] (u in [0,1)): a zero-weight entry has an empty
  /// interval, so it is never chosen.
  /// `u_remapped` returns u rescaled to [0,1) inside the chosen entry.
  std::size_t sample(float u, float* u_remapped = nullptr) const {
    const double ud = double(u);
    auto it = std::upper_bound(cdf_.begin() + 1, cdf_.end(), ud);
    std::size_t i = std::size_t(it - cdf_.begin()) - 1;
    i = std::min(i, pmf_.size() - 1);
    if (u_remapped) {
      const double w = cdf_[i + 1] - cdf_[i];
      *u_remapped = w > 0 ? float(std::clamp((ud - cdf_[i]) / w, 0.0, double(0x1.fffffep-1f))) : 0.0f;
    }
    return i;
  }
  std::size_t memory_bytes() const { return cdf_.capacity() * sizeof(double) + pmf_.capacity() * sizeof(float); }

 private:
  std::vector<double> cdf_;
  std::vector<float> pmf_;
  double total_ = 0;
};

}  // namespace strata
