// The Wave Texture: bands or rings of a sine, saw or triangle profile, their phase
// distorted by fractal noise, as Cycles computes it.
#pragma once

#include <cmath>
#include <cstdint>

#include "noise_perlin.h"

namespace strata::shader {

/// Blender's Wave settings, in the order of their names (texture_nodes.cpp).
enum class WaveType : std::uint8_t { Bands, Rings };
enum class WaveDirection : std::uint8_t { X, Y, Z, Diagonal };  ///< Rings: Diagonal is Spherical
enum class WaveProfile : std::uint8_t { Sine, Saw, Triangle };

struct WaveSettings {
  WaveType type = WaveType::Bands;
  WaveDirection direction = WaveDirection::X;
  WaveProfile profile = WaveProfile::Sine;
  float scale = 5, distortion = 0, detail = 2, detail_scale = 1, detail_roughness = 0.5f, phase = 0;
};

inline float wave_coordinate(WaveType type, WaveDirection direction, const Vec3& p) {
  if (type == WaveType::Bands) {
    switch (direction) {
      case WaveDirection::X: return p.x * 20.0f;
      case WaveDirection::Y: return p.y * 20.0f;
      case WaveDirection::Z: return p.z * 20.0f;
      case WaveDirection::Diagonal: return (p.x + p.y + p.z) * 10.0f;
    }
  }
  Vec3 rp = p;  // rings about an axis: its own component dropped; spherical: none
  if (direction == WaveDirection::X) rp.x = 0.0f;
  else if (direction == WaveDirection::Y) rp.y = 0.0f;
  else if (direction == WaveDirection::Z) rp.z = 0.0f;
  return length(rp) * 20.0f;
}

inline float wave_texture(const Vec3& coord, const WaveSettings& s) {
  constexpr float kTwoPi = 6.28318530717958647692f;
  constexpr float kHalfPi = 1.57079632679489661923f;
  // Cycles nudges the point off unit coordinates, where bands would meet exactly (the
  // scaling fused into the nudge, as its compiled code does).
  const auto nudge = [&](float x) { return std::fma(x, s.scale, 0.000001f) * 0.999999f; };
  const Vec3 p(nudge(coord.x), nudge(coord.y), nudge(coord.z));
  float n = wave_coordinate(s.type, s.direction, p) + s.phase;
  if (s.distortion != 0.0f) {
    const Vec3 q = p * s.detail_scale;
    const float noise = fractal_noise<3>(Point3{q.x, q.y, q.z}, s.detail, s.detail_roughness);
    n = std::fma(s.distortion, std::fma(noise, 2.0f, -1.0f), n);  // fused, as in Cycles
  }
  switch (s.profile) {
    case WaveProfile::Sine: return 0.5f + 0.5f * std::sin(n - kHalfPi);
    case WaveProfile::Saw: n /= kTwoPi; return n - std::floor(n);
    case WaveProfile::Triangle: n /= kTwoPi; return std::fabs(n - std::floor(n + 0.5f)) * 2.0f;
  }
  return 0.0f;
}

}  // namespace strata::shader
