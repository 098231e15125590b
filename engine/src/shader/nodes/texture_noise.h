// The Noise Texture: fractal Perlin noise, its coordinates optionally distorted by
// noise at seeded offsets, and a colour from two more fractal sums at other offsets,
// as Cycles computes it.
#pragma once

#include <cmath>

#include "hash.h"
#include "noise_perlin.h"

namespace strata::shader {

/// Cycles' seeded offsets in [100, 200] per component, that decorrelate the noises of
/// the distortion and of the colour channels.
template <int N>
inline Point<N> random_offset(float seed) {
  Point<N> o;
  if constexpr (N == 1) {
    o[0] = std::fma(hash_to_float(Point1{seed}), 100.0f, 100.0f);  // rounded once, as in Cycles
  } else {
    for (int i = 0; i < N; ++i) o[i] = 100.0f + hash_to_float(Point2{seed, float(i)}) * 100.0f;
  }
  return o;
}

struct NoiseResult {
  float fac = 0;
  Vec3 color;
};

template <int N>
inline NoiseResult noise_texture(Point<N> p, float detail, float roughness, float distortion, bool color) {
  if (distortion != 0.0f) {
    Point<N> d;
    for (int i = 0; i < N; ++i) d[i] = snoise<N>(p + random_offset<N>(float(i)));
    // Cycles' compiled code fuses this multiply-add except in 3D.
    for (int i = 0; i < N; ++i) p[i] = N == 3 ? p[i] + d[i] * distortion : std::fma(d[i], distortion, p[i]);
  }
  NoiseResult r;
  r.fac = fractal_noise<N>(p, detail, roughness);
  if (color) {
    // The first seeds after the distortion's: N and N + 1 (1D: 1 and 2).
    const float seed = float(N == 1 ? 1 : N);
    r.color = Vec3(r.fac, fractal_noise<N>(p + random_offset<N>(seed), detail, roughness),
                   fractal_noise<N>(p + random_offset<N>(seed + 1.0f), detail, roughness));
  }
  return r;
}

}  // namespace strata::shader
