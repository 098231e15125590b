// Sampling and intersection of Blender's lamps (see light/light.h).
#include "strata/light/light.h"

#include <cmath>

#include "strata/core/error.h"
#include "strata/light/light_units.h"
#include "strata/math/frame.h"
#include "strata/math/sampling.h"
#include "strata/math/spherical_rectangle.h"
#include "strata/math/transform.h"

namespace strata {

namespace {

float smoothstep01(float x) { return x * x * (3.0f - 2.0f * x); }

/// Below this disk area (m^2, radius 5.6e-16 m) a sphere light's radiance P / (4 pi^2 r^2)
/// nears float overflow: it is rendered as the point light it looks like.
constexpr float kMinSphereLightArea = 1e-30f;

}  // namespace

Light make_light(const LightDesc& d, const Vec3d& world_offset) {
  for (double v : d.light_to_world)
    if (!std::isfinite(v)) throw Error("light '" + d.name + "': its matrix has a non-finite entry");
  if (!is_affine_matrix(d.light_to_world))
    throw Error("light '" + d.name + "': its matrix is not affine (last row not 0 0 0 1)");
  const Rgb power{d.power.r, d.power.g, d.power.b};
  if (!is_finite(power)) throw Error("light '" + d.name + "': its power is not finite");
  for (const auto& [value, field] : {std::pair{d.radius, "radius"}, std::pair{d.angle, "angle"},
                                     std::pair{d.size_x, "size_x"}, std::pair{d.size_y, "size_y"},
                                     std::pair{d.spot_size, "spot_size"}, std::pair{d.spot_blend, "spot_blend"}})
    if (!std::isfinite(value)) throw Error("light '" + d.name + "': its " + field + " is not finite");

  const Affined m = Affined::from_matrix(d.light_to_world);
  Light l;
  l.type = d.type;
  l.name = d.name;
  l.visibility = d.visibility;
  l.cast_shadow = d.cast_shadow;
  l.use_mis = d.use_mis;
  l.max_bounces = d.max_bounces;
  l.is_shadow_catcher = d.is_shadow_catcher;
  l.position = Vec3(m.translation() - world_offset);
  const Vec3d minus_z = -m.column(2);
  const double mz = length(minus_z);
  if (mz > 0) l.direction = Vec3(minus_z / mz);
  // Squashed to nothing along Z: no direction to emit in, so it emits nothing (the
  // scene skips it with a warning naming it) rather than failing the render.
  if (d.type != LightType::Point && !(mz > 0)) return l;

  switch (d.type) {
    case LightType::Point:
    case LightType::Spot: {
      l.radius = std::max(0.0f, d.radius);
      // A sphere too small for float (its radiance or sampling pdf would overflow to
      // inf, inf / inf = NaN) is the point light it looks like; radius 0 is one too,
      // as in Cycles.
      if (!(kPi * l.radius * l.radius >= kMinSphereLightArea) ||
          !is_finite(light_units::point_radiance(power, l.radius)))
        l.radius = 0;
      l.emission = l.radius > 0 ? light_units::point_radiance(power, l.radius) : light_units::point_intensity(power);
      if (d.type == LightType::Spot) {
        l.cos_spot = std::cos(0.5f * std::clamp(d.spot_size, 0.0f, kPi));
        l.spot_smooth = (1.0f - l.cos_spot) * std::clamp(d.spot_blend, 0.0f, 1.0f);
      }
      break;
    }
    case LightType::Sun: {
      const double half = 0.5 * std::clamp(double(d.angle), 0.0, kPiD);
      const double s = std::sin(0.5 * half);
      l.one_minus_cos_max = float(2.0 * s * s);
      l.emission = l.one_minus_cos_max > 0 ? light_units::sun_radiance(power, float(half)) : power;
      break;
    }
    case LightType::Area: {
      const bool square = d.shape == AreaShape::Square || d.shape == AreaShape::Disk;
      l.ellipse = d.shape == AreaShape::Disk || d.shape == AreaShape::Ellipse;
      const double sx = d.size_x, sy = square ? d.size_x : d.size_y;
      l.axis_u = Vec3(m.column(0) * sx);
      l.axis_v = Vec3(m.column(1) * sy);
      const float parallelogram = length(cross(l.axis_u, l.axis_v));
      l.area = l.ellipse ? 0.25f * kPi * parallelogram : parallelogram;
      l.emission = l.area > 0 ? light_units::area_radiance(power, l.area) : Rgb(0.0f);
      // Zero area, or so small that its radiance overflows: it emits nothing the
      // renderer can represent (the scene skips it with a warning naming it).
      if (!is_finite(l.emission)) l.emission = Rgb(0.0f), l.area = 0;
      // Solid-angle sampling needs a true rectangle (a sheared parent makes a parallelogram).
      l.solid_angle_sampling = !l.ellipse && parallelogram > 0 &&
                               std::abs(dot(l.axis_u, l.axis_v)) <= 1e-4f * length(l.axis_u) * length(l.axis_v);
      if (l.solid_angle_sampling) {
        l.rectangle = RectangleFrame::make(l.position - (l.axis_u + l.axis_v) * 0.5f, l.axis_u, l.axis_v);
        const float range = Light::kSolidAngleSamplingDiagonals * length(l.axis_u + l.axis_v);
        l.solid_angle_max_distance2 = range * range;
      }
      break;
    }
  }
  return l;
}

bool Light::is_delta() const {
  switch (type) {
    case LightType::Point:
    case LightType::Spot:
      return radius <= 0;
    case LightType::Sun:
      return one_minus_cos_max <= 0;
    case LightType::Area:
      return false;
  }
  return false;
}

float Light::selection_power(float scene_radius) const {
  const float lum = luminance(emission);
  switch (type) {
    case LightType::Point:
    case LightType::Spot: {
      const float power = radius > 0 ? lum * 4.0f * kPi * kPi * radius * radius : lum * 4.0f * kPi;
      // A spot sends its power into its cone only.
      return type == LightType::Spot ? power * std::max(0.05f, 0.5f * (1.0f - cos_spot)) : power;
    }
    case LightType::Sun: {
      const float irradiance = one_minus_cos_max > 0 ? lum * kPi * one_minus_cos_max * (2.0f - one_minus_cos_max) : lum;
      return irradiance * kPi * scene_radius * scene_radius;
    }
    case LightType::Area:
      return kPi * lum * area;
  }
  return 0.0f;
}

float Light::spot_attenuation(const Vec3& light_to_point) const {
  if (type != LightType::Spot) return 1.0f;
  float a = dot(light_to_point, direction);
  if (a <= cos_spot) return 0.0f;
  const float t = a - cos_spot;
  if (spot_smooth > 0 && t < spot_smooth) a *= smoothstep01(t / spot_smooth);
  return a;
}

std::optional<SphericalRectangle> Light::subtended_from(const Vec3& p) const {
  if (!solid_angle_sampling) return std::nullopt;
  if (length_squared(p - position) > solid_angle_max_distance2) return std::nullopt;
  return SphericalRectangle::make(p, rectangle);
}

std::optional<LightSample> Light::sample(const Vec3& p, float u1, float u2) const {
  switch (type) {
    case LightType::Point:
    case LightType::Spot: {
      const Vec3 to_p = p - position;
      const float d2 = length_squared(to_p);
      if (!(d2 > 0)) return std::nullopt;
      const float d = std::sqrt(d2);
      const Vec3 n = to_p / d;  // the disk faces the shading point
      if (radius <= 0) {
        const float att = spot_attenuation(n);
        if (att <= 0) return std::nullopt;
        return LightSample{-n, d, position, emission * (att / d2), 1.0f, true};
      }
      if (d <= radius) return std::nullopt;  // inside the light's sphere
      const Frame f = Frame::from_normal(n);
      const Point2 disk = sample_uniform_disk(u1, u2);
      const Vec3 q = position + (f.t * disk.x + f.b * disk.y) * radius;
      const Vec3 to_q = q - p;
      const float dist = length(to_q);
      const Vec3 wi = to_q / dist;
      const float cos_l = -dot(n, wi);
      if (!(cos_l > 0)) return std::nullopt;
      const float att = spot_attenuation(-wi);
      if (att <= 0) return std::nullopt;
      const float pdf = dist * dist / (kPi * radius * radius * cos_l);
      // Seen from so far that its solid angle is below float resolution: sample it as
      // the point it is from here (intensity = radiance x disk area), not as 0 / inf.
      if (!std::isfinite(pdf))
        return LightSample{-n, d, position, emission * (kPi * radius * radius) * (att / d2), 1.0f, true};
      return LightSample{wi, dist, q, emission * att, pdf, false};
    }
    case LightType::Sun: {
      const Vec3 to_sun = -direction;
      if (one_minus_cos_max <= 0)
        return LightSample{to_sun, std::numeric_limits<float>::infinity(), {}, emission, 1.0f, true};
      const Vec3 local = sample_uniform_cone(u1, u2, one_minus_cos_max);
      const Vec3 wi = normalize(Frame::from_normal(to_sun).to_world(local));
      return LightSample{wi, std::numeric_limits<float>::infinity(), {}, emission, uniform_cone_pdf(one_minus_cos_max),
                         false};
    }
    case LightType::Area: {
      if (!(area > 0)) return std::nullopt;
      // One-sided: from behind the lamp's plane, or in it, no point of the lamp is seen
      // from its emitting side (every cos_l below would be <= 0). Decided before the
      // sample is built: the Cornell box's ceiling lies 1 mm behind its lamp.
      if (!(dot(p - position, direction) > 0)) return std::nullopt;
      const auto rect = subtended_from(p);
      Vec3 q, to_q;
      float d2;
      if (rect) {
        const SphericalRectangle::Offset s = rect->sample_offset(u1, u2);
        to_q = s.offset;
        d2 = s.distance2;
        q = p + to_q;
      } else {
        if (ellipse) {
          const Point2 disk = sample_uniform_disk(u1, u2);
          q = position + axis_u * (0.5f * disk.x) + axis_v * (0.5f * disk.y);
        } else {
          q = position + axis_u * (u1 - 0.5f) + axis_v * (u2 - 0.5f);
        }
        to_q = q - p;
        d2 = length_squared(to_q);
      }
      if (!(d2 > 0)) return std::nullopt;
      const float dist = std::sqrt(d2);
      const Vec3 wi = to_q / dist;
      const float cos_l = -dot(direction, wi);
      if (!(cos_l > 0)) return std::nullopt;  // one-sided: p is behind the light
      const float pdf = rect ? 1.0f / rect->solid_angle() : d2 / (area * cos_l);
      return LightSample{wi, dist, q, emission, pdf, false};
    }
  }
  return std::nullopt;
}

std::optional<LightHit> Light::intersect(const Ray& ray, float tmax) const {
  switch (type) {
    case LightType::Point:
    case LightType::Spot: {
      if (radius <= 0) return std::nullopt;
      const Vec3 to_o = ray.origin - position;
      const float d2 = length_squared(to_o);
      if (!(d2 > radius * radius)) return std::nullopt;
      const Vec3 n = to_o / std::sqrt(d2);  // the disk faces the ray origin
      const float denom = dot(ray.direction, n);
      if (!(denom < 0)) return std::nullopt;
      const float t = dot(position - ray.origin, n) / denom;
      if (!(t > ray.tmin) || !(t < tmax)) return std::nullopt;
      const Vec3 q = ray.origin + ray.direction * t;
      if (length_squared(q - position) > radius * radius) return std::nullopt;
      const float att = spot_attenuation(-ray.direction);
      if (att <= 0) return std::nullopt;
      return LightHit{t, emission * att, t * t / (kPi * radius * radius * -denom)};
    }
    case LightType::Area: {
      if (!(area > 0)) return std::nullopt;
      const float denom = dot(ray.direction, direction);
      if (!(denom < 0)) return std::nullopt;  // seen from behind: it emits nothing that way
      const float t = dot(position - ray.origin, direction) / denom;
      if (!(t > ray.tmin) || !(t < tmax)) return std::nullopt;
      const Vec3 local = ray.origin + ray.direction * t - position;
      const float a = dot(local, axis_u) / length_squared(axis_u);
      const float b = dot(local, axis_v) / length_squared(axis_v);
      const bool inside = ellipse ? (4.0f * (a * a + b * b) <= 1.0f) : (std::abs(a) <= 0.5f && std::abs(b) <= 0.5f);
      if (!inside) return std::nullopt;
      const auto rect = subtended_from(ray.origin);
      return LightHit{t, emission, rect ? 1.0f / rect->solid_angle() : t * t / (area * -denom)};
    }
    case LightType::Sun:
      return std::nullopt;
  }
  return std::nullopt;
}

std::optional<LightHit> Light::eval_distant(const Vec3& dir) const {
  if (type != LightType::Sun || one_minus_cos_max <= 0) return std::nullopt;
  // Compare sin^2 (accurate from a cross product) rather than 1 - cos, which loses
  // most of its digits for a cone of a fraction of a degree.
  const Vec3 to_sun = -direction;
  const float sin2 = length_squared(cross(dir, to_sun));
  if (!(dot(dir, to_sun) > 0) || !(sin2 <= one_minus_cos_max * (2.0f - one_minus_cos_max))) return std::nullopt;
  return LightHit{std::numeric_limits<float>::infinity(), emission, uniform_cone_pdf(one_minus_cos_max)};
}

}  // namespace strata
