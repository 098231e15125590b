// Power-proportional selection among lamps and emissive triangles (see
// light/light_sampler.h).
#include "strata/light/light_sampler.h"

#include <cmath>

namespace strata {

LightSampler::LightSampler(std::vector<Light> lights, std::vector<EmissiveTriangle> triangles, float scene_radius)
    : lights_(std::move(lights)), triangles_(std::move(triangles)) {
  std::vector<double> weights;
  weights.reserve(lights_.size() + triangles_.size());
  for (std::uint32_t i = 0; i < lights_.size(); ++i) {
    const Light& l = lights_[i];
    weights.push_back(std::max(0.0, double(l.selection_power(scene_radius))));
    if (weights.back() <= 0) continue;
    if (l.type == LightType::Sun) {
      if (!l.is_delta()) distant_.push_back(i);
    } else if (l.is_intersectable()) {
      intersectable_.push_back(i);
    }
  }
  for (const EmissiveTriangle& t : triangles_) weights.push_back(emissive_triangle_power(t.radiance, t.area));
  distribution_ = DiscreteDistribution(weights);
}

float LightSampler::triangle_pmf(const Rgb& radiance, float area) const {
  return distribution_.empty() ? 0.0f : float(emissive_triangle_power(radiance, area) / distribution_.total());
}

std::optional<EmitterSample> LightSampler::sample(const Vec3& p, float u_select, float u1, float u2) const {
  if (distribution_.empty()) return std::nullopt;
  const auto index = std::uint32_t(distribution_.sample(u_select));
  const float pmf = distribution_.pmf(index);
  if (index < lights_.size()) {
    auto s = lights_[index].sample(p, u1, u2);
    if (!s) return std::nullopt;
    s->pdf *= pmf;
    return EmitterSample{*s, index};
  }
  const EmissiveTriangle& tri = triangles_[index - lights_.size()];
  const Point2 b = sample_uniform_triangle(u1, u2);
  const Vec3 q = tri.p0 + tri.e1 * b.x + tri.e2 * b.y;
  const Vec3 to_q = q - p;
  const float d2 = length_squared(to_q);
  if (!(d2 > 0)) return std::nullopt;
  const float dist = std::sqrt(d2);
  const Vec3 wi = to_q / dist;
  const Vec3 n = normalize(cross(tri.e1, tri.e2));
  const float cos_l = std::abs(dot(n, wi));
  if (!(cos_l > 0)) return std::nullopt;
  LightSample s{wi, dist, q, tri.radiance, pmf * d2 / (tri.area * cos_l), false};
  return EmitterSample{s, index};
}

std::size_t LightSampler::memory_bytes() const {
  return lights_.capacity() * sizeof(Light) + triangles_.capacity() * sizeof(EmissiveTriangle) +
         distribution_.memory_bytes();
}

}  // namespace strata
