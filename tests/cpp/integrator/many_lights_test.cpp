// Light selection changes only the noise: a scene with many lamps of every type and
// an emissive mesh renders to the same image with the light tree and with selection
// by power (NEE and the BSDF-hit side of MIS must agree on the selection probability,
// or the MIS weights stop summing to one and the two images differ).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "strata/render/session.h"
#include "support/test_scenes.h"

namespace strata {
namespace {

SceneDesc many_lights_scene() {
  SceneDesc s;
  s.meshes.push_back(test::plane_mesh("Floor", 12.0f));
  s.meshes.push_back(test::sphere_mesh("Ball", 0.6f, 16, 8));
  s.meshes.push_back(test::sphere_mesh("Glow", 0.25f, 16, 8));  // 256 emissive triangles
  MaterialDesc grey;
  grey.name = "Grey";
  grey.base_color = {0.6f, 0.6f, 0.6f};
  MaterialDesc glow;
  glow.name = "Glow";
  glow.base_color = {0.2f, 0.2f, 0.2f};
  glow.emission = {8.0f, 4.0f, 2.0f};
  s.materials = {grey, glow};
  s.instances.push_back({"Floor", 0, test::translation(0, 0, 0), {0}});
  s.instances.push_back({"Ball", 1, test::translation(-0.8, 0.5, 0.6), {0}});
  s.instances.push_back({"Glow", 2, test::translation(0.9, -0.4, 0.7), {1}});
  s.lights = test::random_lamps(2024, 40, 3.0, 1.2);
  for (LightDesc& l : s.lights) l.power = {l.power.r * 0.05f, l.power.g * 0.05f, l.power.b * 0.05f};
  s.camera = test::camera_looking_down(0, 0, 7, Projection::Perspective, 0.4);
  s.world.background = {0.02f, 0.02f, 0.02f};
  return s;
}

std::vector<float> render(const SceneDesc& scene, LightSampling mode, std::uint32_t seed, int size, int spp,
                          SamplerType sampler = SamplerType::Sobol) {
  RenderSettings rs;
  rs.sampler = sampler;
  rs.samples = std::uint32_t(spp);
  rs.seed = seed;
  rs.light_sampling = mode;
  rs.max_bounces = 0;  // direct light only: where light selection and MIS act, without indirect noise
  rs.filter = FilterType::Box;  // each sample lands in one pixel: pixels are independent
  rs.filter_width = 1.0f;
  const FilmDesc f = test::film(size, size);
  Session session(scene, rs, f);
  session.start();
  while (!session.wait(1.0)) {
  }
  std::vector<float> px(std::size_t(size) * size * 4);
  session.read_pass("Combined", px.data(), px.size());
  return px;
}

TEST(ManyLights, TreeAndPowerSelectionConvergeToTheSameImage) {
  const SceneDesc scene = many_lights_scene();
  const int size = 32, spp = 256, block = 8;
  // Two renders per mode with different seeds: their difference estimates each
  // pixel's variance, so the tolerance is a number of standard errors, not a guess.
  const auto t1 = render(scene, LightSampling::Tree, 1, size, spp), t2 = render(scene, LightSampling::Tree, 2, size, spp);
  const auto p1 = render(scene, LightSampling::Power, 3, size, spp), p2 = render(scene, LightSampling::Power, 4, size, spp);
  double diff = 0, var = 0, mean = 0, var_tree = 0, var_power = 0;
  const int blocks = size / block;
  std::vector<double> block_diff(blocks * blocks, 0.0), block_var(blocks * blocks, 0.0);
  // Per pixel, the sum of its channels (they are correlated: one variable, not three).
  const auto value = [&](const std::vector<float>& px, int x, int y) {
    const std::size_t i = (std::size_t(y) * size + x) * 4;
    return double(px[i]) + px[i + 1] + px[i + 2];
  };
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double a1 = value(t1, x, y), a2 = value(t2, x, y), b1 = value(p1, x, y), b2 = value(p2, x, y);
      const double tree = 0.5 * (a1 + a2), power = 0.5 * (b1 + b2);
      // Var of a two-render mean: (a - b)^2 / 4 estimates it without bias.
      const double vt = 0.25 * (a1 - a2) * (a1 - a2), vp = 0.25 * (b1 - b2) * (b1 - b2);
      diff += tree - power;
      var += vt + vp;
      mean += 0.5 * (tree + power);
      var_tree += vt;
      var_power += vp;
      const int b = (y / block) * blocks + x / block;
      block_diff[b] += tree - power;
      block_var[b] += vt + vp;
    }
  const double n = 3.0 * size * size;  // channel values
  const double z = diff / std::sqrt(var);
  EXPECT_LT(std::abs(z), 4.0) << "image mean: tree - power = " << diff / n << " of " << mean / n << ", "
                              << z << " standard errors";
  // Locally too (a wrong pmf may bias only where some lamps dominate).
  for (int b = 0; b < blocks * blocks; ++b)
    EXPECT_LT(std::abs(block_diff[b] / std::sqrt(block_var[b])), 4.5) << "block " << b;
  std::printf("many lights: mean %.5f, tree - power %.2e (%.2f standard errors), variance tree/power %.3f (%.3e / %.3e)\n",
              mean / n, diff / n, z, var_tree / var_power, var_tree, var_power);
  // And the tree is worth having: less noise at equal samples. With independent
  // numbers, as the selection's importance alone gives it (with Sobol numbers both
  // selections are stratified over a pixel's samples, and selection by power, with
  // more to gain from it, gets 0.88x as close by 256 samples on these 40 lamps).
  const auto ti1 = render(scene, LightSampling::Tree, 1, size, spp, SamplerType::Independent),
             ti2 = render(scene, LightSampling::Tree, 2, size, spp, SamplerType::Independent),
             pi1 = render(scene, LightSampling::Power, 3, size, spp, SamplerType::Independent),
             pi2 = render(scene, LightSampling::Power, 4, size, spp, SamplerType::Independent);
  double var_tree_independent = 0, var_power_independent = 0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double dt = value(ti1, x, y) - value(ti2, x, y), dp = value(pi1, x, y) - value(pi2, x, y);
      var_tree_independent += 0.25 * dt * dt;
      var_power_independent += 0.25 * dp * dp;
    }
  EXPECT_LT(var_tree_independent, 0.8 * var_power_independent)
      << "variance tree " << var_tree_independent << ", power " << var_power_independent;
  std::printf("independent numbers: variance tree/power %.3f\n", var_tree_independent / var_power_independent);
}

}  // namespace
}  // namespace strata
