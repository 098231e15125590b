// Blender's lamps at render time: point and spot (a sphere of radius r, sampled as
// the disk that faces the shading point, as Cycles does), sun (a cone of directions)
// and area (rectangle or ellipse, one-sided). Power is converted to radiance exactly
// as Cycles 3.4 converts it (light_units.h), so both engines agree in brightness.
#pragma once

#include <optional>

#include "strata/math/ray.h"
#include "strata/math/spherical_rectangle.h"
#include "strata/math/vec.h"
#include "strata/light/light_desc.h"

namespace strata {

/// A sampled point on a light, seen from a shading point.
struct LightSample {
  Vec3 wi;          ///< unit direction from the shading point towards the light
  float distance;   ///< to the sampled point; infinite for the sun
  Vec3 point;       ///< the sampled point (unused for the sun)
  Rgb radiance;     ///< arriving radiance; for delta lights intensity / distance^2
  float pdf;        ///< solid angle pdf of wi (not including light selection); 1 for delta
  bool is_delta;
};

/// A ray's crossing of a light's emitting surface.
struct LightHit {
  float t;
  Rgb radiance;
  float pdf;  ///< solid angle pdf that sample() would give this direction
};

struct Light {
  /// A rectangular lamp is sampled by solid angle up to this many diagonals from its
  /// centre and by area beyond. Far away both pdfs are nearly alike across the lamp,
  /// and area sampling costs no roots (the distance was chosen on the Cornell box's
  /// time for equal error).
  static constexpr float kSolidAngleSamplingDiagonals = 2.0f;

  LightType type = LightType::Point;
  Vec3 position;      ///< camera-relative; area: centre
  Vec3 direction;     ///< unit; spot axis / sun direction of travel / area normal (emitting side)
  Vec3 axis_u, axis_v;///< area: full edge vectors (include object scale)
  bool ellipse = false;
  bool solid_angle_sampling = false;  ///< area: a rectangle with orthogonal edges
  RectangleFrame rectangle;  ///< area, solid-angle sampling: the lamp's frame (built once)
  float solid_angle_max_distance2 = 0;  ///< area: squared distance beyond which it is area-sampled
  float radius = 0;   ///< point, spot
  float area = 0;     ///< area: emitting surface
  float cos_spot = -1, spot_smooth = 0;  ///< spot: cos(size/2), (1 - cos) * blend
  float one_minus_cos_max = 0;  ///< sun: 1 - cos(half angle), 0 for a delta sun
  Rgb emission;       ///< radiance of the surface, or intensity (W/sr) / irradiance for delta
  std::string name;
  // Cycles' per-lamp settings (light/light_desc.h LightDesc).
  RayVisibility visibility = kVisibleToAllRays & ~kRayCamera;
  bool cast_shadow = true;
  bool use_mis = true;
  int max_bounces = 1024;
  bool is_shadow_catcher = false;

  bool is_delta() const;
  /// Can a BSDF ray hit it (it has a surface or a solid angle)?
  bool is_intersectable() const { return !is_delta(); }
  /// Flux estimate for light selection (W, luminance).
  float selection_power(float scene_radius) const;

  std::optional<LightSample> sample(const Vec3& p, float u1, float u2) const;
  /// Where `ray` crosses the light before `tmax` (area, point/spot disk); not for the sun.
  std::optional<LightHit> intersect(const Ray& ray, float tmax) const;
  /// For a direction escaping to infinity: the sun's radiance and pdf if inside its cone.
  std::optional<LightHit> eval_distant(const Vec3& direction) const;

 private:
  float spot_attenuation(const Vec3& light_to_point) const;
  /// The spherical rectangle this lamp subtends from p, when solid-angle sampling applies.
  std::optional<SphericalRectangle> subtended_from(const Vec3& p) const;
};

/// Converts a Blender lamp into render-time form; `world_offset` is subtracted from
/// positions. Throws strata::Error for non-finite values.
Light make_light(const LightDesc& desc, const Vec3d& world_offset);

}  // namespace strata
