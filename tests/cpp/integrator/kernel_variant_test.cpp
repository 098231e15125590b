// The lean kernel (issue 7): each render runs the path tracer compiled for its scene's
// features and passes (integrator/kernel_variant.h). The variant must follow the scene,
// and must render exactly the image the general kernel renders: every pass, every bit.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "strata/lpe/default_passes.h"
#include "strata/render/session.h"
#include "support/test_scenes.h"

namespace strata {
namespace {

/// A ball on a floor under an area lamp and a dim world; `ball` is the ball's material.
SceneDesc ball_scene(const ClosureDesc& ball) {
  SceneDesc s;
  s.meshes.push_back(test::plane_mesh("Floor", 20.0f));
  s.meshes.push_back(test::smooth_sphere_mesh("Ball", 1.0f, 16, 8));
  MaterialDesc floor;
  floor.name = "Grey";
  floor.base_color = {0.7f, 0.6f, 0.5f};
  s.materials.push_back(floor);
  s.materials.push_back(MaterialDesc{"Ball", {}, {ball}});
  s.instances.push_back({"Floor", 0, identity_matrix(), {0}});
  s.instances.push_back({"Ball", 1, test::translation(0, 0, 1), {1}});
  LightDesc l;
  l.name = "Panel";
  l.type = LightType::Area;
  l.size_x = 1.0f;
  l.light_to_world = test::translation(1, 1, 4);
  l.power = {300, 300, 300};
  s.lights.push_back(l);
  s.camera = test::camera_looking_down(0.3, -0.2, 6, Projection::Perspective, 0.5);
  s.world.background = {0.1f, 0.1f, 0.1f};
  return s;
}

ClosureDesc closure(ClosureType type, float roughness, float anisotropic = 0) {
  ClosureDesc c;
  c.type = type;
  c.color = {0.8f, 0.7f, 0.9f};
  c.roughness = roughness;
  c.anisotropic = anisotropic;
  c.ior = 1.45f;
  return c;
}

struct Case {
  const char* what;
  SceneDesc scene;
  const char* scene_bits;  ///< the variant's scene bits without data passes
};

std::vector<Case> cases() {
  return {{"diffuse ball", ball_scene(closure(ClosureType::Diffuse, 0.0f)), ""},
          {"glossy ball", ball_scene(closure(ClosureType::Glossy, 0.3f)), ""},
          {"glass ball", ball_scene(closure(ClosureType::Glass, 0.1f)), "dielectrics"},
          {"anisotropic ball", ball_scene(closure(ClosureType::Principled, 0.4f, 0.8f)), "surface detail"}};
}

enum class Passes { CombinedOnly, PathClasses, AllCyclesAndData };

RenderSettings settings(Passes passes, bool general) {
  RenderSettings rs;
  rs.samples = 12;
  rs.general_kernel = general;
  if (passes == Passes::PathClasses || passes == Passes::AllCyclesAndData)
    for (const auto& p : kDefaultPathPasses)
      rs.passes.push_back({std::string(p.name), PassType::PathClass, std::string(p.expression)});
  if (passes == Passes::AllCyclesAndData)
    for (const PassType t : {PassType::DiffuseDirect, PassType::DiffuseIndirect, PassType::DiffuseColor,
                             PassType::GlossyDirect, PassType::GlossyIndirect, PassType::GlossyColor,
                             PassType::TransmissionDirect, PassType::TransmissionIndirect,
                             PassType::TransmissionColor, PassType::Emission, PassType::Environment,
                             PassType::Depth, PassType::Normal, PassType::ObjectIndex})
      rs.passes.push_back({std::string(blender_pass_name(t)), t, ""});
  return rs;
}

/// Every pass of a finished render, in pass order.
std::vector<std::vector<float>> render_passes(const SceneDesc& s, const RenderSettings& rs, std::string* kernel) {
  const FilmDesc f = test::film(20, 16);
  Session session(s, rs, f);
  session.start();
  while (!session.wait(1.0)) {
  }
  *kernel = session.kernel();
  std::vector<std::vector<float>> out;
  for (const std::string& name : session.pass_names()) {
    out.emplace_back(std::size_t(f.width) * f.height * std::size_t(session.pass_channels(name)));
    session.read_pass(name, out.back().data(), out.back().size());
  }
  return out;
}

TEST(KernelVariant, FollowsTheScenesFeaturesAndThePasses) {
  for (const Case& c : cases()) {
    std::string kernel;
    render_passes(c.scene, settings(Passes::CombinedOnly, false), &kernel);
    EXPECT_EQ(kernel, *c.scene_bits ? c.scene_bits : "none") << c.what;
    render_passes(c.scene, settings(Passes::AllCyclesAndData, false), &kernel);
    EXPECT_EQ(kernel, "path classes, light passes, first hit" + std::string(*c.scene_bits ? ", " : "") + c.scene_bits)
        << c.what;
    render_passes(c.scene, settings(Passes::PathClasses, true), &kernel);
    EXPECT_EQ(kernel, "path classes, first hit, surface detail, dielectrics") << c.what;
  }
}

TEST(KernelVariant, SpecialisedKernelsRenderTheGeneralKernelsImageBitForBit) {
  for (const Case& c : cases()) {
    for (const Passes passes : {Passes::CombinedOnly, Passes::PathClasses, Passes::AllCyclesAndData}) {
      std::string lean_kernel, general_kernel;
      const auto lean = render_passes(c.scene, settings(passes, false), &lean_kernel);
      const auto general = render_passes(c.scene, settings(passes, true), &general_kernel);
      ASSERT_EQ(lean.size(), general.size());
      for (std::size_t p = 0; p < lean.size(); ++p) {
        ASSERT_EQ(lean[p].size(), general[p].size());
        EXPECT_EQ(std::memcmp(lean[p].data(), general[p].data(), lean[p].size() * sizeof(float)), 0)
            << c.what << ", pass " << p << ": kernel '" << lean_kernel << "' differs from '" << general_kernel << "'";
      }
    }
  }
}

}  // namespace
}  // namespace strata
