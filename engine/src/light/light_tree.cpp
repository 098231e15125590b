// The light BVH (see light/light_tree.h).
#include "strata/light/light_tree.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace strata {

namespace {

constexpr std::uint32_t kLeafBit = 1u << 31, kTwoSidedBit = 1u << 30, kIndexMask = kTwoSidedBit - 1;
constexpr float kOneMinusEpsilon = 0x1.fffffep-1f;
constexpr int kBuckets = 12;

/// Rounded down by one more step, so float error in the cone union is covered too.
std::uint16_t quantize_cos_down(float c) {
  const float x = (std::clamp(c, -1.0f, 1.0f) + 1.0f) * 0.5f * 65535.0f;
  return std::uint16_t(std::clamp(int(std::floor(x)) - 1, 0, 65535));
}
float dequantize_cos(std::uint16_t q) { return float(q) * (2.0f / 65535.0f) - 1.0f; }

LightTreeNode make_node(const LightBounds& b, std::uint32_t payload) {
  LightTreeNode n{};
  for (int k = 0; k < 3; ++k) {
    n.lo[k] = b.lo[k];
    n.hi[k] = b.hi[k];
    n.axis[k] = b.axis[k];
  }
  n.phi = b.phi;
  n.cos_o = quantize_cos_down(b.cos_o);
  n.cos_e = quantize_cos_down(b.cos_e);
  n.payload = payload | (b.two_sided ? kTwoSidedBit : 0u);
  return n;
}

/// pbrt-v4's split cost: power x the solid angle the emission cone can reach x the
/// box's surface area, with boxes long along the split axis favoured (Kr).
float split_cost(const LightBounds& b, const Vec3& parent_extent, int dim) {
  if (b.empty()) return 0.0f;
  const float theta_o = std::acos(std::clamp(b.cos_o, -1.0f, 1.0f));
  const float theta_e = std::acos(std::clamp(b.cos_e, -1.0f, 1.0f));
  const float theta_w = std::min(theta_o + theta_e, kPi);
  const float sin_o = safe_sqrt(1.0f - b.cos_o * b.cos_o);
  const float m_omega = 2.0f * kPi * (1.0f - b.cos_o) +
                        0.5f * kPi * (2.0f * theta_w * sin_o - std::cos(theta_o - 2.0f * theta_w) -
                                      2.0f * theta_o * sin_o + b.cos_o);
  const Vec3 d = b.hi - b.lo;
  const float area = 2.0f * (d.x * d.y + d.y * d.z + d.z * d.x);
  const float kr = parent_extent[dim] > 0 ? max_component(parent_extent) / parent_extent[dim] : 1.0f;
  // A group of point lamps has no area: count it as a tiny box so power still matters.
  return b.phi * m_omega * kr * std::max(area, 1e-12f);
}

/// The probability of going to a child of importance `own` (of i0, i1). The parent's
/// looser bounds may reach a point its children's do not; then both are equally
/// likely (whatever is chosen sends nothing), so the pmfs still sum to one.
float child_probability(float own, float i0, float i1) {
  if (!(i0 > 0) && !(i1 > 0)) return 0.5f;
  return own / (i0 + i1);
}

}  // namespace

LightTree::LightTree(std::span<const LightBounds> bounds, std::span<const std::uint32_t> emitters,
                     std::uint32_t emitter_count) {
  leaf_of_emitter_.assign(emitter_count, kNone);
  std::vector<BuildItem> items;
  items.reserve(bounds.size());
  for (std::size_t i = 0; i < bounds.size(); ++i)
    if (!bounds[i].empty() && emitters[i] < emitter_count) items.push_back({bounds[i], emitters[i]});
  if (items.empty()) return;
  nodes_.reserve(2 * items.size() - 1);
  parent_.reserve(2 * items.size() - 1);
  build(items, kNone);
}

std::uint32_t LightTree::build(std::span<BuildItem> items, std::uint32_t parent) {
  const auto index = std::uint32_t(nodes_.size());
  nodes_.emplace_back();
  parent_.push_back(parent);
  if (items.size() == 1) {
    nodes_[index] = make_node(items[0].bounds, kLeafBit | items[0].emitter);
    leaf_of_emitter_[items[0].emitter] = index;
    return index;
  }
  LightBounds all;
  Vec3 cmin(std::numeric_limits<float>::infinity()), cmax(-std::numeric_limits<float>::infinity());
  for (const BuildItem& it : items) {
    all = union_bounds(all, it.bounds);
    cmin = min(cmin, it.bounds.centre());
    cmax = max(cmax, it.bounds.centre());
  }
  const Vec3 extent = all.hi - all.lo;

  // SAH-like bucketed split over the three axes.
  float best_cost = std::numeric_limits<float>::infinity();
  int best_dim = -1, best_bucket = -1;
  const auto bucket_of = [&](const BuildItem& it, int dim) {
    const float rel = (it.bounds.centre()[dim] - cmin[dim]) / (cmax[dim] - cmin[dim]);
    return std::clamp(int(rel * kBuckets), 0, kBuckets - 1);
  };
  for (int dim = 0; dim < 3; ++dim) {
    if (!(cmax[dim] > cmin[dim])) continue;
    std::array<LightBounds, kBuckets> buckets{};
    std::array<std::size_t, kBuckets> counts{};
    for (const BuildItem& it : items) {
      const int b = bucket_of(it, dim);
      buckets[b] = union_bounds(buckets[b], it.bounds);
      ++counts[b];
    }
    std::array<LightBounds, kBuckets> above{};  // above[i]: buckets i..end
    std::array<std::size_t, kBuckets> above_count{};
    for (int i = kBuckets - 1; i >= 0; --i) {
      above[i] = i + 1 < kBuckets ? union_bounds(buckets[i], above[i + 1]) : buckets[i];
      above_count[i] = counts[i] + (i + 1 < kBuckets ? above_count[i + 1] : 0);
    }
    LightBounds below;
    std::size_t below_count = 0;
    for (int i = 0; i + 1 < kBuckets; ++i) {
      below = union_bounds(below, buckets[i]);
      below_count += counts[i];
      if (below_count == 0 || above_count[i + 1] == 0) continue;
      const float cost = split_cost(below, extent, dim) + split_cost(above[i + 1], extent, dim);
      if (cost < best_cost) {
        best_cost = cost;
        best_dim = dim;
        best_bucket = i;
      }
    }
  }
  std::size_t mid = items.size() / 2;
  if (best_dim >= 0) {
    const auto it = std::partition(items.begin(), items.end(),
                                   [&](const BuildItem& x) { return bucket_of(x, best_dim) <= best_bucket; });
    mid = std::size_t(it - items.begin());
  }
  if (mid == 0 || mid == items.size()) mid = items.size() / 2;  // all centroids equal

  nodes_[index] = make_node(all, 0);
  build(items.subspan(0, mid), index);
  const std::uint32_t second = build(items.subspan(mid), index);
  nodes_[index].payload |= second;
  return index;
}

float LightTree::importance(std::uint32_t i, const Vec3& p, const Vec3& n) const {
  const LightTreeNode& node = nodes_[i];
  const Vec3 lo{node.lo[0], node.lo[1], node.lo[2]}, hi{node.hi[0], node.hi[1], node.hi[2]};
  const Vec3 axis{node.axis[0], node.axis[1], node.axis[2]};
  const Vec3 centre = (lo + hi) * 0.5f;
  const Vec3 to_p = p - centre;
  const float dist2 = length_squared(to_p);
  const float radius2 = 0.25f * length_squared(hi - lo);  // of the box's bounding sphere

  // Directions from p into the box lie within theta_b of the direction to its centre.
  float cos_b = -1.0f, sin_b = 0.0f;
  if (dist2 > radius2) {
    cos_b = safe_sqrt(1.0f - radius2 / dist2);
    sin_b = std::sqrt(radius2 / dist2);
  }
  // Clamp the distance to the box's size, so a point inside does not blow up.
  const float d2 = std::max({dist2, radius2, 1e-20f});
  const Vec3 wi = dist2 > 0 ? to_p / std::sqrt(dist2) : Vec3(0.0f, 0.0f, 1.0f);  // light -> p

  // The emitter cosine: the smallest angle between a normal in the cone and a
  // direction towards p, less theta_b, against the emission spread theta_e.
  float cos_w = dot(axis, wi);
  if (node.payload & kTwoSidedBit) cos_w = std::abs(cos_w);
  const float sin_w = safe_sqrt(1.0f - cos_w * cos_w);
  const float cos_o = dequantize_cos(node.cos_o), sin_o = safe_sqrt(1.0f - cos_o * cos_o);
  const float cos_x = cos_sub_clamped(sin_w, cos_w, sin_o, cos_o);
  const float sin_x = sin_sub_clamped(sin_w, cos_w, sin_o, cos_o);
  const float cos_p = cos_sub_clamped(sin_x, cos_x, sin_b, cos_b);
  if (cos_p <= dequantize_cos(node.cos_e)) return 0.0f;
  float value = node.phi * cos_p / d2;

  // The receiver cosine (both sides: transmission sees light from behind).
  if (n.x != 0 || n.y != 0 || n.z != 0) {
    const float cos_i = std::abs(dot(wi, n));
    const float sin_i = safe_sqrt(1.0f - cos_i * cos_i);
    value *= cos_sub_clamped(sin_i, cos_i, sin_b, cos_b);
  }
  return std::max(value, 0.0f);
}

std::optional<EmitterChoice> LightTree::sample(const Vec3& p, const Vec3& n, float u) const {
  if (empty()) return std::nullopt;
  std::uint32_t i = 0;
  float pmf = 1.0f;
  while (!(nodes_[i].payload & kLeafBit)) {
    const std::uint32_t c0 = i + 1, c1 = nodes_[i].payload & kIndexMask;
    const float i0 = importance(c0, p, n), i1 = importance(c1, p, n);
    const float p0 = child_probability(i0, i0, i1);
    if (u < p0) {
      i = c0;
      pmf *= p0;
      u = std::min(u / p0, kOneMinusEpsilon);
    } else {
      i = c1;
      pmf *= child_probability(i1, i0, i1);
      u = std::min((u - p0) / (1.0f - p0), kOneMinusEpsilon);
    }
  }
  return EmitterChoice{nodes_[i].payload & kIndexMask, pmf};
}

float LightTree::pmf(const Vec3& p, const Vec3& n, std::uint32_t emitter) const {
  if (emitter >= leaf_of_emitter_.size()) return 0.0f;
  std::uint32_t i = leaf_of_emitter_[emitter];
  if (i == kNone) return 0.0f;
  float pmf = 1.0f;
  for (std::uint32_t parent = parent_[i]; parent != kNone; i = parent, parent = parent_[i]) {
    const std::uint32_t c0 = parent + 1, c1 = nodes_[parent].payload & kIndexMask;
    const float i0 = importance(c0, p, n), i1 = importance(c1, p, n);
    const float own = child_probability(i == c0 ? i0 : i1, i0, i1);
    if (!(own > 0)) return 0.0f;
    pmf *= own;
  }
  return pmf;
}

std::size_t LightTree::memory_bytes() const {
  return nodes_.capacity() * sizeof(LightTreeNode) + parent_.capacity() * sizeof(std::uint32_t) +
         leaf_of_emitter_.capacity() * sizeof(std::uint32_t);
}

}  // namespace strata
