// The limit: raw Embree throughput on this machine for incoherent rays (random
// origins inside the scene's box, random directions), closest-hit (rtcIntersect1)
// and any-hit (rtcOccluded1) queries, all threads, through the same EmbreeScene the
// renderer uses (robust flag; the triangles as one world mesh in the top-level BVH, as
// the renderer traces meshes only one object uses; --instanced 1: as one instance,
// two-level, as every object was traced before). The scene is a 1M-triangle sphere, or,
// with --mesh, a bench scene's own triangles, so that Strata's rays per second in a
// render of that scene can be set against the limit on the same geometry.
//
//   strata_embree_limit [--triangles N] [--mesh FILE] [--rays N] [--threads N] [--watertight 0|1]
//                       [--instanced 0|1]
// --watertight 1: the triangle test of RenderSettings::watertight_intersection (the
// renderer's default, 0, is Embree's own).
// FILE: uint64 vertex count V, uint64 triangle count T, V x 3 float32 positions,
// T x 3 uint32 vertex indices (little-endian, as the bench writes it).
// Prints one line per query kind: "<kind> <Mrays/s>".
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "strata/accel/embree_scene.h"
#include "strata/math/rng.h"
#include "strata/settings/render_settings.h"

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

/// Reads a --mesh file (see the header comment).
void read_mesh(const std::string& path, std::vector<Vec3>& positions, std::vector<std::array<std::uint32_t, 3>>& tris) {
  std::ifstream in(path, std::ios::binary);
  std::uint64_t counts[2] = {0, 0};
  if (!in.read(reinterpret_cast<char*>(counts), sizeof counts)) throw std::runtime_error("cannot read " + path);
  positions.resize(counts[0] + 1);  // + Embree's padding element
  tris.resize(counts[1]);
  in.read(reinterpret_cast<char*>(positions.data()), std::streamsize(counts[0] * sizeof(Vec3)));
  in.read(reinterpret_cast<char*>(tris.data()), std::streamsize(counts[1] * sizeof(tris[0])));
  if (!in) throw std::runtime_error(path + " is shorter than its counts say");
  positions.back() = {};
  for (const auto& t : tris)
    for (const std::uint32_t v : t)
      if (v >= counts[0]) throw std::runtime_error(path + ": vertex index out of range");
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t triangles = 1'000'000, rays = 20'000'000;
  int threads = 0;
  bool watertight = RenderSettings{}.watertight_intersection;
  bool instanced = false;
  std::string mesh;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--mesh")) mesh = argv[i + 1];
    if (!std::strcmp(argv[i], "--triangles")) triangles = std::strtoull(argv[i + 1], nullptr, 10);
    if (!std::strcmp(argv[i], "--rays")) rays = std::strtoull(argv[i + 1], nullptr, 10);
    if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--watertight")) watertight = std::atoi(argv[i + 1]) != 0;
    if (!std::strcmp(argv[i], "--instanced")) instanced = std::atoi(argv[i + 1]) != 0;
  }
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);

  std::vector<Vec3> positions;
  std::vector<std::array<std::uint32_t, 3>> tris;
  if (mesh.empty()) {
    sphere(triangles, positions, tris);
  } else {
    try {
      read_mesh(mesh, positions, tris);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "strata_embree_limit: %s\n", e.what());
      return 1;
    }
  }
  // Ray origins fill the middle half of the scene's bounding box: inside the sphere,
  // inside a room.
  Vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (std::size_t i = 0; i + 1 < positions.size(); ++i) {
    lo = min(lo, positions[i]);
    hi = max(hi, positions[i]);
  }
  const Vec3 centre = (lo + hi) * 0.5f, quarter = (hi - lo) * 0.25f;
  lo = centre - quarter;
  hi = centre + quarter;
  EmbreeScene scene(threads, watertight ? TriangleTest::Watertight : TriangleTest::Embree);
  if (instanced) {
    scene.add_mesh({positions.data(), positions.size() - 1, tris.data(), tris.size()});
    scene.add_instance(0, Affine{});
  } else {
    scene.add_world_mesh({positions.data(), positions.size() - 1, tris.data(), tris.size()});
  }
  const auto t_build = std::chrono::steady_clock::now();
  scene.commit();
  const double build = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_build).count();
  std::printf("triangles %zu build_seconds %.3f bvh_bytes %zu triangle_test %s %s\n", tris.size(), build,
              scene.memory_bytes(), watertight ? "watertight" : "embree",
              instanced ? "instanced" : "world mesh");

  for (const bool occlusion : {false, true}) {
    const std::size_t chunk = 4096;
    const auto t0 = std::chrono::steady_clock::now();
    std::atomic<std::size_t> hits{0};
    tbb::parallel_for(std::size_t(0), rays / chunk, [&](std::size_t c) {
      Pcg32 rng(c, 7);
      std::size_t local = 0;
      for (std::size_t i = 0; i < chunk; ++i) {
        Ray ray;
        const Vec3 u{rng.next_float(), rng.next_float(), rng.next_float()};
        ray.origin = lo + (hi - lo) * u;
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
