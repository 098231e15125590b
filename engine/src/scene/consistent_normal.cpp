// Consistent normal interpolation (see scene/consistent_normal.h).
#include "strata/scene/consistent_normal.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "strata/math/packed_normal.h"
#include "strata/math/triangle.h"

namespace strata {

namespace {

constexpr float kHalfPi = 1.57079632679f;
constexpr float kAlphaStep = kHalfPi / 65535.0f;
/// Added to sin(alpha) so the bound holds through the rounding of the hit's arithmetic.
constexpr float kSinMargin = 2e-4f;

float alpha_from_cosine(float c) {
  c = std::clamp(c, -1.0f, 1.0f);
  const float d = 1.0f - c;
  return std::acos(c) * (1.0f + 0.03632f * d * d);
}

}  // namespace

float decode_consistent_alpha(std::uint16_t a) { return float(a) * kAlphaStep; }

std::uint16_t encode_consistent_alpha(float alpha) {
  if (!(alpha > 0)) return 0;
  return std::uint16_t(std::min(65535.0f, std::ceil(alpha / kAlphaStep)));
}

ConsistentNormalAlphas compute_consistent_normal_alphas(const std::vector<Vec3>& positions, std::size_t vertex_count,
                                                        const std::vector<std::array<std::uint32_t, 3>>& triangles,
                                                        const std::vector<std::uint32_t>& corner_normals) {
  ConsistentNormalAlphas out;
  const std::size_t nt = triangles.size(), nc = 3 * nt;
  if (corner_normals.size() != nc || nt == 0) return out;

  std::vector<Vec3> face(nt, Vec3(0.0f));
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = triangles[t];
    // Zero for degenerate faces, which bound nothing; huge ones keep their normal.
    face[t] = triangle_normal(positions[tri[1]] - positions[tri[0]], positions[tri[2]] - positions[tri[0]]);
  }

  // Corners grouped by (vertex, normal code): the smooth fan each alpha belongs to.
  std::vector<std::uint32_t> order(nc);
  std::iota(order.begin(), order.end(), 0u);
  const auto key = [&](std::uint32_t i) {
    return (std::uint64_t(triangles[i / 3][i % 3]) << 32) | corner_normals[i];
  };
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });

  std::vector<std::uint16_t> corner_alpha(nc);
  bool split = false;
  for (std::size_t begin = 0; begin < nc;) {
    std::size_t end = begin + 1;
    while (end < nc && key(order[end]) == key(order[begin])) ++end;
    if (begin > 0 && triangles[order[begin - 1] / 3][order[begin - 1] % 3] == triangles[order[begin] / 3][order[begin] % 3])
      split = true;  // the same vertex with a second normal
    const Vec3 n = unpack_unit_vector(corner_normals[order[begin]]);
    float c = 1.0f;
    for (std::size_t j = begin; j < end; ++j) {
      const Vec3& f = face[order[j] / 3];
      if (length_squared(f) > 0) c = std::min(c, dot(n, f));
    }
    const std::uint16_t a = encode_consistent_alpha(std::min(alpha_from_cosine(c), kHalfPi));
    for (std::size_t j = begin; j < end; ++j) corner_alpha[order[j]] = a;
    begin = end;
  }

  out.per_corner = split;
  if (split) {
    out.alphas = std::move(corner_alpha);
  } else {
    out.alphas.assign(vertex_count, 0);
    for (std::size_t i = 0; i < nc; ++i) out.alphas[triangles[i / 3][i % 3]] = corner_alpha[i];
  }
  return out;
}

Vec3 consistent_normal(const Vec3& n, const Vec3& v, const Vec3& ng, float alpha) {
  const float cos_local = std::clamp(dot(n, ng), 0.0f, 1.0f);
  const float sin_local = std::sqrt(std::max(0.0f, 1.0f - cos_local * cos_local));
  const float s = std::min(1.0f, std::max(std::sin(alpha), sin_local) + kSinMargin);
  // A viewer above the surface sees n at b = v.n >= -s; its reflection is above the
  // surface when R.n = g >= s. Reshetov et al. map every b linearly, g_lin = 1 + q (b - 1)
  // with q = (1 - s) / (1 + s), which bends every reflection, at normal incidence too (a
  // lamp's image on smooth spheres grew against Cycles').
  // Here g = g_lin up to b = s, then blends smoothly (smoothstep) into g = b, reached at
  // b1 = 4 s: from there on n' = n, as in Cycles. g >= s holds for every b.
  const float b = std::max(dot(v, n), -s);
  const float b1 = std::min(1.0f, 4.0f * s);
  if (b >= b1) return n;
  const float q = (1.0f - s) / (1.0f + s);
  const float g_lin = 1.0f + q * (b - 1.0f);
  const float t = std::clamp((b - s) / std::max(b1 - s, 1e-12f), 0.0f, 1.0f);
  const float w = 1.0f - t * t * (3.0f - 2.0f * t);  // weight of g_lin
  const float g = std::min(1.0f, b + w * (g_lin - b));
  // The unit R in the plane of n and v with R.n = g, on the far side of n from v.
  const float rho = std::sqrt(std::max(0.0f, (1.0f - g) * (1.0f + g) / std::max((1.0f - b) * (1.0f + b), 1e-12f)));
  const Vec3 r = n * (g + rho * b) - v * rho;
  const Vec3 h = v + r;
  const float len = length(h);
  if (!(len > 1e-12f) || !std::isfinite(len)) return ng;
  return h / len;
}

}  // namespace strata
