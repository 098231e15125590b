// GGX albedo table (see bsdf/ggx_albedo.h).
#include "strata/bsdf/ggx_albedo.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "strata/bsdf/microfacet.h"

namespace strata {

namespace {

constexpr int kMu = 32, kRough = 32, kStrata = 32, kAverageSteps = 256;

struct AlbedoTable {
  // [rough][sqrt(mu)], rough = sqrt(alpha): both axes dense where E changes fastest
  // (grazing viewers, smooth surfaces).
  std::array<float, kMu * kRough> e{};
  std::array<float, kRough> average{};

  static float integrate(float mu, float alpha) {
    if (alpha <= 0) return 1.0f;
    MicrofacetDistribution d;
    d.alpha_x = d.alpha_y = alpha;
    d.height_correlated = true;
    mu = std::max(mu, 1e-3f);
    const Vec3 wo{std::sqrt(std::max(0.0f, 1.0f - mu * mu)), 0.0f, mu};
    double sum = 0;
    for (int i = 0; i < kStrata; ++i)
      for (int j = 0; j < kStrata; ++j) {
        const Vec3 h = d.sample_normal(wo, (i + 0.5f) / kStrata, (j + 0.5f) / kStrata);
        const Vec3 wi = reflect(wo, h);
        // Sampling visible normals, the weight of a reflection with F = 1 is G / G1(wo).
        if (wi.z > 0 && dot(wo, h) > 0) sum += d.G(wo, wi) / d.G1(wo);
      }
    return float(sum / (kStrata * kStrata));
  }

  AlbedoTable() {
    for (int r = 0; r < kRough; ++r) {
      const float rough = float(r) / (kRough - 1);
      for (int m = 0; m < kMu; ++m) {
        const float s = float(m) / (kMu - 1);
        e[r * kMu + m] = integrate(s * s, rough * rough);
      }
    }
    for (int r = 0; r < kRough; ++r) {
      double sum = 0;
      for (int k = 0; k < kAverageSteps; ++k) {
        const float mu = (k + 0.5f) / kAverageSteps;
        sum += row(r, mu) * mu;
      }
      average[r] = float(2.0 * sum / kAverageSteps);
    }
  }

  float row(int r, float mu) const {
    const float x = std::sqrt(std::clamp(mu, 0.0f, 1.0f)) * (kMu - 1);
    const int m = std::min(int(x), kMu - 2);
    const float t = x - m;
    return e[r * kMu + m] * (1 - t) + e[r * kMu + m + 1] * t;
  }

  /// Position on the roughness axis: (lower row, weight of the upper one).
  static std::pair<int, float> rough_axis(float alpha) {
    const float y = std::sqrt(std::clamp(alpha, 0.0f, 1.0f)) * (kRough - 1);
    const int r = std::min(int(y), kRough - 2);
    return {r, y - r};
  }
};

const AlbedoTable& table() {
  static const AlbedoTable t;
  return t;
}

}  // namespace

float ggx_albedo(float cos_theta, float alpha) {
  const AlbedoTable& t = table();
  const auto [r, w] = AlbedoTable::rough_axis(alpha);
  return t.row(r, cos_theta) * (1 - w) + t.row(r + 1, cos_theta) * w;
}

float ggx_average_albedo(float alpha) {
  const AlbedoTable& t = table();
  const auto [r, w] = AlbedoTable::rough_axis(alpha);
  return t.average[r] * (1 - w) + t.average[r + 1] * w;
}

}  // namespace strata
