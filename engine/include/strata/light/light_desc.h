// LightDesc: a Blender lamp as the add-on exports it (scene/scene_desc.h conventions).
#pragma once

#include <string>

#include "strata/core/color3.h"
#include "strata/core/ray_visibility.h"
#include "strata/math/matrix4.h"

namespace strata {

enum class LightType { Point, Spot, Sun, Area };
enum class AreaShape { Square, Rectangle, Disk, Ellipse };

/// A Blender lamp. It emits along -Z of `light_to_world`; area lights lie in its XY plane.
struct LightDesc {
  std::string name;
  LightType type = LightType::Point;
  Matrix4d light_to_world = identity_matrix();
  Color3 power{10, 10, 10};   ///< colour x energy: W (point, spot, area) or W/m^2 (sun)
  float radius = 0;           ///< point and spot: shadow_soft_size (m)
  float spot_size = 0.785398f;///< spot: full cone angle (rad)
  float spot_blend = 0.15f;   ///< spot: softness of the cone edge, 0..1
  float angle = 0;            ///< sun: angular diameter (rad)
  AreaShape shape = AreaShape::Square;
  float size_x = 1, size_y = 1;  ///< area: extent in light space (before object scale)
  /// The rays that see the lamp (Blender makes new lamps invisible to the camera); a
  /// light sample is taken only for the kinds of lobe it is visible to.
  RayVisibility visibility = kVisibleToAllRays & ~kRayCamera;
  bool cast_shadow = true;      ///< Cycles' Cast Shadow: false, its light samples trace no shadow ray
  bool use_mis = true;          ///< Cycles' Multiple Importance: false, only light samples see it
  int max_bounces = 1024;       ///< Cycles' per-light Max Bounces: no light sample after more bounces
  /// The lamp object's Shadow Catcher flag: only such lamps light the shadow catcher
  /// as it would look without the other objects (the Shadow Catcher pass's divisor).
  bool is_shadow_catcher = false;
};

}  // namespace strata
