// CameraDesc: the camera as Blender defines it, as the add-on exports it, and its limits.
#pragma once

#include "strata/math/matrix4.h"

namespace strata {

enum class Projection { Perspective, Orthographic };

/// The largest frame extent, shift, aperture radius and focus distance a camera may
/// have (a billion frame units or metres): beyond it a ray's squared length overflows
/// float, and Blender's own cameras stay far below it.
inline constexpr double kMaxCameraExtent = 1e9;
/// The aperture ratio's range (Blender's soft range is 0.01..2).
inline constexpr double kMinApertureRatio = 1e-3, kMaxApertureRatio = 1e3;

/// The camera as Blender defines it: looks along -Z of `camera_to_world`, +Y up.
struct CameraDesc {
  Projection projection = Projection::Perspective;
  Matrix4d camera_to_world = identity_matrix();
  /// Half extent of the full frame: for perspective at unit distance (tan of half
  /// the field of view), for orthographic in metres. Sensor fit already applied.
  double half_width = 0.5, half_height = 0.5;
  /// Shift of the frame centre, in the same units as the half extents.
  double shift_x = 0, shift_y = 0;
  double clip_start = 0.1, clip_end = 100;
  double aperture_radius = 0;   ///< 0: pinhole
  double focus_distance = 10;   ///< along the view axis (m)
  int aperture_blades = 0;      ///< 0 or < 3: round aperture
  double aperture_rotation = 0; ///< rad
  double aperture_ratio = 1;    ///< anamorphic squeeze of the aperture (x / y)
};

}  // namespace strata
