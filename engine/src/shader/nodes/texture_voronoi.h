// The Voronoi Texture in 1 to 4 dimensions: one jittered feature point per unit cell,
// and the distance to the nearest (F1), the second nearest (F2), a smooth minimum
// (Smooth F1), the distance to the cells' edges and the radius of the largest
// sphere about the nearest point, with Cycles' hashes, scan windows and visiting order
// (which decides ties).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "hash.h"
#include "noise_point.h"

namespace strata::shader {

/// Blender's Voronoi features and distance metrics, in the order of their names
/// (texture_nodes.cpp).
enum class VoronoiFeature : std::uint8_t { F1, F2, SmoothF1, DistanceToEdge, NSphereRadius };
enum class VoronoiMetric : std::uint8_t { Euclidean, Manhattan, Chebychev, Minkowski };

template <int N>
inline float voronoi_distance(const Point<N>& a, const Point<N>& b, VoronoiMetric metric, float exponent) {
  if constexpr (N == 1) {
    return std::fabs(b[0] - a[0]);  // every metric is the same in 1D
  } else {
    switch (metric) {
      case VoronoiMetric::Euclidean: return distance(a, b);
      case VoronoiMetric::Manhattan: {
        float d = 0.0f;
        for (int i = 0; i < N; ++i) d += std::fabs(a[i] - b[i]);
        return d;
      }
      case VoronoiMetric::Chebychev: {
        // Cycles nests the max from the last component: max(|x|, max(|y|, |z|)).
        float d = std::fabs(a[N - 1] - b[N - 1]);
        for (int i = N - 2; i >= 0; --i) d = std::max(std::fabs(a[i] - b[i]), d);
        return d;
      }
      case VoronoiMetric::Minkowski: {
        float d = 0.0f;
        for (int i = 0; i < N; ++i) d += std::pow(std::fabs(a[i] - b[i]), exponent);
        return std::pow(d, 1.0f / exponent);
      }
    }
    return 0.0f;
  }
}

/// Calls `visit(offset)` for every cell offset in [-radius, radius]^N, the first
/// component fastest, as Cycles' nested loops run.
template <int N, typename Visit>
inline void for_each_cell(int radius, const Visit& visit) {
  std::array<int, N> i;
  i.fill(-radius);
  for (;;) {
    Point<N> offset;
    for (int d = 0; d < N; ++d) offset[d] = float(i[d]);
    visit(offset);
    int d = 0;
    while (d < N && i[d] == radius) i[d++] = -radius;
    if (d == N) return;
    ++i[d];
  }
}

template <int N>
struct VoronoiCells {
  Point<N> cell, local;  ///< the cell holding the point, and the point within it
  float randomness;
  explicit VoronoiCells(const Point<N>& coord, float randomness_) : randomness(randomness_) {
    cell = floor<N>(coord);
    local = coord - cell;
  }
  /// The feature point of the cell at `offset`, relative to this cell (its multiply-add
  /// rounded once, as Cycles' compiled code fuses it).
  Point<N> feature_point(const Point<N>& offset) const {
    const Point<N> h = hash_to_point(cell + offset);
    Point<N> p;
    for (std::size_t i = 0; i < std::size_t(N); ++i)
      p[i] = std::fma(h[i], randomness, offset[i]);
    return p;
  }
};

template <int N>
struct VoronoiResult {
  float distance = 0, radius = 0;
  Vec3 color;
  Point<N> position{};
};

template <int N>
inline VoronoiResult<N> voronoi_f1(const VoronoiCells<N>& c, VoronoiMetric metric, float exponent) {
  float min_distance = 8.0f;
  Point<N> target_offset{}, target_position{};
  for_each_cell<N>(1, [&](const Point<N>& offset) {
    const Point<N> p = c.feature_point(offset);
    const float d = voronoi_distance<N>(p, c.local, metric, exponent);
    if (d < min_distance) {
      target_offset = offset;
      min_distance = d;
      target_position = p;
    }
  });
  return {min_distance, 0.0f, hash_to_color(c.cell + target_offset), target_position + c.cell};
}

template <int N>
inline VoronoiResult<N> voronoi_f2(const VoronoiCells<N>& c, VoronoiMetric metric, float exponent) {
  float distance_f1 = 8.0f, distance_f2 = 8.0f;
  Point<N> offset_f1{}, position_f1{}, offset_f2{}, position_f2{};
  for_each_cell<N>(1, [&](const Point<N>& offset) {
    const Point<N> p = c.feature_point(offset);
    const float d = voronoi_distance<N>(p, c.local, metric, exponent);
    if (d < distance_f1) {
      distance_f2 = distance_f1;
      distance_f1 = d;
      offset_f2 = offset_f1;
      offset_f1 = offset;
      position_f2 = position_f1;
      position_f1 = p;
    } else if (d < distance_f2) {
      distance_f2 = d;
      offset_f2 = offset;
      position_f2 = p;
    }
  });
  return {distance_f2, 0.0f, hash_to_color(c.cell + offset_f2), position_f2 + c.cell};
}

inline float smoothstep01(float x) {
  if (x < 0.0f) return 0.0f;
  if (x >= 1.0f) return 1.0f;
  return std::fma(-2.0f, x, 3.0f) * (x * x);
}

/// a + t (b - a) - c, rounded as Cycles' compiled code rounds it.
inline float mix_minus(float a, float b, float t, float c) { return std::fma(t, b - a, a) - c; }

/// A smooth minimum over the 5^N nearest cells, blending colour and position alike.
template <int N>
inline VoronoiResult<N> voronoi_smooth_f1(const VoronoiCells<N>& c, VoronoiMetric metric, float exponent,
                                          float smoothness) {
  float smooth_distance = 8.0f;
  Vec3 smooth_color(0.0f);
  Point<N> smooth_position{};
  const float color_correction_scale = std::fma(3.0f, smoothness, 1.0f);
  for_each_cell<N>(2, [&](const Point<N>& offset) {
    const Point<N> p = c.feature_point(offset);
    const float d = voronoi_distance<N>(p, c.local, metric, exponent);
    const float h = smoothstep01(0.5f + 0.5f * (smooth_distance - d) / smoothness);
    float correction = smoothness * h * (1.0f - h);
    smooth_distance = mix_minus(smooth_distance, d, h, correction);
    correction /= color_correction_scale;
    const Vec3 cell_color = hash_to_color(c.cell + offset);
    for (int i = 0; i < 3; ++i) smooth_color[i] = mix_minus(smooth_color[i], cell_color[i], h, correction);
    for (std::size_t i = 0; i < std::size_t(N); ++i)
      smooth_position[i] = mix_minus(smooth_position[i], p[i], h, correction);
  });
  return {smooth_distance, 0.0f, smooth_color, c.cell + smooth_position};
}

template <int N>
inline float voronoi_distance_to_edge(const VoronoiCells<N>& c) {
  if constexpr (N == 1) {
    // Cycles' compiled code fuses the middle point's product into both sums.
    const float mid_hash = hash_to_float(c.cell), left = c.feature_point({-1.0f})[0];
    const float right = c.feature_point({1.0f})[0];
    const float to_mid_left = std::fabs(std::fma(mid_hash, c.randomness, left) / 2.0f - c.local[0]);
    const float to_mid_right = std::fabs(std::fma(mid_hash, c.randomness, right) / 2.0f - c.local[0]);
    return std::min(to_mid_left, to_mid_right);
  } else {
    Point<N> to_closest{};
    float min_distance = 8.0f;
    for_each_cell<N>(1, [&](const Point<N>& offset) {
      const Point<N> to_point = c.feature_point(offset) - c.local;
      const float d = dot(to_point, to_point);
      if (d < min_distance) {
        min_distance = d;
        to_closest = to_point;
      }
    });
    min_distance = 8.0f;
    for_each_cell<N>(1, [&](const Point<N>& offset) {
      const Point<N> to_point = c.feature_point(offset) - c.local;
      const Point<N> perpendicular = to_point - to_closest;
      if (dot(perpendicular, perpendicular) > 0.0001f)
        min_distance = std::min(min_distance, dot((to_closest + to_point) / 2.0f, normalize(perpendicular)));
    });
    return min_distance;
  }
}

/// Half the distance from the nearest feature point to the one nearest to it.
template <int N>
inline float voronoi_n_sphere_radius(const VoronoiCells<N>& c) {
  const auto dist = [](const Point<N>& a, const Point<N>& b) {
    if constexpr (N == 1) return std::fabs(a[0] - b[0]);
    else return distance(a, b);
  };
  Point<N> closest{}, closest_offset{};
  float min_distance = 8.0f;
  for_each_cell<N>(1, [&](const Point<N>& offset) {
    const Point<N> p = c.feature_point(offset);
    const float d = dist(p, c.local);
    if (d < min_distance) {
      min_distance = d;
      closest = p;
      closest_offset = offset;
    }
  });
  min_distance = 8.0f;
  Point<N> closest_to_closest{};
  for_each_cell<N>(1, [&](const Point<N>& offset) {
    if (offset == Point<N>{}) return;
    const Point<N> o = offset + closest_offset;
    const Point<N> p = c.feature_point(o);
    const float d = dist(closest, p);
    if (d < min_distance) {
      min_distance = d;
      closest_to_closest = p;
    }
  });
  return dist(closest_to_closest, closest) / 2.0f;
}

struct VoronoiSettings {
  VoronoiFeature feature = VoronoiFeature::F1;
  VoronoiMetric metric = VoronoiMetric::Euclidean;
  float scale = 5, smoothness = 1, exponent = 0.5f, randomness = 1;
};

/// The node's outputs in its own units: Position and W divided by the scale again.
struct VoronoiOutputs {
  float distance = 0, w = 0, radius = 0;
  Vec3 color, position;
};

template <int N>
inline VoronoiOutputs voronoi_texture(const Point<N>& coord, const VoronoiSettings& s) {
  const VoronoiCells<N> cells(coord * s.scale, std::clamp(s.randomness, 0.0f, 1.0f));
  const float smoothness = std::clamp(s.smoothness / 2.0f, 0.0f, 0.5f);
  VoronoiResult<N> r;
  switch (s.feature) {
    case VoronoiFeature::F1: r = voronoi_f1<N>(cells, s.metric, s.exponent); break;
    case VoronoiFeature::F2: r = voronoi_f2<N>(cells, s.metric, s.exponent); break;
    case VoronoiFeature::SmoothF1: r = voronoi_smooth_f1<N>(cells, s.metric, s.exponent, smoothness); break;
    case VoronoiFeature::DistanceToEdge: r.distance = voronoi_distance_to_edge<N>(cells); break;
    case VoronoiFeature::NSphereRadius: r.radius = voronoi_n_sphere_radius<N>(cells); break;
  }
  VoronoiOutputs out;
  out.distance = r.distance;
  out.radius = r.radius;
  out.color = r.color;
  const Point<N> position = s.scale != 0.0f ? r.position / s.scale : Point<N>{};
  if constexpr (N == 1) out.w = position[0];
  else out.position = vector_of<N>(position);
  if constexpr (N == 4) out.w = position[3];
  return out;
}

}  // namespace strata::shader
