// A program's closures and emission read off its registers (see shader/shader_vm.h).
#include <algorithm>

#include "strata/shader/shader_vm.h"

namespace strata {

namespace {

/// x in [lo, hi]; NaN becomes lo, as Cycles' saturate (fmaxf, fminf) makes it.
float clamped(float x, float lo, float hi) { return x > lo ? std::min(x, hi) : lo; }

Color3 non_negative(const Vec3& c) { return {clamped(c.x, 0, 1e30f), clamped(c.y, 0, 1e30f), clamped(c.z, 0, 1e30f)}; }

/// Sets one input as the node's socket range has it (Blender clamps the [0, 1] ones).
void set_param(ClosureDesc& c, ClosureParam p, const Vec3& x) {
  const float s = x.x;
  switch (p) {
    case ClosureParam::Color: c.color = non_negative(x); break;
    case ClosureParam::SubsurfaceColor: c.subsurface_color = non_negative(x); break;
    case ClosureParam::Roughness: c.roughness = clamped(s, 0, 1); break;
    case ClosureParam::Ior: c.ior = clamped(s, 0, 1000); break;
    case ClosureParam::Anisotropic: c.anisotropic = clamped(s, -1, 1); break;
    case ClosureParam::AnisotropicRotation: c.anisotropic_rotation = s == s ? s : 0.0f; break;
    case ClosureParam::Metallic: c.metallic = clamped(s, 0, 1); break;
    case ClosureParam::Specular: c.specular = clamped(s, 0, 1e30f); break;
    case ClosureParam::SpecularTint: c.specular_tint = clamped(s, 0, 1); break;
    case ClosureParam::Sheen: c.sheen = clamped(s, 0, 1e30f); break;
    case ClosureParam::SheenTint: c.sheen_tint = clamped(s, 0, 1); break;
    case ClosureParam::Clearcoat: c.clearcoat = clamped(s, 0, 1e30f); break;
    case ClosureParam::ClearcoatRoughness: c.clearcoat_roughness = clamped(s, 0, 1); break;
    case ClosureParam::Transmission: c.transmission = clamped(s, 0, 1); break;
    case ClosureParam::TransmissionRoughness: c.transmission_roughness = clamped(s, 0, 1); break;
    case ClosureParam::Subsurface: c.subsurface = clamped(s, 0, 1); break;
    case ClosureParam::Count: break;
  }
}

}  // namespace

std::size_t closures_at(const ShaderProgram& program, const Vec3* r, ClosureDesc* out, std::size_t capacity) {
  std::size_t n = 0;
  for (const ProgramClosure& pc : program.closures) {
    if (n == capacity) break;
    ClosureDesc& c = out[n++];
    c = pc.base;
    if (pc.weight != kNoReg) c.weight = non_negative(r[pc.weight]);
    for (int i = 0; i < kClosureParamCount; ++i)
      if (pc.params[std::size_t(i)] != kNoReg) set_param(c, ClosureParam(i), r[pc.params[std::size_t(i)]]);
  }
  return n;
}

std::vector<ShaderImageRead> image_reads(const ShaderProgram& program) {
  std::vector<ShaderImageRead> reads;
  for (const ShaderInstruction& ins : program.code)
    if (ins.op == ShaderOp::TexImage)
      reads.push_back({std::uint32_t(program.data[ins.data]), program.data[ins.data + 1] != 0.0f});
  return reads;
}

Rgb emission_at(const ShaderProgram& program, const Vec3* r) {
  const Vec3& e = program.emission == kNoReg ? program.constant_emission : r[program.emission];
  return {clamped(e.x, 0, 1e30f), clamped(e.y, 0, 1e30f), clamped(e.z, 0, 1e30f)};
}

}  // namespace strata
