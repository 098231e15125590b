// Camera rays for Blender's perspective and orthographic cameras: sensor fit and
// shift (already folded into the description's half extents), clipping, and a thin
// lens with a round or polygonal aperture.
#pragma once

#include "strata/camera/camera_desc.h"
#include "strata/film/film_desc.h"
#include "strata/math/ray.h"
#include "strata/math/transform.h"

namespace strata {

/// How a surface point moves across one image pixel, in x and in y (world space).
struct PixelFootprint {
  Vec3 dp_dx{0.0f}, dp_dy{0.0f};
};

class Camera {
 public:
  /// `world_offset` is subtracted from world positions (camera-relative rendering).
  /// Throws strata::Error for an unusable description (zero frame, clip_end <= clip_start...).
  Camera(const CameraDesc& desc, const FilmDesc& film, const Vec3d& world_offset);

  /// The ray through the continuous full-frame position (fx, fy) in pixels from the
  /// lower-left corner of the full frame; (u1, u2) pick the point on the lens.
  Ray generate_ray(float fx, float fy, float u1, float u2) const;
  /// Depth of field: generate_ray reads (u1, u2); a pinhole camera ignores them.
  bool has_lens() const { return aperture_radius_ > 0; }

  /// pbrt-v4's approximate differentials (Camera::Approximate_dp_dxy): where the rays
  /// of the neighbouring pixels (x + 1, y + 1) meet the plane through p with normal n,
  /// for the ray through p from the lens centre, minus p. Points reached after a bounce
  /// use it too, as if the camera saw them (pbrt-v4's simple choice); those behind a
  /// perspective camera take the image centre's change of direction. Zero vectors
  /// where the neighbouring ray misses the plane (it runs parallel to it).
  PixelFootprint pixel_footprint(const Vec3& p, const Vec3& n) const;

  /// How far from the camera's position its rays may start (an orthographic frame, a lens).
  float ray_origin_reach() const;

  /// The camera's position in world space (double), used as the world offset.
  static Vec3d position(const CameraDesc& desc);
  /// Depth of a (camera-relative) point along the view axis, as Blender's Z pass.
  float view_depth(const Vec3& p) const { return dot(p - to_world_.translation(), forward_); }

 private:
  Projection projection_;
  Affine to_world_;  ///< camera -> camera-relative world, scale removed
  Vec3 forward_;     ///< unit view axis (-Z of the camera)
  bool orthonormal_ = true;  ///< to_world_ is a rotation (no shear left)
  float inv_width_, inv_height_;
  float half_width_, half_height_, shift_x_, shift_y_;
  float pixel_step_x_, pixel_step_y_;  ///< frame units per pixel (at depth 1 for perspective)
  float clip_start_, clip_end_;
  float aperture_radius_, focus_distance_;
  int blades_;
  float blade_rotation_, inv_aperture_ratio_;
};

}  // namespace strata
