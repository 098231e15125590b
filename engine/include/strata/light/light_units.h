// Blender's light power to radiance, as Cycles 3.4 converts it (intern/cycles
// scene/light.cpp and kernel/light/*.h). Strength = colour x energy.
//   point / spot, radius r > 0: radiance  P / (4 pi * pi r^2)   (a disk of radius r)
//   point / spot, r = 0:        intensity P / (4 pi)  W/sr
//   area (one-sided):           radiance  P / (4 A), A = its area including object scale
//   sun, angle > 0:             radiance  E / (pi sin^2(angle/2)), so irradiance is E
//   sun, angle = 0:             irradiance E
#pragma once

#include <cmath>

#include "strata/math/vec.h"

namespace strata::light_units {

inline Rgb point_radiance(const Rgb& power, float radius) {
  return power * (1.0f / (4.0f * kPi * kPi * radius * radius));
}
inline Rgb point_intensity(const Rgb& power) { return power * (1.0f / (4.0f * kPi)); }
inline Rgb area_radiance(const Rgb& power, float area) { return power * (1.0f / (4.0f * area)); }
inline Rgb sun_radiance(const Rgb& irradiance, float half_angle) {
  const float s = std::sin(half_angle);
  return irradiance * (1.0f / (kPi * s * s));
}
inline float area_of_shape(float size_u, float size_v, bool ellipse) {
  return ellipse ? kPi * 0.25f * size_u * size_v : size_u * size_v;
}

}  // namespace strata::light_units
