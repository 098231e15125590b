// Choosing an emitter, by light tree or by power (see light/light_sampler.h).
#include "strata/light/light_sampler.h"

#include <cmath>

#include "strata/light/light_bounds.h"
#include "strata/math/triangle.h"

namespace strata {

namespace {

constexpr float kOneMinusEpsilon = 0x1.fffffep-1f;

/// A sun's importance beside the tree's: its irradiance (times pi, the scale lamps'
/// power has in the tree) times a bound on the receiver cosine over its cone.
float sun_importance(const Light& sun, const Vec3& n) {
  float value = sun.selection_power(1.0f);
  if (n.x != 0 || n.y != 0 || n.z != 0) {
    const float cos_i = std::abs(dot(n, -sun.direction)), sin_i = safe_sqrt(1.0f - cos_i * cos_i);
    const float cos_b = 1.0f - sun.one_minus_cos_max, sin_b = safe_sqrt(1.0f - cos_b * cos_b);
    value *= cos_sub_clamped(sin_i, cos_i, sin_b, cos_b);
  }
  return std::max(value, 0.0f);
}

}  // namespace

LightSampler::LightSampler(std::vector<Light> lights, std::vector<EmissiveTriangle> triangles, float scene_radius,
                           LightSampling mode)
    : lights_(std::move(lights)), triangles_(std::move(triangles)) {
  std::vector<double> weights;
  weights.reserve(lights_.size() + triangles_.size());
  std::size_t tree_candidates = triangles_.size();
  for (std::uint32_t i = 0; i < lights_.size(); ++i) {
    const Light& l = lights_[i];
    weights.push_back(std::max(0.0, double(l.selection_power(scene_radius))));
    if (weights.back() <= 0) continue;
    if (l.type == LightType::Sun) {
      if (!l.is_delta()) distant_.push_back(i);
      suns_.push_back(i);
    } else {
      ++tree_candidates;
      if (l.is_intersectable()) intersectable_.push_back(i);
    }
  }
  lamp_bvh_ = LampBvh(lights_, intersectable_);
  for (const EmissiveTriangle& t : triangles_) weights.push_back(emissive_triangle_power(t.radiance, t.area));
  distribution_ = DiscreteDistribution(weights);
  total_power_ = distribution_.total();

  if (mode == LightSampling::Tree && tree_candidates >= kTreeMinEmitters) {
    std::vector<LightBounds> bounds;
    std::vector<std::uint32_t> ids;
    bounds.reserve(tree_candidates);
    ids.reserve(tree_candidates);
    for (std::uint32_t i = 0; i < lights_.size(); ++i) {
      if (lights_[i].type == LightType::Sun || weights[i] <= 0) continue;
      bounds.push_back(light_bounds(lights_[i]));
      ids.push_back(i);
    }
    for (std::uint32_t t = 0; t < triangles_.size(); ++t) {
      bounds.push_back(triangle_bounds(triangles_[t]));
      ids.push_back(std::uint32_t(lights_.size()) + t);
    }
    tree_ = LightTree(bounds, ids, emitter_count());
    distribution_ = DiscreteDistribution();  // the tree replaces it
  } else {
    suns_.clear();
  }
}

float LightSampler::top_importances(const Vec3& p, const Vec3& n, float* sun_sum) const {
  float suns = 0;
  for (std::uint32_t s : suns_) suns += sun_importance(lights_[s], n);
  *sun_sum = suns;
  return tree_.root_importance(p, n) + suns;
}

std::optional<EmitterChoice> LightSampler::choose(const Vec3& p, const Vec3& n, float u) const {
  if (!uses_tree()) {
    const auto index = std::uint32_t(distribution_.sample(u));
    return EmitterChoice{index, distribution_.pmf(index)};
  }
  float suns = 0;
  const float total = top_importances(p, n, &suns);
  if (!(total > 0)) return std::nullopt;
  const float root = total - suns, x = u * total;
  if (x < root) {
    const auto t = tree_.sample(p, n, std::min(x / root, kOneMinusEpsilon));
    if (!t) return std::nullopt;
    return EmitterChoice{t->emitter, root / total * t->pmf};
  }
  // A sun, by importance; rounding past the last one falls back to the last that has any.
  float acc = root;
  std::optional<EmitterChoice> last;
  for (std::uint32_t s : suns_) {
    const float w = sun_importance(lights_[s], n);
    if (!(w > 0)) continue;
    last = EmitterChoice{s, w / total};
    if (x < acc + w) return last;
    acc += w;
  }
  return last;
}

float LightSampler::pmf(const Vec3& p, const Vec3& n, std::uint32_t emitter) const {
  if (!uses_tree()) return emitter < distribution_.size() ? distribution_.pmf(emitter) : 0.0f;
  float suns = 0;
  const float total = top_importances(p, n, &suns);
  if (!(total > 0)) return 0.0f;
  if (emitter < lights_.size() && lights_[emitter].type == LightType::Sun) {
    for (std::uint32_t s : suns_)
      if (s == emitter) return sun_importance(lights_[s], n) / total;
    return 0.0f;
  }
  return (total - suns) / total * tree_.pmf(p, n, emitter);
}

std::optional<EmitterSample> LightSampler::sample(const Vec3& p, const Vec3& n, float u_select, float u1,
                                                  float u2) const {
  if (empty()) return std::nullopt;
  const auto chosen = choose(p, n, u_select);
  if (!chosen || !(chosen->pmf > 0)) return std::nullopt;
  const std::uint32_t index = chosen->emitter;
  const float pmf = chosen->pmf;
  if (index < lights_.size()) {
    auto s = lights_[index].sample(p, u1, u2);
    if (!s) return std::nullopt;
    s->pdf *= pmf;
    return EmitterSample{*s, index};
  }
  const EmissiveTriangle& tri = triangle_of(index);
  const Point2 b = sample_uniform_triangle(u1, u2);
  const Vec3 q = tri.p0 + tri.e1 * b.x + tri.e2 * b.y;
  const Vec3 to_q = q - p;
  const float d2 = length_squared(to_q);
  if (!(d2 > 0)) return std::nullopt;
  const float dist = std::sqrt(d2);
  const Vec3 wi = to_q / dist;
  const Vec3 tn = triangle_normal(tri.e1, tri.e2);
  const float cos_l = std::abs(dot(tn, wi));
  if (!(cos_l > 0)) return std::nullopt;
  LightSample s{wi, dist, q, tri.radiance, pmf * d2 / (tri.area * cos_l), false};
  return EmitterSample{s, index, b.x, b.y};
}

std::size_t LightSampler::memory_bytes() const {
  return lights_.capacity() * sizeof(Light) + triangles_.capacity() * sizeof(EmissiveTriangle) +
         distribution_.memory_bytes() + tree_.memory_bytes() + suns_.capacity() * sizeof(std::uint32_t) +
         lamp_bvh_.memory_bytes();
}

}  // namespace strata
