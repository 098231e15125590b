// The Musgrave Texture's five fractals of signed Perlin noise (from "Texturing and
// Modelling: A Procedural Approach", as Cycles writes them) in 1 to 4 dimensions:
// H is the fractal dimension, each octave's frequency `lacunarity` times the last's.
// The multiply-adds Cycles' compiled code fuses are rounded once here too (std::fma),
// so that the sums agree with Cycles' to the bit.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "noise_perlin.h"

namespace strata::shader {

/// Blender's Musgrave types, in the order of their names (texture_nodes.cpp).
enum class MusgraveType : std::uint8_t { Multifractal, RidgedMultifractal, HybridMultifractal, Fbm, HeteroTerrain };

template <int N>
inline float musgrave_fbm(Point<N> p, float H, float lacunarity, float octaves) {
  float value = 0.0f, pwr = 1.0f;
  const float pwHL = std::pow(lacunarity, -H);
  for (int i = 0; i < int(octaves); ++i) {
    value = std::fma(snoise<N>(p), pwr, value);
    pwr *= pwHL;
    p = p * lacunarity;
  }
  const float rmd = octaves - std::floor(octaves);
  if (rmd != 0.0f) value = std::fma(rmd * snoise<N>(p), pwr, value);
  return value;
}

template <int N>
inline float musgrave_multifractal(Point<N> p, float H, float lacunarity, float octaves) {
  float value = 1.0f, pwr = 1.0f;
  const float pwHL = std::pow(lacunarity, -H);
  for (int i = 0; i < int(octaves); ++i) {
    value *= std::fma(pwr, snoise<N>(p), 1.0f);
    pwr *= pwHL;
    p = p * lacunarity;
  }
  const float rmd = octaves - std::floor(octaves);
  if (rmd != 0.0f) value *= std::fma(rmd * pwr, snoise<N>(p), 1.0f);
  return value;
}

template <int N>
inline float musgrave_hetero_terrain(Point<N> p, float H, float lacunarity, float octaves, float offset) {
  const float pwHL = std::pow(lacunarity, -H);
  float pwr = pwHL;
  float value = snoise_plus<N>(p, offset);  // the first octave unscaled
  p = p * lacunarity;
  for (int i = 1; i < int(octaves); ++i) {
    value = std::fma(snoise_plus<N>(p, offset) * pwr, value, value);
    pwr *= pwHL;
    p = p * lacunarity;
  }
  const float rmd = octaves - std::floor(octaves);
  if (rmd != 0.0f) value = std::fma(rmd, snoise_plus<N>(p, offset) * pwr * value, value);
  return value;
}

template <int N>
inline float musgrave_hybrid_multifractal(Point<N> p, float H, float lacunarity, float octaves, float offset,
                                          float gain) {
  const float pwHL = std::pow(lacunarity, -H);
  float pwr = 1.0f, value = 0.0f, weight = 1.0f;
  for (int i = 0; weight > 0.001f && i < int(octaves); ++i) {
    weight = std::min(weight, 1.0f);
    const float signal = snoise_plus<N>(p, offset) * pwr;
    pwr *= pwHL;
    value = std::fma(weight, signal, value);
    weight *= gain * signal;
    p = p * lacunarity;
  }
  const float rmd = octaves - std::floor(octaves);
  if (rmd != 0.0f && weight > 0.001f) {
    weight = std::min(weight, 1.0f);
    value = std::fma(rmd * weight, snoise_plus<N>(p, offset) * pwr, value);
  }
  return value;
}

template <int N>
inline float musgrave_ridged_multifractal(Point<N> p, float H, float lacunarity, float octaves, float offset,
                                          float gain) {
  const float pwHL = std::pow(lacunarity, -H);
  float pwr = pwHL;
  float signal = offset - std::fabs(snoise<N>(p));
  signal *= signal;
  float value = signal;
  for (int i = 1; i < int(octaves); ++i) {
    p = p * lacunarity;
    const float w = signal * gain;
    const float weight = w > 0.0f ? std::min(w, 1.0f) : 0.0f;
    signal = offset - std::fabs(snoise<N>(p));
    signal *= signal;
    signal *= weight;
    value = std::fma(signal, pwr, value);
    pwr *= pwHL;
  }
  return value;
}

struct MusgraveSettings {
  MusgraveType type = MusgraveType::Fbm;
  float scale = 5, detail = 2, dimension = 2, lacunarity = 2, offset = 0, gain = 1;
};

template <int N>
inline float musgrave_texture(const Point<N>& coord, const MusgraveSettings& s) {
  const Point<N> p = coord * s.scale;
  const float H = std::max(s.dimension, 1e-5f);
  const float octaves = std::clamp(s.detail, 0.0f, 15.0f);
  const float lacunarity = std::max(s.lacunarity, 1e-5f);
  switch (s.type) {
    case MusgraveType::Multifractal: return musgrave_multifractal<N>(p, H, lacunarity, octaves);
    case MusgraveType::Fbm: return musgrave_fbm<N>(p, H, lacunarity, octaves);
    case MusgraveType::HybridMultifractal:
      return musgrave_hybrid_multifractal<N>(p, H, lacunarity, octaves, s.offset, s.gain);
    case MusgraveType::RidgedMultifractal:
      return musgrave_ridged_multifractal<N>(p, H, lacunarity, octaves, s.offset, s.gain);
    case MusgraveType::HeteroTerrain: return musgrave_hetero_terrain<N>(p, H, lacunarity, octaves, s.offset);
  }
  return 0.0f;
}

}  // namespace strata::shader
