// Procedural textures: Noise, Voronoi, Musgrave, Wave, Magic, Brick, Checker, Gradient, White Noise, and a texture's own mapping: what their instructions compute (see shader/nodes/node_eval.h).
#pragma once

#include "hash.h"
#include "node_eval.h"
#include "texture_brick.h"
#include "texture_checker.h"
#include "texture_gradient.h"
#include "texture_magic.h"
#include "texture_mapping.h"
#include "texture_musgrave.h"
#include "texture_noise.h"
#include "texture_voronoi.h"
#include "texture_wave.h"

namespace strata::shader {

/// `run.template operator()<N>()` for the instruction's dimension count N (1 to 4).
template <typename Run>
inline void with_dimensions(std::uint8_t dimensions, const Run& run) {
  switch (dimensions) {
    case 1: run.template operator()<1>(); break;
    case 2: run.template operator()<2>(); break;
    case 4: run.template operator()<4>(); break;
    default: run.template operator()<3>(); break;
  }
}

/// Noise: in vector, w, scale, detail, roughness, distortion; out fac, color.
/// mode: dimensions; mode2: 1 when the colour is needed.
inline void run_noise(const ShaderInstruction& ins, Vec3* r) {
  const auto& in = ins.in;
  const float scale = f(r, in[2]);
  with_dimensions(ins.mode, [&]<int N>() {
    const Point<N> p = point_of<N>(v(r, in[0]) * scale, f(r, in[1]) * scale);
    const NoiseResult n = noise_texture<N>(p, f(r, in[3]), f(r, in[4]), f(r, in[5]), ins.mode2 != 0);
    set(r, ins.out[0], n.fac);
    set(r, ins.out[1], n.color);
  });
}

/// Voronoi: in vector, w, scale, smoothness, exponent, randomness; out distance, color,
/// position, w, radius. mode: dimensions; mode2: feature | metric << 4.
inline void run_voronoi(const ShaderInstruction& ins, Vec3* r) {
  const auto& in = ins.in;
  VoronoiSettings s;
  s.feature = VoronoiFeature(ins.mode2 & 15);
  s.metric = VoronoiMetric(ins.mode2 >> 4);
  s.scale = f(r, in[2]);
  s.smoothness = f(r, in[3]);
  s.exponent = f(r, in[4]);
  s.randomness = f(r, in[5]);
  with_dimensions(ins.mode, [&]<int N>() {
    const VoronoiOutputs o = voronoi_texture<N>(point_of<N>(v(r, in[0]), f(r, in[1])), s);
    set(r, ins.out[0], o.distance);
    set(r, ins.out[1], o.color);
    set(r, ins.out[2], o.position);
    set(r, ins.out[3], o.w);
    set(r, ins.out[4], o.radius);
  });
}

/// Musgrave: in vector, w, scale, detail, dimension, lacunarity, offset, gain; out fac.
/// mode: dimensions; mode2: MusgraveType.
inline void run_musgrave(const ShaderInstruction& ins, Vec3* r) {
  const auto& in = ins.in;
  MusgraveSettings s;
  s.type = MusgraveType(ins.mode2);
  s.scale = f(r, in[2]);
  s.detail = f(r, in[3]);
  s.dimension = f(r, in[4]);
  s.lacunarity = f(r, in[5]);
  s.offset = f(r, in[6]);
  s.gain = f(r, in[7]);
  with_dimensions(ins.mode, [&]<int N>() {
    set(r, ins.out[0], musgrave_texture<N>(point_of<N>(v(r, in[0]), f(r, in[1])), s));
  });
}

/// Wave: in vector, scale, distortion, detail, detail scale, detail roughness, phase;
/// out fac, color. mode: WaveType; mode2: direction | profile << 4.
inline void run_wave(const ShaderInstruction& ins, Vec3* r) {
  const auto& in = ins.in;
  WaveSettings s;
  s.type = WaveType(ins.mode);
  s.direction = WaveDirection(ins.mode2 & 15);
  s.profile = WaveProfile(ins.mode2 >> 4);
  s.scale = f(r, in[1]);
  s.distortion = f(r, in[2]);
  s.detail = f(r, in[3]);
  s.detail_scale = f(r, in[4]);
  s.detail_roughness = f(r, in[5]);
  s.phase = f(r, in[6]);
  const float fac = wave_texture(v(r, in[0]), s);
  set(r, ins.out[0], fac);
  set(r, ins.out[1], Vec3(fac));
}

/// Brick: in vector, color1, color2, mortar, scale, mortar size, mortar smooth, bias,
/// brick width, row height; out color, fac. data: offset, squash, offset frequency,
/// squash frequency.
inline void run_brick(const ShaderInstruction& ins, const float* data, Vec3* r) {
  const auto& in = ins.in;
  BrickSettings s;
  s.offset = data[ins.data];
  s.squash = data[ins.data + 1];
  s.offset_frequency = int(data[ins.data + 2]);
  s.squash_frequency = int(data[ins.data + 3]);
  s.mortar_size = f(r, in[5]);
  s.mortar_smooth = f(r, in[6]);
  s.bias = f(r, in[7]);
  s.brick_width = f(r, in[8]);
  s.row_height = f(r, in[9]);
  const BrickPattern b = brick_pattern(v(r, in[0]) * f(r, in[4]), s);
  set(r, ins.out[0], brick_color(b, v(r, in[1]), v(r, in[2]), v(r, in[3])));
  set(r, ins.out[1], b.mortar);
}

/// White Noise: in vector, w; out value, color. mode: dimensions.
inline void run_white_noise(const ShaderInstruction& ins, Vec3* r) {
  with_dimensions(ins.mode, [&]<int N>() {
    const Point<N> p = point_of<N>(v(r, ins.in[0]), f(r, ins.in[1]));
    set(r, ins.out[0], hash_to_float(p));
    set(r, ins.out[1], hash_to_color(p));
  });
}

inline void run_texture_op(const ShaderInstruction& ins, const float* data, ShaderGlobals& g, Vec3* r) {
  (void)g;
  const auto& in = ins.in;
  switch (ins.op) {
    case ShaderOp::TexNoise: run_noise(ins, r); break;
    case ShaderOp::TexVoronoi: run_voronoi(ins, r); break;
    case ShaderOp::TexMusgrave: run_musgrave(ins, r); break;
    case ShaderOp::TexWave: run_wave(ins, r); break;
    case ShaderOp::TexMagic: {  // in vector, scale, distortion; out color, fac; mode: depth
      const Vec3 c = magic_texture(v(r, in[0]), f(r, in[1]), ins.mode, f(r, in[2]));
      set(r, ins.out[0], c);
      set(r, ins.out[1], (c.x + c.y + c.z) * (1.0f / 3.0f));
      break;
    }
    case ShaderOp::TexBrick: run_brick(ins, data, r); break;
    case ShaderOp::TexChecker: {  // in vector, color1, color2, scale; out color, fac
      const float fac = checker(v(r, in[0]) * f(r, in[3]));
      set(r, ins.out[0], fac == 1.0f ? v(r, in[1]) : v(r, in[2]));
      set(r, ins.out[1], fac);
      break;
    }
    case ShaderOp::TexGradient: {  // in vector; out fac, color; mode: GradientType
      const float x = gradient(v(r, in[0]), GradientType(ins.mode));
      const float fac = x > 0.0f ? std::min(x, 1.0f) : 0.0f;  // saturate, NaN to 0
      set(r, ins.out[0], fac);
      set(r, ins.out[1], Vec3(fac));
      break;
    }
    case ShaderOp::TexWhiteNoise: run_white_noise(ins, r); break;
    case ShaderOp::TexMapping:  // in vector; out vector; data: 3x4 matrix; mode: 1 normalises
      set(r, ins.out[0], apply_texture_mapping(data + ins.data, v(r, in[0]), ins.mode != 0));
      break;
    default: break;
  }
}

}  // namespace strata::shader
