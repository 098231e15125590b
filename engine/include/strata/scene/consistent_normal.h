// Consistent normal interpolation (Reshetov, Soupikov, Mark 2010, "Consistent Normal
// Interpolation", section 3): a view-dependent shading normal n'
// whose mirror reflection of the view direction never goes below the geometric
// surface, smooth across triangles. Each smooth vertex (or split-normal corner) keeps
// one angle alpha >= the angle between its normal and its faces' normals; at a hit the
// interpolated alpha bounds the angle between the interpolated normal and the face.
// Unlike the paper's linear remapping, which bends every reflection by about alpha, n'
// equals the interpolated normal wherever the view is more than ~4 sin(alpha) above
// its horizon (as Cycles, which leaves those normals alone), and departs from it
// smoothly only nearer the horizon.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "strata/math/vec.h"

namespace strata {

/// Alphas of a smooth mesh, quantized to 16 bits and rounded up (conservative).
struct ConsistentNormalAlphas {
  std::vector<std::uint16_t> alphas;  ///< per vertex, or per corner (3 per triangle) when `per_corner`
  bool per_corner = false;            ///< some vertex has split normals (hard edges, custom normals)
  bool empty() const { return alphas.empty(); }
};

/// Precomputed once at commit from the mesh and its packed corner normals (3 per
/// triangle): alpha_i = acos(c_i) (1 + 0.03632 (1 - c_i)^2) with c_i the smallest
/// cosine between the corner's normal and the normals of the faces that share the
/// vertex and that normal. Per vertex when no vertex has two normals, else per corner.
ConsistentNormalAlphas compute_consistent_normal_alphas(const std::vector<Vec3>& positions, std::size_t vertex_count,
                                                        const std::vector<std::array<std::uint32_t, 3>>& triangles,
                                                        const std::vector<std::uint32_t>& corner_normals);

/// Radians of a quantized alpha.
float decode_consistent_alpha(std::uint16_t a);
std::uint16_t encode_consistent_alpha(float alpha);  ///< rounded up, clamped to [0, pi/2]

/// The consistent normal at a hit: unit interpolated normal `n`, unit `v` towards the
/// viewer, `ng` the unit geometric normal on the viewer's side, `alpha` the
/// interpolated alpha. The bound is raised to the local angle between n and ng where
/// the interpolated one falls short (float rounding, non-uniform instance scales), so
/// dot(ng, reflect(v, n')) >= 0 for every v above the surface.
Vec3 consistent_normal(const Vec3& n, const Vec3& v, const Vec3& ng, float alpha);

}  // namespace strata
