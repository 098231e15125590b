// The limit: raw Embree throughput on this machine for incoherent rays (random
// origins inside the scene's box, random directions) against a 1M-triangle scene,
// closest-hit (rtcIntersect1) and any-hit (rtcOccluded1) queries, all threads,
// through the same EmbreeScene the renderer uses (robust flag, one instance).
// Strata's own rays per second during a render are reported against this figure.
//
//   strata_embree_limit [--triangles N] [--rays N] [--threads N]
// Prints one line per query kind: "<kind> <Mrays/s>".
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "strata/accel/embree_scene.h"
#include "strata/math/rng.h"

using namespace strata;

namespace {

/// A sphere of `triangles` triangles (UV tessellation) plus nothing else: rays from
/// random interior points hit it at random places, which defeats ray coherence.
void sphere(std::size_t triangles, std::vector<Vec3>& positions, std::vector<std::array<std::uint32_t, 3>>& tris) {
  const int rings = int(std::sqrt(double(triangles) / 2.0));
  const int segments = int(triangles / (2 * std::size_t(rings)));
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double theta = M_PI * r / rings, phi = 2 * M_PI * s / segments;
      positions.push_back({float(std::sin(theta) * std::cos(phi)), float(std::sin(theta) * std::sin(phi)),
                           float(std::cos(theta))});
    }
  positions.push_back({});  // Embree's padding element
  auto idx = [&](int r, int s) { return std::uint32_t(r * segments + (s % segments)); };
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      tris.push_back({idx(r, s), idx(r + 1, s), idx(r, s + 1)});
      tris.push_back({idx(r, s + 1), idx(r + 1, s), idx(r + 1, s + 1)});
    }
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t triangles = 1'000'000, rays = 20'000'000;
  int threads = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--triangles")) triangles = std::strtoull(argv[i + 1], nullptr, 10);
    if (!std::strcmp(argv[i], "--rays")) rays = std::strtoull(argv[i + 1], nullptr, 10);
    if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
  }
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);

  std::vector<Vec3> positions;
  std::vector<std::array<std::uint32_t, 3>> tris;
  sphere(triangles, positions, tris);
  EmbreeScene scene(threads);
  scene.add_mesh({positions.data(), positions.size() - 1, tris.data(), tris.size()});
  scene.add_instance(0, Affine{});
  const auto t_build = std::chrono::steady_clock::now();
  scene.commit();
  const double build = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_build).count();
  std::printf("triangles %zu build_seconds %.3f bvh_bytes %zu\n", tris.size(), build, scene.memory_bytes());

  for (const bool occlusion : {false, true}) {
    const std::size_t chunk = 4096;
    const auto t0 = std::chrono::steady_clock::now();
    std::atomic<std::size_t> hits{0};
    tbb::parallel_for(std::size_t(0), rays / chunk, [&](std::size_t c) {
      Pcg32 rng(c, 7);
      std::size_t local = 0;
      for (std::size_t i = 0; i < chunk; ++i) {
        Ray ray;
        ray.origin = Vec3{rng.next_float(), rng.next_float(), rng.next_float()} * 1.0f - Vec3(0.5f);
        const float z = 1 - 2 * rng.next_float(), phi = 2 * float(M_PI) * rng.next_float();
        const float r = std::sqrt(std::max(0.0f, 1 - z * z));
        ray.direction = {r * std::cos(phi), r * std::sin(phi), z};
        Hit hit;
        local += occlusion ? scene.occluded(ray) : scene.intersect(ray, hit);
      }
      hits += local;
    });
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::size_t traced = rays / chunk * chunk;
    std::printf("%s %.2f Mrays/s (hit fraction %.3f)\n", occlusion ? "occluded" : "intersect",
                double(traced) / seconds * 1e-6, double(hits.load()) / double(traced));
  }
  return 0;
}
