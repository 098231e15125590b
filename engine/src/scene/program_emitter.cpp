// Programmed emitters (see scene/program_emitter.h).
#include "strata/scene/program_emitter.h"

#include <atomic>
#include <cmath>
#include <cstddef>
#include <limits>

#include "strata/math/triangle.h"
#include "strata/scene/program_shading.h"

namespace strata {

namespace {

std::atomic<bool> program_emitters{true};

/// Where the estimate looks: the centroid and a point towards each corner.
constexpr float kEstimatePoints[4][2] = {
    {1.0f / 3.0f, 1.0f / 3.0f}, {2.0f / 3.0f, 1.0f / 6.0f}, {1.0f / 6.0f, 2.0f / 3.0f}, {1.0f / 6.0f, 1.0f / 6.0f}};

/// Below this share of its object's mean, a triangle's estimate is raised to it.
constexpr float kEstimateFloor = 0.1f;

/// The triangle's emission averaged over the estimate points, seen straight on from
/// either side (a program may emit on one side only); non-finite values are left out.
Rgb mean_emission(const RenderScene& scene, const EmissiveTriangle& tri) {
  const Vec3 n = triangle_normal(tri.e1, tri.e2);
  const ShaderGlobals depths;  // a camera ray's
  Rgb sum(0.0f);
  for (const auto& b : kEstimatePoints) {
    const Vec3 q = tri.p0 + tri.e1 * b[0] + tri.e2 * b[1];
    for (const Vec3& side : {n, -n}) {
      const Ray ray{q + side, -side, 0.0f, std::numeric_limits<float>::infinity()};
      const Hit hit{1.0f, b[0], b[1], tri.instance, tri.primitive};
      const Rgb e = program_emission_at(scene, ray, hit, depths);
      if (is_finite(e)) sum += e;
    }
  }
  const Rgb mean = sum * (1.0f / float(2 * std::size(kEstimatePoints)));
  return is_finite(mean) ? mean : Rgb(0.0f);
}

/// Raises the estimates of one object's programmed emitters (in [first, last)) to the floor.
void raise_to_floor(std::vector<EmissiveTriangle>& emitters, std::size_t first, std::size_t last) {
  double power = 0, area = 0;
  for (std::size_t i = first; i < last; ++i) {
    if (!emitters[i].programmed) continue;
    power += double(luminance(emitters[i].radiance)) * double(emitters[i].area);
    area += double(emitters[i].area);
  }
  const double mean = area > 0 ? power / area : 0.0;
  const float floor = mean > 0 && std::isfinite(mean) ? float(kEstimateFloor * mean) : 1.0f;
  for (std::size_t i = first; i < last; ++i)
    if (emitters[i].programmed && !(luminance(emitters[i].radiance) >= floor)) emitters[i].radiance = Rgb(floor);
}

}  // namespace

void set_program_emitters(bool enabled) { program_emitters = enabled; }
bool program_emitters_enabled() { return program_emitters; }

ShaderGlobals emitter_globals_at(const RenderScene& scene, const Ray& ray, const Hit& hit, const SurfacePoint& sp) {
  ShaderGlobals g = shader_globals_at(scene, ray, hit, sp);
  g.dP = 0;
  g.duv_dx = Vec3(0.0f);
  g.duv_dy = Vec3(0.0f);
  g.uv_footprint = UvFootprint{};
  g.path_flags = 0;
  return g;
}

Rgb program_emission_at(const RenderScene& scene, const Ray& ray, const Hit& hit, const ShaderGlobals& depths) {
  const SurfacePoint sp = make_surface_point<true>(scene, ray, hit);
  ShaderGlobals g = emitter_globals_at(scene, ray, hit, sp);
  g.ray_depth = depths.ray_depth;
  g.diffuse_depth = depths.diffuse_depth;
  g.glossy_depth = depths.glossy_depth;
  g.transmission_depth = depths.transmission_depth;
  g.transparent_depth = depths.transparent_depth;
  ProgramShading shaded;
  run_material_program(*sp.material->program, g, shaded);
  return shaded.emission;
}

void estimate_programmed_radiance(const RenderScene& scene, std::vector<EmissiveTriangle>& emitters) {
  bool any = false;
  for (EmissiveTriangle& t : emitters)
    if (t.programmed) {
      t.radiance = mean_emission(scene, t);
      any = true;
    }
  if (!any) return;
  // An object's emitters are contiguous (the scene adds them object by object).
  for (std::size_t first = 0, last = 0; first < emitters.size(); first = last) {
    while (last < emitters.size() && emitters[last].instance == emitters[first].instance) ++last;
    raise_to_floor(emitters, first, last);
  }
}

}  // namespace strata
