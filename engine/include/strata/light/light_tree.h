// A BVH over emitters for choosing one per shading point (Conty Estevez & Kulla 2018;
// pbrt-v4's BVHLightSampler): each node keeps the bounds of its emitters
// (light_bounds.h); a sample walks from the root to one leaf, going to each child
// with probability proportional to its importance seen from the shading point, so
// near, bright, facing emitters are chosen more often than far or turned-away ones.
// pmf() walks back from an emitter's leaf to the root through parent links and
// multiplies the same ratios, so the BSDF-hit side of MIS gets exactly the
// probability that sampling would have had.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "strata/light/light_bounds.h"

namespace strata {

/// One node in 48 bytes: box, cone axis, power, cosines quantised to 16 bits (rounded
/// down, so the stored cone still contains the true one).
struct LightTreeNode {
  float lo[3], hi[3];
  float axis[3];
  float phi;
  std::uint16_t cos_o, cos_e;
  /// Bit 31: leaf; bit 30: two-sided; low 30 bits: the emitter (leaf) or the second
  /// child (interior; the first child is the next node).
  std::uint32_t payload;
};

/// A chosen emitter and the probability of having chosen it.
struct EmitterChoice {
  std::uint32_t emitter;
  float pmf;
};

class LightTree {
 public:
  static constexpr std::uint32_t kNone = 0xffffffffu;

  LightTree() = default;
  /// `emitters[i]` is the index the tree reports for bounds[i]; empty bounds are left out.
  LightTree(std::span<const LightBounds> bounds, std::span<const std::uint32_t> emitters,
            std::uint32_t emitter_count);

  bool empty() const { return nodes_.empty(); }
  std::size_t node_count() const { return nodes_.size(); }
  /// Importance of the whole tree from p (n: the receiver's normal, or zero).
  float root_importance(const Vec3& p, const Vec3& n) const { return empty() ? 0.0f : importance(0, p, n); }
  /// One emitter chosen by descending with u in [0, 1) (none only for an empty tree).
  std::optional<EmitterChoice> sample(const Vec3& p, const Vec3& n, float u) const;
  /// The probability sample() returns `emitter` from (p, n); 0 for emitters not in the tree.
  float pmf(const Vec3& p, const Vec3& n, std::uint32_t emitter) const;
  std::size_t memory_bytes() const;

  /// Importance of node i: phi x emitter cosine bound x receiver cosine bound / d^2.
  float importance(std::uint32_t node, const Vec3& p, const Vec3& n) const;

 private:
  struct BuildItem {
    LightBounds bounds;
    std::uint32_t emitter;
  };
  std::uint32_t build(std::span<BuildItem> items, std::uint32_t parent);

  std::vector<LightTreeNode> nodes_;
  std::vector<std::uint32_t> parent_;          ///< per node; kNone at the root
  std::vector<std::uint32_t> leaf_of_emitter_; ///< per emitter index; kNone when not in the tree
};

}  // namespace strata
