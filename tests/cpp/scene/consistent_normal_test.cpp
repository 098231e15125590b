// Consistent normal interpolation on low-poly smooth spheres: for views from every
// direction (outside and inside, down to 1e-4 of grazing), mirror reflections about
// the shading normal never go below the geometric surface, and glossy lobes send
// fewer sampled directions there than with the plain interpolated normal.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "strata/bsdf/bsdf.h"
#include "strata/math/frame.h"
#include "strata/math/rng.h"
#include "strata/scene/closure_builder.h"
#include "strata/scene/consistent_normal.h"
#include "strata/scene/render_scene.h"
#include "strata/scene/surface_point.h"
#include "support/test_scenes.h"

namespace strata {
namespace {

SceneDesc sphere_scene(const MeshDesc& mesh) {
  SceneDesc s;
  s.meshes.push_back(mesh);
  s.instances.push_back({"Sphere", 0, test::translation(0.3, -0.2, 0.1), {}});
  s.camera = test::camera_looking_down(0, 0, 5, Projection::Perspective, 0.5);
  return s;
}

Bsdf glossy(Distribution d, float roughness) {
  ClosureDesc c;
  c.type = ClosureType::Glossy;
  c.color = {1, 1, 1};
  c.distribution = d;
  c.roughness = roughness;
  return build_bsdf({c});
}

struct Below {
  long count = 0, total = 0;
  double fraction() const { return total ? double(count) / double(total) : 0.0; }
};

/// Directions the BSDF samples (in the integrator's frame: the view's shading normal,
/// or ng when the viewer is behind it) that point below the geometric surface, over
/// `views` view directions at each of 8 points of every triangle.
Below sampled_below(const MeshDesc& mesh, ShadingNormals mode, const Bsdf& bsdf, int views) {
  RenderSettings rs;
  rs.shading_normals = mode;
  std::vector<std::string> warnings;
  const RenderScene scene(sphere_scene(mesh), test::film(4, 4), rs, warnings);
  const RenderMesh& m = scene.mesh(0);
  const RenderInstance& inst = scene.instance(0);
  Pcg32 rng(7, 11);
  Below below;
  for (std::uint32_t t = 0; t < m.triangles.size(); ++t) {
    const auto& tri = m.triangles[t];
    const Vec3 p0 = inst.to_world.point(m.positions[tri[0]]);
    const Vec3 outward = normalize(cross(inst.to_world.point(m.positions[tri[1]]) - p0,
                                         inst.to_world.point(m.positions[tri[2]]) - p0));
    for (int k = 0; k < 8; ++k) {
      Hit hit;
      hit.primitive = t;
      // Corners and edges first (where interpolated normals lean most), then inside.
      const float corners[4][2] = {{0, 0}, {1, 0}, {0, 1}, {0.5f, 0.5f}};
      if (k < 4) {
        hit.u = corners[k][0];
        hit.v = corners[k][1];
      } else {
        hit.u = rng.next_float();
        hit.v = rng.next_float() * (1 - hit.u);
      }
      for (int i = 0; i < views; ++i) {
        // Half the views uniform in cos, half grazing: cos = 10^U(-4, -1).
        const float cos_v = i % 2 ? rng.next_float() : std::pow(10.0f, -4.0f + 3.0f * rng.next_float());
        const float phi = 2 * kPi * rng.next_float();
        const float sin_v = std::sqrt(1 - cos_v * cos_v);
        const Vec3 side = i % 4 < 2 ? outward : -outward;  // from outside and from inside
        const Vec3 v = Frame::from_normal(side).to_world({sin_v * std::cos(phi), sin_v * std::sin(phi), cos_v});
        const SurfacePoint sp = make_surface_point(scene, Ray{p0 + v, -v}, hit);
        const Vec3 n_shade = dot(sp.n_view, v) > 0 ? sp.n_view : sp.ng;
        const Frame frame = Frame::from_normal(n_shade);
        const auto s = bsdf.sample(frame.to_local(v), rng.next_float(), rng.next_float(), rng.next_float(),
                                   rng.next_float());
        ++below.total;
        if (s && dot(frame.to_world(s->wi), sp.ng) <= 0) ++below.count;
      }
    }
  }
  return below;
}

TEST(ConsistentNormal, MirrorReflectionsNeverGoBelowLowPolySpheres) {
  const Bsdf mirror = glossy(Distribution::Sharp, 0);
  for (const int segments : {8, 12, 16}) {
    const MeshDesc mesh = test::smooth_sphere_mesh("Sphere", 1, segments, segments / 2);
    const Below with = sampled_below(mesh, ShadingNormals::Consistent, mirror, 512);
    const Below bent = sampled_below(mesh, ShadingNormals::ValidReflection, mirror, 512);
    const Below without = sampled_below(mesh, ShadingNormals::Interpolated, mirror, 512);
    std::printf("%d segments: mirror reflections below the surface %ld of %ld with consistent normals, "
                "%ld bent as Cycles bends them (the default), %ld (%.2f %%) with interpolated normals\n",
                segments, with.count, with.total, bent.count, without.count, 100 * without.fraction());
    EXPECT_EQ(with.count, 0) << segments << " segments";
    EXPECT_EQ(bent.count, 0) << segments << " segments, default bending";
    EXPECT_GT(without.count, 0) << segments << " segments: the views must be hard enough to catch it";
  }
}

TEST(ConsistentNormal, GlossySamplesGoBelowLessOften) {
  for (const int segments : {8, 12, 16}) {
    const MeshDesc mesh = test::smooth_sphere_mesh("Sphere", 1, segments, segments / 2);
    for (const float roughness : {0.1f, 0.3f, 0.6f}) {
      const Bsdf lobe = glossy(Distribution::GGX, roughness);
      const Below with = sampled_below(mesh, ShadingNormals::Consistent, lobe, 256);
      const Below without = sampled_below(mesh, ShadingNormals::Interpolated, lobe, 256);
      std::printf("%d segments, GGX roughness %.1f: sampled directions below the surface %.3f %% with "
                  "consistent normals, %.3f %% with interpolated normals\n",
                  segments, roughness, 100 * with.fraction(), 100 * without.fraction());
      // A wide lobe spreads below any normal's horizon: the gain shrinks with roughness.
      EXPECT_LT(with.fraction(), (roughness <= 0.3f ? 0.2 : 1.0) * without.fraction())
          << segments << " segments, roughness " << roughness;
    }
  }
}

TEST(ConsistentNormal, OnlySmoothMeshesStoreAlphasOnePerVertex) {
  std::vector<std::string> warnings;
  RenderSettings rs;
  rs.shading_normals = ShadingNormals::Consistent;
  const MeshDesc smooth = test::smooth_sphere_mesh("Smooth", 1, 12, 6);
  const RenderScene smooth_scene(sphere_scene(smooth), test::film(4, 4), rs, warnings);
  const RenderMesh& m = smooth_scene.mesh(0);
  EXPECT_FALSE(m.normal_alphas.per_corner);
  EXPECT_EQ(m.normal_alphas.alphas.size(), m.vertex_count());
  // The 12-segment sphere's faces lean up to ~21 degrees from their vertex normals.
  float largest = 0;
  for (const std::uint16_t a : m.normal_alphas.alphas) largest = std::max(largest, decode_consistent_alpha(a));
  EXPECT_GT(largest, 0.2f);
  EXPECT_LT(largest, 0.5f);

  const RenderScene flat_scene(sphere_scene(test::sphere_mesh("Flat", 1, 12, 6)), test::film(4, 4), rs, warnings);
  EXPECT_TRUE(flat_scene.mesh(0).normal_alphas.empty());
  EXPECT_EQ(smooth_scene.memory_bytes() - flat_scene.memory_bytes(),
            m.corner_normals.capacity() * 4 + m.normal_alphas.alphas.capacity() * 2 +
                (smooth_scene.accel().memory_bytes() - flat_scene.accel().memory_bytes()));
}

TEST(ConsistentNormal, SplitNormalsGetOneAlphaPerCorner) {
  // Two faces folded at 90 degrees along a shared edge, each with its own flat normal
  // at the shared vertices, and one smooth vertex.
  MeshDesc m;
  m.name = "Fold";
  m.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  m.triangles = {0, 1, 2, 0, 3, 1};
  m.corner_normals = {0, 0, 1, 0, 0, 1, 0, 0.6f, 0.8f, 0, 1, 0, 0, 1, 0, 0, 1, 0};
  std::vector<std::string> warnings;
  RenderSettings rs;
  rs.shading_normals = ShadingNormals::Consistent;
  const RenderScene scene(sphere_scene(m), test::film(4, 4), rs, warnings);
  const ConsistentNormalAlphas& a = scene.mesh(0).normal_alphas;
  ASSERT_TRUE(a.per_corner);
  ASSERT_EQ(a.alphas.size(), 6u);
  for (const int flat_corner : {0, 1, 3, 4, 5}) EXPECT_LT(decode_consistent_alpha(a.alphas[flat_corner]), 1e-3f);
  EXPECT_NEAR(decode_consistent_alpha(a.alphas[2]), std::acos(0.8f) * (1 + 0.03632f * 0.04f), 1e-4f);
}

TEST(ConsistentNormal, EqualsTheNormalWhereNothingLeans) {
  const Vec3 n = normalize(Vec3(0.1f, 0.2f, 1.0f));
  // alpha 0 and n = ng: the ordinary reflection for any view.
  for (const Vec3 v : {normalize(Vec3(1, 0, 0.01f)), normalize(Vec3(-0.3f, 0.5f, 0.8f)), n}) {
    const Vec3 v_up = dot(v, n) > 0 ? v : -v;
    const Vec3 c = consistent_normal(n, v_up, n, 0.0f);
    EXPECT_GT(dot(c, n), 0.9999f);
  }
  // Seen along the normal, the consistent normal is the normal at any alpha.
  EXPECT_GT(dot(consistent_normal(n, n, Vec3(0, 0, 1), 0.5f), n), 0.99999f);
}

TEST(ConsistentNormal, LeavesViewsWellAboveTheHorizonAlone) {
  // Away from the horizon the reflection is above the surface anyway: n' must be n,
  // as in Cycles (Reshetov's linear remapping bent these by ~alpha, and a lamp's image
  // on a 64 x 32 sphere grew 3.7 %). Near it, n' must lean so the reflection stays up.
  const Vec3 ng(0, 0, 1);
  for (const float alpha : {0.01f, 0.05f, 0.2f}) {
    const Vec3 n = normalize(Vec3(std::sin(alpha), 0, std::cos(alpha)));
    const Vec3 t = cross(Vec3(0, 1, 0), n);  // in the x-z plane, perpendicular to n
    for (const float view : {-1.25f, -1.0f, -0.5f, 0.0f, 0.5f, 1.0f, 1.25f}) {  // radians from n
      const Vec3 v = n * std::cos(view) + t * std::sin(view);
      if (dot(v, n) < 4.0f * (std::sin(alpha) + 2e-4f) || dot(v, ng) <= 0) continue;
      EXPECT_GT(dot(consistent_normal(n, v, ng, alpha), n), 1.0f - 1e-6f) << "alpha " << alpha << " view " << view;
    }
    // A view 1e-3 above the facet, on the side n leans away from: bent, reflection up.
    const Vec3 grazing = normalize(Vec3(-1, 0, 1e-3f));
    const Vec3 c = consistent_normal(n, grazing, ng, alpha);
    EXPECT_LT(dot(c, n), 1.0f - 1e-6f);
    EXPECT_GE(dot(reflect(grazing, c), ng), 0.0f) << "alpha " << alpha;
  }
}

}  // namespace
}  // namespace strata
