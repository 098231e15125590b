// Bump's two offsets of the shading point, as Cycles makes them: P moved by dP along
// make_orthonormals(Ng)'s two directions (Cycles' differential_from_compact), and the
// coordinates that move with it by their own changes (ShaderGlobals' *_dx, *_dy).
#pragma once

#include "strata/shader/shader_globals.h"

namespace strata::shader::vector_ops {

/// Cycles' make_orthonormals: two unit directions perpendicular to the unit `n`.
inline void make_orthonormals(const Vec3& n, Vec3& a, Vec3& b) {
  if (n.x != n.y || n.x != n.z)
    a = Vec3(n.z - n.y, n.x - n.z, n.y - n.x);
  else
    a = Vec3(n.z - n.y, n.x + n.z, -n.y - n.x);
  a = normalize(a);
  b = cross(n, a);
}

/// The point's two differentials (Cycles' dP.dx, dP.dy).
inline void bump_differentials(const ShaderGlobals& g, Vec3& dx, Vec3& dy) {
  make_orthonormals(g.Ng, dx, dy);
  dx *= g.dP;
  dy *= g.dP;
}

/// Which offset: 0 along dx, 1 along dy.
inline void move_to_bump_offset(ShaderGlobals& g, int which) {
  Vec3 dx, dy;
  bump_differentials(g, dx, dy);
  const Vec3 dp = which == 0 ? dx : dy;
  g.P += dp;
  g.object_position += g.world_to_object.vector(dp);
  g.uv += which == 0 ? g.duv_dx : g.duv_dy;
  g.generated += which == 0 ? g.generated_dx : g.generated_dy;
  const Vec3& db = which == 0 ? g.dbary_dx : g.dbary_dy;
  g.bary_u += db.x;
  g.bary_v += db.y;
}

}  // namespace strata::shader::vector_ops
