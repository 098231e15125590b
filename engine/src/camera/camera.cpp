// Camera ray generation (see camera/camera.h).
#include "strata/camera/camera.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "strata/core/error.h"
#include "strata/math/sampling.h"

namespace strata {

namespace {

bool positive_finite(double v) { return std::isfinite(v) && v > 0; }

/// Rejects what would give rays Embree cannot take (huge or non-finite origins and
/// directions); the bindings reject the same values with the field's name.
void check_extents(const CameraDesc& d) {
  const auto within = [](double v) { return std::abs(v) <= kMaxCameraExtent; };
  if (!within(d.half_width) || !within(d.half_height) || !within(d.shift_x) || !within(d.shift_y))
    throw Error("camera: the frame's size or shift exceeds " + std::to_string(kMaxCameraExtent) +
                " (check focal length, orthographic scale and shift)");
  if (!within(d.aperture_radius) || (d.aperture_radius > 0 && !within(d.focus_distance)))
    throw Error("camera: the aperture radius and focus distance must be at most " + std::to_string(kMaxCameraExtent));
  if (d.aperture_radius > 0 && !(d.aperture_ratio >= kMinApertureRatio && d.aperture_ratio <= kMaxApertureRatio))
    throw Error("camera: the aperture ratio must be in [" + std::to_string(kMinApertureRatio) + ", " +
                std::to_string(kMaxApertureRatio) + "]");
  if (!std::isfinite(d.aperture_rotation)) throw Error("camera: the aperture rotation must be finite");
}

/// Where the ray from p + origin_offset along `dir` meets the plane through p with
/// normal n, relative to p; zero when it runs parallel to the plane.
Vec3 plane_offset(const Vec3& n, const Vec3& origin_offset, const Vec3& dir) {
  const float s = -dot(n, origin_offset) / dot(n, dir);
  const Vec3 offset = origin_offset + dir * s;
  return std::isfinite(offset.x) && std::isfinite(offset.y) && std::isfinite(offset.z) ? offset : Vec3(0.0f);
}

}  // namespace

Vec3d Camera::position(const CameraDesc& desc) {
  return Affined::from_matrix(desc.camera_to_world).translation();
}

Camera::Camera(const CameraDesc& d, const FilmDesc& film, const Vec3d& world_offset)
    : projection_(d.projection),
      inv_width_(1.0f / float(film.full_width)),
      inv_height_(1.0f / float(film.full_height)),
      half_width_(float(d.half_width)),
      half_height_(float(d.half_height)),
      shift_x_(float(d.shift_x)),
      shift_y_(float(d.shift_y)),
      pixel_step_x_(2.0f * half_width_ * inv_width_),
      pixel_step_y_(2.0f * half_height_ * inv_height_),
      clip_start_(float(d.clip_start)),
      clip_end_(float(d.clip_end)),
      aperture_radius_(float(d.aperture_radius)),
      // A focus closer than a micrometre would put the sharp plane at the lens itself.
      focus_distance_(std::max(float(d.focus_distance), 1e-6f)),
      blades_(d.aperture_blades >= 3 ? d.aperture_blades : 0),
      // Reduced in double: a huge rotation would round to an infinite float angle.
      blade_rotation_(float(std::remainder(d.aperture_rotation, 2 * 3.14159265358979323846))),
      inv_aperture_ratio_(d.aperture_ratio > 0 ? float(1.0 / d.aperture_ratio) : 1.0f) {
  check_extents(d);
  for (double v : d.camera_to_world)
    if (!std::isfinite(v)) throw Error("camera: its matrix has a non-finite entry");
  if (!is_affine_matrix(d.camera_to_world)) throw Error("camera: its matrix is not affine (last row not 0 0 0 1)");
  if (!positive_finite(d.half_width) || !positive_finite(d.half_height))
    throw Error("camera: the frame has zero or invalid size (check focal length, sensor and resolution)");
  if (!(d.clip_start >= 0) || !(d.clip_end > d.clip_start))
    throw Error("camera: clip end must be greater than clip start, and clip start at least 0");
  if (!(d.aperture_radius >= 0) || !std::isfinite(d.aperture_radius))
    throw Error("camera: the aperture radius must be finite and at least 0");
  if (d.aperture_radius > 0 && !positive_finite(d.focus_distance))
    throw Error("camera: depth of field needs a focus distance greater than 0");

  // Remove scale from the camera matrix, as Cycles does: a scaled camera object
  // must not scale the frame or the clipping distances.
  Affined m = Affined::from_matrix(d.camera_to_world);
  for (int c = 0; c < 3; ++c) {
    Vec3d axis = m.column(c);
    const double len = length(axis);
    if (!(len > 0)) throw Error("camera: its matrix is degenerate (zero scale)");
    axis = axis / len;
    m.m[c] = axis.x;
    m.m[4 + c] = axis.y;
    m.m[8 + c] = axis.z;
  }
  // Orthogonal unit axes (every camera but a sheared one; Blender's float matrices are
  // orthogonal to about 1e-7) keep a unit direction unit to float precision.
  orthonormal_ = std::abs(dot(m.column(0), m.column(1))) < 1e-6 && std::abs(dot(m.column(0), m.column(2))) < 1e-6 &&
                 std::abs(dot(m.column(1), m.column(2))) < 1e-6;
  m.translate(-world_offset);
  to_world_ = Affine::from(m);
  forward_ = normalize(-to_world_.column(2));
}

float Camera::ray_origin_reach() const {
  float reach = aperture_radius_ * std::max(1.0f, inv_aperture_ratio_);
  if (projection_ == Projection::Orthographic)
    reach += std::hypot(half_width_ + std::abs(shift_x_), half_height_ + std::abs(shift_y_));
  return reach;
}

PixelFootprint Camera::pixel_footprint(const Vec3& p, const Vec3& n) const {
  const Vec3 right = to_world_.column(0), up = to_world_.column(1);
  if (projection_ == Projection::Orthographic) {  // parallel rays, origins a pixel apart
    return {plane_offset(n, right * pixel_step_x_, forward_), plane_offset(n, up * pixel_step_y_, forward_)};
  }
  const Vec3 to_p = p - to_world_.translation();
  const float distance = length(to_p);
  if (!(distance > 0) || !std::isfinite(distance)) return {};
  const Vec3 d = to_p / distance;
  // The neighbouring pixels' rays run through the frame point f + step * (camera x or
  // y), f = d / (d . forward) the frame point at depth 1 of the ray through p. Behind
  // the camera (a point a bounce reached) there is no f: the image centre's rays.
  const Vec3 dx = right * pixel_step_x_, dy = up * pixel_step_y_;
  const float depth = dot(d, forward_);
  const Vec3 f = depth > 1e-3f ? d / depth : d;
  return {plane_offset(n, -to_p, f + dx), plane_offset(n, -to_p, f + dy)};
}

Ray Camera::generate_ray(float fx, float fy, float u1, float u2) const {
  // Position on the frame: [-1, 1] across the full frame, then scaled and shifted.
  const float sx = (2.0f * fx * inv_width_ - 1.0f) * half_width_ + shift_x_;
  const float sy = (2.0f * fy * inv_height_ - 1.0f) * half_height_ + shift_y_;

  Vec3 origin, dir;
  float tmin, tmax;
  if (projection_ == Projection::Orthographic) {
    origin = {sx, sy, 0};
    dir = {0, 0, -1};
    tmin = clip_start_;
    tmax = clip_end_;
  } else {
    origin = {0, 0, 0};
    // Clipping distances are depths along the view axis, not ray lengths: the ray
    // through the frame point at depth 1 is `len` long there.
    const float len = std::sqrt(sx * sx + sy * sy + 1.0f), inv_len = 1.0f / len;
    dir = {sx * inv_len, sy * inv_len, -inv_len};
    tmin = clip_start_ * len;
    tmax = clip_end_ * len;
  }

  if (aperture_radius_ > 0) {
    Point2 lens = blades_ ? sample_regular_polygon(blades_, blade_rotation_, u1, u2) : sample_uniform_disk(u1, u2);
    lens.x *= inv_aperture_ratio_;
    const Vec3 lens_point{lens.x * aperture_radius_, lens.y * aperture_radius_, 0};
    // The point every lens position sees sharp: on the focal plane, depth focus_distance.
    const float t_focus = focus_distance_ / -dir.z;
    const Vec3 focus = origin + dir * t_focus;
    const Vec3 new_origin = origin + lens_point;
    const Vec3 new_dir = normalize(focus - new_origin);
    // Keep clipping at the same depths along the view axis.
    tmin = clip_start_ / -new_dir.z;
    tmax = clip_end_ / -new_dir.z;
    origin = new_origin;
    dir = new_dir;
  }

  Ray ray;
  ray.origin = to_world_.point(origin);
  ray.direction = orthonormal_ ? to_world_.vector(dir) : normalize(to_world_.vector(dir));
  ray.tmin = tmin;
  ray.tmax = tmax;
  return ray;
}

}  // namespace strata
