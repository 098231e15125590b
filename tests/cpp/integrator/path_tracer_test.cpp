// Analytic scenes rendered through the whole core (Session): furnaces with known
// radiance, bounce limits as Cycles counts them, direct light from delta lamps in
// closed form.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <initializer_list>
#include <cmath>
#include <filesystem>
#include <chrono>
#include <memory>
#include <vector>

#include "strata/math/vec.h"
#include "strata/render/session.h"
#include "support/test_scenes.h"

namespace strata {
namespace {

/// A session rendered to the end.
std::unique_ptr<Session> finished_session(const SceneDesc& scene, const RenderSettings& settings,
                                          const FilmDesc& film) {
  auto session = std::make_unique<Session>(scene, settings, film);
  session->start();
  while (!session->wait(1.0)) {
  }
  return session;
}

std::vector<float> render(const SceneDesc& scene, const RenderSettings& settings, const FilmDesc& film) {
  const auto session = finished_session(scene, settings, film);
  std::vector<float> px(std::size_t(film.width) * film.height * 4);
  session->read_pass("Combined", px.data(), px.size());
  return px;
}

double mean_red(const std::vector<float>& px) {
  double s = 0;
  for (std::size_t i = 0; i < px.size(); i += 4) s += px[i];
  return s / double(px.size() / 4);
}

/// Camera inside a closed sphere whose inside has albedo a and emits Le: every path
/// sees L = Le (1 + a + a^2 + ...) truncated where the bounce limits stop it.
SceneDesc emissive_furnace(float albedo, float emission) {
  SceneDesc s;
  s.meshes.push_back(test::sphere_mesh("Furnace", 2.0f, 24, 12));
  MaterialDesc m;
  m.name = "Glow";
  m.base_color = {albedo, albedo, albedo};
  m.emission = {emission, emission, emission};
  s.materials.push_back(m);
  s.instances.push_back({"Furnace", 0, test::translation(0, 0, 0), {0}});
  s.camera = test::camera_looking_down(0.3, -0.2, 0.1, Projection::Perspective, 0.8);
  s.world.background = {0, 0, 0};
  return s;
}

TEST(PathTracer, EmissiveFurnaceConvergesToLeOverOneMinusAlbedo) {
  RenderSettings rs;
  rs.samples = 64;
  rs.max_bounces = rs.diffuse_bounces = 1000;
  const auto px = render(emissive_furnace(0.5f, 0.5f), rs, test::film(16, 16));
  EXPECT_NEAR(mean_red(px), 1.0, 0.01);
}

TEST(PathTracer, BounceLimitsCountLikeCycles) {
  // max_bounces = B: emission, then light reflected up to B + 1 times.
  const auto expect_sum = [](int reflections) {
    double s = 0, a = 1;
    for (int k = 0; k <= reflections; ++k, a *= 0.5) s += 0.5 * a;
    return s;
  };
  RenderSettings rs;
  rs.samples = 32;
  rs.diffuse_bounces = 1000;
  for (const int b : {0, 1, 3}) {
    rs.max_bounces = b;
    EXPECT_NEAR(mean_red(render(emissive_furnace(0.5f, 0.5f), rs, test::film(12, 12))), expect_sum(b + 1), 0.01)
        << "max_bounces " << b;
  }
  rs.max_bounces = 12;
  rs.diffuse_bounces = 1;
  EXPECT_NEAR(mean_red(render(emissive_furnace(0.5f, 0.5f), rs, test::film(12, 12))), expect_sum(2), 0.01)
      << "diffuse_bounces 1";
}

TEST(PathTracer, RussianRouletteEndsOnlyPathsCarryingLessThanAQuarter) {
  // The emissive furnace with a mirror inside (emission 0.5): every path reflects
  // along one deterministic chain, L = 0.5 (1 + c + ... + c^(B + 1)) for colour c and
  // max_bounces B. With c = 0.8 and B = 5 the throughput never falls below 0.8^6 =
  // 0.26, so no path may be ended: every pixel is exactly L (Cycles' rule, survival
  // sqrt(throughput) from the second bounce, scatters them). With c = 0.5 and B = 20
  // the paths below a quarter are ended and the survivors boosted: pixels scatter,
  // and their mean is still L. With c = 0.2 and B = 0 the reflected ray carries 0.2
  // but the light it finds is added before the roulette: every pixel is exactly L
  // (rouletted before its ray is traced, as pbrt-v4 does, they scatter).
  const auto render_mirror = [](float c, int b) {
    SceneDesc s = emissive_furnace(0.5f, 0.5f);
    ClosureDesc mirror;
    mirror.type = ClosureType::Glossy;
    mirror.color = {c, c, c};
    mirror.roughness = 0;
    s.materials[0].closures = {mirror};
    RenderSettings rs;
    rs.samples = 16;
    rs.max_bounces = rs.glossy_bounces = b;
    double expected = 0, a = 0.5;
    for (int k = 0; k <= b + 1; ++k, a *= c) expected += a;
    return std::pair{render(s, rs, test::film(16, 16)), expected};
  };
  const auto [bright, l_bright] = render_mirror(0.8f, 5);
  for (std::size_t i = 0; i < bright.size(); i += 4) ASSERT_NEAR(bright[i], l_bright, 1e-5) << "pixel " << i / 4;
  const auto [direct, l_direct] = render_mirror(0.2f, 0);
  for (std::size_t i = 0; i < direct.size(); i += 4) ASSERT_NEAR(direct[i], l_direct, 1e-5) << "pixel " << i / 4;
  const auto [dim, l_dim] = render_mirror(0.5f, 20);
  double spread = 0;
  for (std::size_t i = 0; i < dim.size(); i += 4) spread = std::max(spread, std::abs(dim[i] - l_dim));
  EXPECT_GT(spread, 1e-3);
  EXPECT_NEAR(mean_red(dim), l_dim, 0.01);
}

TEST(PathTracer, WhiteFurnaceIsExactlyOne) {
  // A convex albedo-1 sphere under a uniform world of radiance 1: every pixel is 1,
  // whether it sees the world or the sphere (one bounce, then the world).
  SceneDesc s;
  s.meshes.push_back(test::sphere_mesh("Ball", 1.0f, 32, 16));
  MaterialDesc m;
  m.name = "White";
  m.base_color = {1, 1, 1};
  s.materials.push_back(m);
  s.instances.push_back({"Ball", 0, identity_matrix(), {0}});
  s.camera = test::camera_looking_down(0, 0, 4, Projection::Perspective, 0.4);
  s.world.background = {1, 1, 1};
  RenderSettings rs;
  rs.samples = 8;
  const auto px = render(s, rs, test::film(24, 24));
  for (std::size_t i = 0; i < px.size(); ++i) ASSERT_NEAR(px[i], 1.0f, 1e-5f) << "at " << i;
}

/// An orthographic camera looking straight down at a diffuse plane, direct light only:
/// each pixel sees one point, whose radiance has a closed form for delta lamps.
struct DirectLightScene {
  SceneDesc scene;
  RenderSettings settings;
  FilmDesc film = test::film(21, 21);
  float albedo = 0.6f;
  DirectLightScene() {
    scene.meshes.push_back(test::plane_mesh("Floor", 100.0f));
    MaterialDesc m;
    m.name = "Floor";
    m.base_color = {albedo, albedo, albedo};
    scene.materials.push_back(m);
    scene.instances.push_back({"Floor", 0, identity_matrix(), {0}});
    scene.camera = test::camera_looking_down(0, 0, 10, Projection::Orthographic, 2.1);
    scene.world.background = {0, 0, 0};
    settings.samples = 1;
    settings.max_bounces = 0;
    settings.filter = FilterType::Box;
    settings.filter_width = 1e-3f;  // sample pixel centres
  }
  /// Plane point seen by pixel (x, y).
  Vec3 point(int x, int y) const {
    return {float((x + 0.5) / film.width * 2 - 1) * 2.1f, float((y + 0.5) / film.height * 2 - 1) * 2.1f, 0};
  }
};

TEST(PathTracer, EachLobeOfAMixtureKeepsItsDirectionsStratified) {
  // A plane of half Diffuse, half Glossy (a Mix Shader) under a uniform world that a
  // black wall hides on one side, max bounces 0: each pixel's light is what BSDF
  // samples alone find unoccluded, a function of the lobe and the direction with a
  // sharp edge. The lobe is picked by a third dimension of the direction's Sobol
  // points, so each lobe's directions stay stratified. Noise (two seeds' pixels
  // apart), Sobol against independent numbers: measured 0.38; 0.80 when the lobe
  // took a pair of its own (each lobe then drew from a random half of the points).
  DirectLightScene d;
  ClosureDesc diffuse, glossy;
  diffuse.type = ClosureType::Diffuse;
  glossy.type = ClosureType::Glossy;
  glossy.roughness = 0.3f;
  for (ClosureDesc* c : {&diffuse, &glossy}) {
    c->color = {0.5f, 0.5f, 0.5f};
    c->weight = {0.5f, 0.5f, 0.5f};
  }
  d.scene.materials[0].closures = {diffuse, glossy};
  MaterialDesc black;
  black.name = "Black";
  black.base_color = {0, 0, 0};
  d.scene.materials.push_back(black);
  d.scene.meshes.push_back(test::plane_mesh("Wall", 100.0f));
  // Rotated to face -X at x = 3, from the floor up: the view spans x in [-2.1, 2.1].
  d.scene.instances.push_back({"Wall", 1, {0, 0, -1, 3, 0, 1, 0, 0, 1, 0, 0, 50, 0, 0, 0, 1}, {1}});
  d.scene.world.background = {1, 1, 1};
  d.settings.samples = 64;
  const auto noise = [&](SamplerType sampler) {
    d.settings.sampler = sampler;
    d.settings.seed = 1;
    const auto a = render(d.scene, d.settings, d.film);
    d.settings.seed = 2;
    const auto b = render(d.scene, d.settings, d.film);
    double sum2 = 0;
    for (std::size_t i = 0; i < a.size(); i += 4) sum2 += double(a[i] - b[i]) * (a[i] - b[i]);
    return std::sqrt(sum2 / double(a.size() / 4) / 2.0);
  };
  const double sobol = noise(SamplerType::Sobol), independent = noise(SamplerType::Independent);
  ASSERT_GT(independent, 0);
  EXPECT_LT(sobol / independent, 0.55) << "Sobol " << sobol << ", independent " << independent;
}

TEST(PathTracer, PointLightDirectLightingIsInverseSquareTimesCosine) {
  DirectLightScene d;
  LightDesc l;
  l.name = "Bulb";
  l.type = LightType::Point;
  l.light_to_world = test::translation(0.5, -0.3, 1.5);
  l.power = {100, 100, 100};
  d.scene.lights.push_back(l);
  const auto px = render(d.scene, d.settings, d.film);
  for (int y = 0; y < d.film.height; ++y)
    for (int x = 0; x < d.film.width; ++x) {
      const Vec3 p = d.point(x, y);
      const Vec3 to_l = Vec3{0.5f, -0.3f, 1.5f} - p;
      const float dist = length(to_l);
      const double expected = d.albedo / M_PI * (100 / (4 * M_PI)) * (to_l.z / dist) / (dist * dist);
      ASSERT_NEAR(px[4 * (y * d.film.width + x)], expected, 5e-4 * expected) << x << "," << y;
    }
}

TEST(PathTracer, SunDirectLightingIsIrradianceTimesCosine) {
  DirectLightScene d;
  LightDesc l;
  l.name = "Sun";
  l.type = LightType::Sun;
  const double c = std::cos(0.5), s = std::sin(0.5);  // tilted by 0.5 rad about X
  l.light_to_world = {1, 0, 0, 0, 0, c, -s, 0, 0, s, c, 5, 0, 0, 0, 1};
  l.power = {3, 3, 3};
  l.angle = 0;
  d.scene.lights.push_back(l);
  const auto px = render(d.scene, d.settings, d.film);
  const double expected = d.albedo / M_PI * 3 * c;
  for (std::size_t i = 0; i < px.size(); i += 4) ASSERT_NEAR(px[i], expected, 1e-5) << i / 4;
}

TEST(PathTracer, AreaLightSeenFromBelowMatchesCyclesUnits) {
  // A large area lamp seen by the camera directly: its radiance is P / (4 A).
  SceneDesc s;
  LightDesc l;
  l.name = "Panel";
  l.type = LightType::Area;
  l.shape = AreaShape::Square;
  l.size_x = 10;
  l.light_to_world = {1, 0, 0, 0, 0, -1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1};  // flipped: emits up (+Z)
  l.power = {400, 400, 400};
  l.visibility = kVisibleToAllRays;  // Blender's lamps are hidden from the camera unless the user shows them
  s.lights.push_back(l);
  s.camera = test::camera_looking_down(0, 0, 5, Projection::Orthographic, 1.0);
  s.camera.camera_to_world = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 5, 0, 0, 0, 1};
  s.world.background = {0, 0, 0};
  RenderSettings rs;
  rs.samples = 1;
  const auto px = render(s, rs, test::film(8, 8));
  for (std::size_t i = 0; i < px.size(); i += 4) ASSERT_NEAR(px[i], 400.0 / (4 * 100), 1e-5);
  // As Blender makes lamps: the camera sees through them.
  s.lights[0].visibility = LightDesc{}.visibility;
  for (float v : render(s, rs, test::film(8, 8))) ASSERT_TRUE(v == 0 || v == 1) << v;  // black, alpha 1
}

TEST(Session, ImagesAreIdenticalForAnyThreadCountAndRegion) {
  SceneDesc s = emissive_furnace(0.7f, 0.3f);
  RenderSettings rs;
  rs.samples = 20;  // several progressive rounds
  const FilmDesc full = test::film(70, 40);
  rs.threads = 1;
  const auto one = render(s, rs, full);
  rs.threads = 2;
  const auto two = render(s, rs, full);
  ASSERT_EQ(one, two);
  FilmDesc region = full;
  region.x0 = 33;
  region.y0 = 7;
  region.width = 30;
  region.height = 20;
  const auto part = render(s, rs, region);
  for (int y = 0; y < region.height; ++y)
    for (int x = 0; x < region.width; ++x)
      for (int c = 0; c < 4; ++c)
        ASSERT_EQ(part[4 * (y * region.width + x) + c], one[4 * ((y + 7) * full.width + x + 33) + c]);
  rs.seed = 1;
  EXPECT_NE(render(s, rs, full), one);
}

TEST(Session, CancelStopsQuicklyAndKeepsAPartialImage) {
  SceneDesc s = emissive_furnace(0.5f, 0.5f);
  RenderSettings rs;
  rs.samples = 100000;
  Session session(s, rs, test::film(64, 64));
  session.start();
  while (session.progress().samples_done < 2) session.wait(0.01);
  session.cancel();
  const auto t0 = std::chrono::steady_clock::now();
  while (!session.wait(0.05)) {
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.5);
  const Progress p = session.progress();
  EXPECT_TRUE(p.finished);
  EXPECT_TRUE(p.cancelled);
  EXPECT_LT(p.samples_done, 100000u);
  std::vector<float> px(64 * 64 * 4);
  session.read_pass("Combined", px.data(), px.size());
  for (float v : px) ASSERT_TRUE(std::isfinite(v));
  EXPECT_NEAR(mean_red(px), 1.0, 0.1);
}

TEST(Session, TimeLimitStopsTheRender) {
  SceneDesc s = emissive_furnace(0.5f, 0.5f);
  RenderSettings rs;
  rs.samples = 1000000;
  rs.time_limit = 0.3;
  Session session(s, rs, test::film(64, 64));
  session.start();
  while (!session.wait(0.05)) {
  }
  const Progress p = session.progress();
  EXPECT_FALSE(p.cancelled);
  EXPECT_LT(p.elapsed_seconds, 1.5);
  EXPECT_GT(p.samples_done, 0u);
  EXPECT_GT(p.rays_traced, 0u);
  EXPECT_GT(p.memory_bytes, 64u * 64 * 4 * 8);
}

TEST(Session, BadSceneErrorsNameTheObject) {
  SceneDesc s = emissive_furnace(0.5f, 0.5f);
  s.meshes[0].name = "Suzanne";
  s.meshes[0].triangles[5] = 99999;
  RenderSettings rs;
  try {
    Session session(s, rs, test::film(8, 8));
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("Suzanne"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("99999"), std::string::npos) << e.what();
  }
  s = emissive_furnace(0.5f, 0.5f);
  s.instances[0].name = "Cube.001";
  s.instances[0].materials = {7};
  EXPECT_THROW(Session(s, rs, test::film(8, 8)), std::exception);
  s = emissive_furnace(0.5f, 0.5f);
  s.meshes[0].positions[4] = INFINITY;  // not fatal: its triangles are dropped (mesh_repair_test.cpp)
  EXPECT_GT(Session(s, rs, test::film(8, 8)).mesh_defects().at(0).non_finite_triangles, 0u);
  rs.samples = 0;
  EXPECT_THROW(Session(emissive_furnace(0.5f, 0.5f), rs, test::film(8, 8)), std::exception);
}

}  // namespace
}  // namespace strata

namespace strata {
namespace {

/// A ball on a floor under a small area lamp: a flat, quickly converged floor far
/// from the lamp, noisy penumbrae and indirect light.
SceneDesc ball_on_floor(float lamp_size, float background) {
  SceneDesc s;
  s.meshes.push_back(test::plane_mesh("Floor", 20.0f));
  s.meshes.push_back(test::sphere_mesh("Ball", 1.0f, 24, 12));
  MaterialDesc m;
  m.name = "Grey";
  m.base_color = {0.7f, 0.6f, 0.5f};
  s.materials.push_back(m);
  s.instances.push_back({"Floor", 0, identity_matrix(), {0}});
  s.instances.push_back({"Ball", 1, test::translation(0, 0, 1), {0}});
  LightDesc l;
  l.name = "Panel";
  l.type = LightType::Area;
  l.size_x = lamp_size;
  l.light_to_world = test::translation(1, 1, 4);
  l.power = {300, 300, 300};
  s.lights.push_back(l);
  s.camera = test::camera_looking_down(0, 0, 8, Projection::Perspective, 0.5);
  s.world.background = {background, background, background};
  return s;
}

/// The same ball in glass under a small bright lamp: the floor's caustic comes only
/// from rare BSDF-sampled paths, so a few samples give isolated bright pixels.
SceneDesc glass_ball_on_floor() {
  SceneDesc s = ball_on_floor(1.0f, 0.05f);
  MaterialDesc glass;
  glass.name = "Glass";
  ClosureDesc c;
  c.type = ClosureType::Glass;
  c.color = {1, 1, 1};
  c.roughness = 0;
  c.ior = 1.5f;
  glass.closures.push_back(c);
  s.materials.push_back(glass);
  s.instances[1].materials = {1};
  s.lights[0].light_to_world = test::translation(0, 0, 4);
  return s;
}

/// Estimated / true relMSE of renders of `s` at each sample count of `ladder`
/// (rows) and each of `seeds` (columns); the truth is against a 4096-sample render.
std::vector<std::vector<double>> estimate_over_true(const SceneDesc& s, std::initializer_list<std::uint32_t> ladder,
                                                    int seeds) {
  const FilmDesc f = test::film(32, 32);
  RenderSettings rs;
  rs.samples = 4096;
  rs.seed = 99;
  const auto reference = render(s, rs, f);
  std::vector<std::vector<double>> ratios;
  for (const std::uint32_t spp : ladder) {
    ratios.emplace_back();
    for (int seed = 0; seed < seeds; ++seed) {
      rs.samples = spp;
      rs.seed = std::uint32_t(seed);
      const auto session_ptr = finished_session(s, rs, f);
      std::vector<float> px(32 * 32 * 4);
      session_ptr->read_pass("Combined", px.data(), px.size());
      double truth = 0;
      for (std::size_t i = 0; i < px.size(); ++i) {
        if (i % 4 == 3) continue;
        const double d = px[i] - reference[i];
        truth += d * d / (double(reference[i]) * reference[i] + 0.01);
      }
      truth /= 32 * 32 * 3;
      const double estimate = session_ptr->progress().relmse_estimate;
      std::printf("%u spp, seed %d: estimated / true relMSE %.3f (%.3e / %.3e)\n", spp, seed, estimate / truth,
                  estimate, truth);
      ratios.back().push_back(estimate / truth);
    }
  }
  return ratios;
}

// Issue 3: the estimate within a factor 2 of the true relMSE.
TEST(Session, HalfBufferErrorEstimateTracksTheTrueError) {
  for (const auto& rung : estimate_over_true(ball_on_floor(0.5f, 0.1f), {4, 16, 64}, 1)) {
    EXPECT_GT(rung[0], 0.5);
    EXPECT_LT(rung[0], 2.0);
  }
}

// A caustic seen through rare BSDF-sampled paths: the pixel's own mean as the
// denominator gives 0.02-0.25x here. Over 4 seeds the typical (geometric-mean) ratio
// is within 2x and every render within 3x, from 16 samples on; at 4 the caustic is a
// handful of isolated samples, and whether they fell where it is bright or dim
// changes the true error tenfold: no reference-free estimate follows that (3-30x high).
TEST(Session, HalfBufferErrorEstimateTracksTheTrueErrorOfACaustic) {
  for (const auto& rung : estimate_over_true(glass_ball_on_floor(), {16, 64, 256}, 4)) {
    double log_sum = 0;
    for (const double r : rung) {
      EXPECT_GT(r, 1.0 / 3.0);
      EXPECT_LT(r, 3.0);
      log_sum += std::log(r);
    }
    const double typical = std::exp(log_sum / double(rung.size()));
    EXPECT_GT(typical, 0.5);
    EXPECT_LT(typical, 2.0);
  }
}

}  // namespace
}  // namespace strata

#include "strata/lpe/default_passes.h"

namespace strata {
namespace {

TEST(PathPasses, DefaultPassesSumToCombinedAndSplitTheFurnace) {
  // Emissive furnace, Le = 0.5, albedo 0.5: Emission 0.5, Diffuse Direct 0.25,
  // Diffuse Indirect 0.25 (the rest of the geometric series), nothing glossy.
  SceneDesc s = emissive_furnace(0.5f, 0.5f);
  LightDesc lamp;  // a small lamp inside too, so lamp events occur
  lamp.name = "Bulb";
  lamp.type = LightType::Point;
  lamp.radius = 0.1f;
  lamp.light_to_world = test::translation(0, 0, -1);
  lamp.power = {20, 20, 20};
  s.lights.push_back(lamp);
  RenderSettings rs;
  rs.samples = 64;
  rs.max_bounces = rs.diffuse_bounces = 1000;
  for (const auto& p : kDefaultPathPasses)
    rs.passes.push_back({std::string(p.name), PassType::PathClass, std::string(p.expression)});
  const FilmDesc f = test::film(16, 16);
  const auto session_ptr = finished_session(s, rs, f);
  Session& session = *session_ptr;
  const std::size_t n = 16 * 16;
  std::vector<float> combined(n * 4);
  session.read_pass("Combined", combined.data(), combined.size());
  std::vector<std::vector<float>> passes;
  for (const auto& p : kDefaultPathPasses) {
    ASSERT_EQ(session.pass_channels(std::string(p.name)), 3);
    passes.emplace_back(n * 3);
    session.read_pass(std::string(p.name), passes.back().data(), passes.back().size());
  }
  double mean[7] = {};
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      double sum = 0;
      for (std::size_t k = 0; k < passes.size(); ++k) {
        sum += passes[k][3 * i + c];
        if (c == 0) mean[k] += passes[k][3 * i] / n;
      }
      ASSERT_NEAR(sum, combined[4 * i + c], 1e-5 * combined[4 * i + c]) << "pixel " << i;
    }
  EXPECT_EQ(mean[4], 0.0);  // Caustic
  EXPECT_EQ(mean[5], 0.0);  // Glossy Direct
  EXPECT_EQ(mean[6], 0.0);  // Glossy Indirect
  EXPECT_EQ(mean[1], 0.0);  // Environment: the furnace is closed
  EXPECT_GT(mean[2], 0.2);  // Diffuse Direct includes the lamp
  EXPECT_GT(mean[3], 0.2);
}

TEST(PathPasses, ExpressionErrorsNameThePass) {
  RenderSettings rs;
  rs.passes.push_back({"Broken", PassType::PathClass, "C D (L"});
  try {
    Session session(emissive_furnace(0.5f, 0.5f), rs, test::film(4, 4));
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("Broken"), std::string::npos) << m;
    EXPECT_NE(m.find("position 6"), std::string::npos) << m;
  }
  rs.passes = {{"Combined", PassType::PathClass, "C L"}};
  EXPECT_THROW(Session(emissive_furnace(0.5f, 0.5f), rs, test::film(4, 4)), std::exception);
}

TEST(PathPasses, ClassificationDoesNotChangeCombined) {
  SceneDesc s = emissive_furnace(0.6f, 0.4f);
  RenderSettings rs;
  rs.samples = 8;
  const auto plain = render(s, rs, test::film(16, 16));
  rs.passes = {{"Direct", PassType::PathClass, "C D L"}, {"All", PassType::PathClass, "C .* L"}};
  EXPECT_EQ(render(s, rs, test::film(16, 16)), plain);  // same random numbers, same image
}

}  // namespace
}  // namespace strata

namespace strata {
namespace {

std::vector<float> read(Session& s, const std::string& name, int pixels) {
  std::vector<float> v(std::size_t(pixels) * s.pass_channels(name));
  s.read_pass(name, v.data(), v.size());
  return v;
}

TEST(CyclesPasses, LightSplitByFirstBounceRecombinesToCombined) {
  // Cycles' compositing rule: Combined = (DiffDir + DiffInd) x DiffCol + Emit + Env
  // (+ the glossy and transmission terms, zero here).
  SceneDesc s = emissive_furnace(0.6f, 0.3f);
  s.materials[0].base_color = {0.6f, 0.3f, 0.1f};
  LightDesc lamp;
  lamp.name = "Bulb";
  lamp.type = LightType::Point;
  lamp.radius = 0.1f;
  lamp.light_to_world = test::translation(0, 0, -1);
  lamp.power = {20, 20, 20};
  s.lights.push_back(lamp);
  RenderSettings rs;
  rs.samples = 16;
  for (PassType t : {PassType::DiffuseDirect, PassType::DiffuseIndirect, PassType::DiffuseColor,
                     PassType::GlossyDirect, PassType::Emission, PassType::Environment})
    rs.passes.push_back({std::string(blender_pass_name(t)), t, ""});
  const auto session_ptr = finished_session(s, rs, test::film(12, 12));
  Session& session = *session_ptr;
  const int n = 144;
  const auto combined = read(session, "Combined", n), dd = read(session, "DiffDir", n),
             di = read(session, "DiffInd", n), dc = read(session, "DiffCol", n), gd = read(session, "GlossDir", n),
             emit = read(session, "Emit", n), env = read(session, "Env", n);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      const float k = 3 * i + c;
      ASSERT_NEAR((dd[k] + di[k]) * dc[k] + emit[k] + env[k], combined[4 * i + c], 1e-4 * combined[4 * i + c]);
      ASSERT_NEAR(dc[k], (c == 0 ? 0.6f : c == 1 ? 0.3f : 0.1f), 1e-6f);
      ASSERT_GE(emit[k], 0.3f - 1e-6f);  // the furnace's own emission seen directly, plus the lamp
      ASSERT_EQ(gd[k], 0.0f);
    }
  int plain = 0;
  for (int i = 0; i < n; ++i) plain += std::abs(emit[3 * i] - 0.3f) < 1e-6f;
  EXPECT_GT(plain, n - 12);  // only the few pixels that see the lamp differ
}

TEST(DataPasses, DepthNormalUvAndIndices) {
  DirectLightScene d;
  d.scene.meshes[0].corner_uvs = {0, 0, 1, 0, 1, 1, 0, 0, 1, 1, 0, 1};  // the plane's two triangles
  d.scene.instances[0].pass_index = 7;
  d.scene.materials[0].pass_index = 3;
  for (PassType t : {PassType::Depth, PassType::Normal, PassType::UV, PassType::ObjectIndex,
                     PassType::MaterialIndex, PassType::DenoisingAlbedo})
    d.settings.passes.push_back({std::string(blender_pass_name(t)), t, ""});
  d.settings.samples = 4;
  const auto session_ptr = finished_session(d.scene, d.settings, d.film);
  Session& session = *session_ptr;
  const int n = d.film.width * d.film.height;
  const auto depth = read(session, "Depth", n), normal = read(session, "Normal", n), uv = read(session, "UV", n),
             ob = read(session, "IndexOB", n), ma = read(session, "IndexMA", n),
             albedo = read(session, "Denoising Albedo", n);
  for (int i = 0; i < n; ++i) {
    ASSERT_NEAR(depth[i], 10.0f, 1e-4f);  // the orthographic camera is 10 m above the plane
    ASSERT_NEAR(normal[3 * i + 2], 1.0f, 1e-6f);
    ASSERT_EQ(ob[i], 7.0f);
    ASSERT_EQ(ma[i], 3.0f);
    ASSERT_NEAR(albedo[3 * i], d.albedo, 1e-6f);
    ASSERT_NEAR(uv[3 * i + 2], 1.0f, 1e-6f);
  }
  // The plane spans 100 m with UVs 0..1: the centre pixel sees (0.5, 0.5).
  const int centre = (d.film.height / 2) * d.film.width + d.film.width / 2;
  EXPECT_NEAR(uv[3 * centre], 0.5f, 1e-3f);
  EXPECT_NEAR(uv[3 * centre + 1], 0.5f, 1e-3f);
}

TEST(DataPasses, TheWorldHasCyclesDepth) {
  SceneDesc s;
  s.camera = test::camera_looking_down(0, 0, 1, Projection::Perspective, 0.5);
  RenderSettings rs;
  rs.samples = 2;
  rs.passes.push_back({"Depth", PassType::Depth, ""});
  const auto session_ptr = finished_session(s, rs, test::film(4, 4));
  Session& session = *session_ptr;
  for (float v : read(session, "Depth", 16)) EXPECT_EQ(v, 1e10f);
}

}  // namespace
}  // namespace strata

namespace strata {
namespace {

double rel_mse(const std::vector<float>& a, const std::vector<float>& ref) {
  double e = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (i % 4 == 3) continue;
    const double d = a[i] - ref[i];
    e += d * d / (double(ref[i]) * ref[i] + 0.01);
    ++n;
  }
  return e / double(n);
}

TEST(AdaptiveSampling, SpendsSamplesWhereTheNoiseIs) {
  const SceneDesc s = ball_on_floor(1.0f, 0.3f);
  const FilmDesc f = test::film(32, 32);
  RenderSettings rs;
  rs.samples = 4096;
  rs.seed = 5;
  const auto reference = render(s, rs, f);
  rs.seed = 0;
  rs.samples = 512;
  const auto rays_of = [&](const RenderSettings& settings, std::vector<float>& px) {
    const auto session_ptr = finished_session(s, settings, f);
    Session& session = *session_ptr;
    px.resize(std::size_t(f.width) * f.height * 4);
    session.read_pass("Combined", px.data(), px.size());
    return session.progress().rays_traced;
  };
  std::vector<float> uniform, adaptive, adaptive_1thread;
  const auto uniform_rays = rays_of(rs, uniform);
  rs.use_adaptive_sampling = true;
  rs.adaptive_threshold = 0.005f;
  const auto adaptive_rays = rays_of(rs, adaptive);
  const double ray_ratio = double(adaptive_rays) / double(uniform_rays);
  EXPECT_LT(ray_ratio, 0.7) << "adaptive sampling saved nothing";
  // At equal cost (the same number of rays), adaptive sampling must not lose to
  // spreading the samples uniformly.
  RenderSettings equal_cost = rs;
  equal_cost.use_adaptive_sampling = false;
  equal_cost.samples = std::uint32_t(std::lround(512 * ray_ratio));
  const double e_uniform = rel_mse(render(s, equal_cost, f), reference), e_adaptive = rel_mse(adaptive, reference);
  EXPECT_LT(e_adaptive, 1.1 * e_uniform) << "adaptive " << e_adaptive << ", uniform at equal cost ("
                                          << equal_cost.samples << " spp) " << e_uniform;
  std::printf("adaptive: %.0f%% of the rays, relMSE %.3g against %.3g uniform at equal cost\n", 100 * ray_ratio,
              e_adaptive, e_uniform);
  rs.threads = 1;
  rays_of(rs, adaptive_1thread);
  EXPECT_EQ(adaptive, adaptive_1thread);  // the stopping decisions never depend on timing
  rs.adaptive_threshold = -1;
  EXPECT_THROW(Session(s, rs, f), std::exception);
}

}  // namespace
}  // namespace strata

namespace strata {
namespace {

TEST(CyclesPasses, DirectAndIndirectAreTheSumOverTheSumOfColor) {
  // Pixels that see two materials (a sphere's outline): Cycles writes Direct as the
  // pixel's light over the pixel's Color, so (DiffDir + DiffInd) x DiffCol is exactly
  // the diffuse light; dividing sample by sample would fall short at every outline.
  SceneDesc s = ball_on_floor(1.0f, 0.3f);
  MaterialDesc red;
  red.name = "Red";
  red.base_color = {0.9f, 0.1f, 0.1f};
  s.materials.push_back(red);
  s.instances[1].materials = {1};
  RenderSettings rs;
  rs.samples = 32;
  for (PassType t : {PassType::DiffuseDirect, PassType::DiffuseIndirect, PassType::DiffuseColor, PassType::Emission,
                     PassType::Environment})
    rs.passes.push_back({std::string(blender_pass_name(t)), t, ""});
  rs.passes.push_back({"Glossy", PassType::GlossyDirect, ""});  // its Color pass is not requested: hidden
  const auto session_ptr = finished_session(s, rs, test::film(32, 32));
  Session& session = *session_ptr;
  const int n = 32 * 32;
  const auto combined = read(session, "Combined", n), dd = read(session, "DiffDir", n),
             di = read(session, "DiffInd", n), dc = read(session, "DiffCol", n), emit = read(session, "Emit", n),
             env = read(session, "Env", n);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      const int k = 3 * i + c;
      ASSERT_NEAR((dd[k] + di[k]) * dc[k] + emit[k] + env[k], combined[4 * i + c], 2e-4 * combined[4 * i + c] + 1e-6)
          << "pixel " << i;
    }
  const auto names = session.pass_names();
  EXPECT_EQ(std::count(names.begin(), names.end(), std::string("__GlossCol")), 0);  // hidden
  EXPECT_THROW(read(session, "__GlossCol", n), std::exception);
}

TEST(CyclesPasses, FirstBounceLightIsSplitByTheLobesValuesNotByTheLobeSampled) {
  // A plane of half Lambert (albedo 0.8) and half sharp-ish GGX under a white world:
  // Cycles splits a BSDF-sampled path's light between the Diffuse, Glossy and
  // Transmission passes in proportion to each closure type's value in the sampled
  // direction (bsdf_eval_pass_diffuse_weight), so the diffuse light is exactly the
  // Lambert lobe's integral, 0.5 x 0.8: DiffDir = that / DiffCol = 1. Crediting the
  // whole sample to the lobe that was picked gives the diffuse pass a share of the
  // glossy highlight (the estimate stays unbiased for Combined only).
  SceneDesc s;
  s.meshes.push_back(test::plane_mesh("Floor", 40.0f));
  MaterialDesc m;
  m.name = "Half";
  ClosureDesc diffuse, glossy;
  diffuse.type = ClosureType::Diffuse;
  diffuse.weight = {0.5f, 0.5f, 0.5f};
  diffuse.roughness = 0;
  glossy.type = ClosureType::Glossy;
  glossy.weight = {0.5f, 0.5f, 0.5f};
  glossy.color = {0.9f, 0.9f, 0.9f};
  glossy.roughness = 0.6f;
  m.closures = {diffuse, glossy};
  s.materials.push_back(m);
  s.instances.push_back({"Floor", 0, identity_matrix(), {0}});
  // Seen at 70-80 degrees from the normal, where a rough GGX lobe's value and its
  // sampling density part the most (masking).
  s.camera = test::camera_looking_down(0, 0, 1, Projection::Perspective, 0.09);
  const double a = 75 * M_PI / 180;  // tilted about X from looking down
  s.camera.camera_to_world = {1, 0, 0, 0, 0, std::cos(a), -std::sin(a), 0, 0, std::sin(a), std::cos(a), 1, 0, 0, 0, 1};
  s.world.background = {1, 1, 1};
  RenderSettings rs;
  rs.samples = 256;
  for (PassType t : {PassType::DiffuseDirect, PassType::DiffuseIndirect, PassType::DiffuseColor,
                     PassType::GlossyDirect, PassType::GlossyIndirect, PassType::GlossyColor})
    rs.passes.push_back({std::string(blender_pass_name(t)), t, ""});
  const auto session_ptr = finished_session(s, rs, test::film(16, 16));
  Session& session = *session_ptr;
  const int n = 16 * 16;
  const auto combined = read(session, "Combined", n), dd = read(session, "DiffDir", n),
             di = read(session, "DiffInd", n), dc = read(session, "DiffCol", n), gd = read(session, "GlossDir", n),
             gi = read(session, "GlossInd", n), gc = read(session, "GlossCol", n);
  double diffuse_direct = 0;
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      const int k = 3 * i + c;
      ASSERT_NEAR(dd[k] * dc[k] + gd[k] * gc[k], combined[4 * i + c], 2e-4 * combined[4 * i + c]) << "pixel " << i;
      ASSERT_EQ(di[k], 0.0f);  // nothing to bounce off
      ASSERT_EQ(gi[k], 0.0f);
    }
    diffuse_direct += dd[3 * i] / n;
  }
  std::printf("DiffDir mean %.4f (exact 1)\n", diffuse_direct);
  EXPECT_NEAR(diffuse_direct, 1.0, 0.01);
}

TEST(PathTracer, NormalMappedRandomWalkLobesKeepTheirSamplesWeight) {
  // A flat normal map (object space, every texel (0.5, 0.5, 1): the mapped normal is the
  // plane's) on a Multiscatter GGX metal must render as the plane without it: bump
  // shadowing is 1 there. At normal-mapped points Strata re-evaluated the BSDF for the
  // sample's weight (to scale its diffuse lobes), and a random walk's eval is another
  // estimate, of another expectation (Cycles' walk counts later bounces' colour twice
  // in eval), so the mapped plane came out brighter.
  const auto path = std::filesystem::temp_directory_path() / "strata_flat_normal_map.exr";
  {
    const float texels[4 * 3] = {0.5f, 0.5f, 1.0f, 0.5f, 0.5f, 1.0f, 0.5f, 0.5f, 1.0f, 0.5f, 0.5f, 1.0f};
    auto out = OIIO::ImageOutput::create(path.string());
    const OIIO::ImageSpec spec(2, 2, 3, OIIO::TypeDesc::FLOAT);
    ASSERT_TRUE(out && out->open(path.string(), spec) && out->write_image(OIIO::TypeDesc::FLOAT, texels));
    out->close();
  }
  const auto render_plane = [&](bool mapped) {
    SceneDesc s;
    MeshDesc plane = test::plane_mesh("Plane", 20.0f);
    plane.corner_uvs = {0, 0, 1, 0, 1, 1, 0, 0, 1, 1, 0, 1};
    s.meshes.push_back(plane);
    MaterialDesc m;
    m.name = "Metal";
    ClosureDesc glossy;
    glossy.type = ClosureType::Glossy;
    glossy.distribution = Distribution::MultiscatterGGX;
    glossy.color = {0.5f, 0.5f, 0.5f};
    glossy.roughness = 0.8f;
    m.closures = {glossy};
    if (mapped) {
      TextureDesc t;
      t.name = "Flat";
      t.path = path.string();
      t.colorspace = "Non-Color";
      s.textures.push_back(t);
      m.normal_map.texture = 0;
      m.normal_map.space = NormalMapSpace::Object;
    }
    s.materials.push_back(m);
    s.instances.push_back({"Plane", 0, identity_matrix(), {0}});
    s.camera = test::camera_looking_down(0, 0, 2, Projection::Perspective, 0.5);
    s.world.background = {1, 1, 1};
    RenderSettings rs;
    rs.samples = 128;
    return mean_red(render(s, rs, test::film(16, 16)));
  };
  const double plain = render_plane(false), mapped = render_plane(true);
  std::printf("Multiscatter GGX metal under a white world: %.4f without, %.4f with the flat normal map\n", plain,
              mapped);
  EXPECT_NEAR(mapped / plain, 1.0, 0.005);
}

}  // namespace
}  // namespace strata
