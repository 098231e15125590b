// Shadow terminator remedies: Hanika's smooth-surface point and Cycles' blend and
// shading offset (scene/shadow_terminator.h).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "strata/scene/render_scene.h"
#include "strata/scene/shadow_terminator.h"
#include "support/test_scenes.h"

namespace strata {
namespace {

TEST(ShadowTerminator, SmoothSurfacePointLiftsFacetPointsTowardsTheSphere) {
  SceneDesc s;
  s.meshes.push_back(test::smooth_sphere_mesh("Sphere", 1, 12, 6));
  s.instances.push_back({"Sphere", 0, identity_matrix(), {}});
  s.camera = test::camera_looking_down(0, 0, 5, Projection::Perspective, 0.5);
  std::vector<std::string> warnings;
  const RenderScene scene(s, test::film(4, 4), RenderSettings{}, warnings);
  const RenderMesh& m = scene.mesh(0);
  const Vec3 centre(m.centre);  // positions are stored around the mesh's centre
  float lifted = 0;
  for (std::uint32_t t = 0; t < m.triangles.size(); ++t) {
    const auto& tri = m.triangles[t];
    // At a vertex the point stays put; inside the facet it rises to near the sphere.
    const Vec3 at_vertex = smooth_surface_point(m, t, 0, 0);
    EXPECT_LT(length(at_vertex - m.positions[tri[0]]), 1e-6f);
    const Vec3 flat = (m.positions[tri[0]] + m.positions[tri[1]] + m.positions[tri[2]]) / 3.0f;
    const Vec3 smooth = smooth_surface_point(m, t, 1.0f / 3, 1.0f / 3);
    const float r_flat = length(flat + centre), r_smooth = length(smooth + centre);
    EXPECT_GT(r_smooth, r_flat) << "triangle " << t;
    EXPECT_LT(r_smooth, 1.05f) << "triangle " << t;  // a quadratic patch: near the sphere, not on it
    lifted = std::max(lifted, (r_smooth - r_flat) / (1 - r_flat));
  }
  EXPECT_GT(lifted, 0.5f);  // most of the way from the facet to the sphere
}

TEST(ShadowTerminator, OffsetBlendsInTowardsTheTerminator) {
  EXPECT_EQ(terminator_offset_amount(0.5f, 0.5f, 0.0f), 0.0f);   // off
  EXPECT_EQ(terminator_offset_amount(0.5f, 0.4f, 0.1f), 0.0f);   // far from it
  EXPECT_EQ(terminator_offset_amount(0.05f, -0.02f, 0.1f), 1.0f);  // the facet hides the light
  EXPECT_NEAR(terminator_offset_amount(0.2f, 0.05f, 0.1f), 0.5f, 1e-6f);
}

TEST(ShadowTerminator, ShadingOffsetPushesTheTerminatorTowardsTheLight) {
  EXPECT_EQ(terminator_shading_factor(0.3f, terminator_frequency(0.0f)), 1.0f);
  const float f = terminator_frequency(0.5f);  // 4/3: the terminator moves to 67.5 degrees
  EXPECT_NEAR(terminator_shading_factor(std::cos(0.6f), f), std::cos(0.8f) / std::cos(0.6f), 1e-5f);
  EXPECT_EQ(terminator_shading_factor(std::cos(1.2f), f), 0.0f);
  EXPECT_NEAR(terminator_shading_factor(1.0f, f), 1.0f, 1e-6f);
}

}  // namespace
}  // namespace strata
