// Lamps: Blender/Cycles power-to-radiance conversion, and every light's sample()
// against the pdf that intersect() / eval_distant() give for the same direction.
#include "strata/light/light.h"

#include <gtest/gtest.h>

#include <cmath>

#include "strata/light/light_sampler.h"
#include "strata/math/frame.h"
#include "strata/math/rng.h"
#include "support/chi2.h"

namespace strata {
namespace {

Matrix4d translation(double x, double y, double z) { return {1, 0, 0, x, 0, 1, 0, y, 0, 0, 1, z, 0, 0, 0, 1}; }

LightDesc lamp(LightType type, double height, float power) {
  LightDesc d;
  d.name = "lamp";
  d.type = type;
  d.light_to_world = translation(0, 0, height);  // emits along -Z: down towards the origin
  d.power = {power, power, power};
  return d;
}

/// Irradiance at the origin on a surface facing +Z, by Monte Carlo over sample().
double irradiance_at_origin(const Light& l, int n = 200000) {
  Pcg32 rng(1, 1);
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const auto s = l.sample({0, 0, 0}, rng.next_float(), rng.next_float());
    if (!s) continue;
    sum += s->radiance.x * std::max(0.0f, s->wi.z) / s->pdf;
  }
  return sum / n;
}

TEST(LightUnits, PointLightWithoutRadiusHasIntensityPowerOver4Pi) {
  const Light l = make_light(lamp(LightType::Point, 2.0, float(4 * M_PI)), {});
  const auto s = l.sample({0, 0, 0}, 0.5f, 0.5f);
  ASSERT_TRUE(s && s->is_delta);
  EXPECT_NEAR(s->radiance.x, 1.0 / 4.0, 1e-6);  // I = 1 W/sr at distance 2
  EXPECT_NEAR(s->wi.z, 1.0f, 1e-6f);
}

TEST(LightUnits, PointLightWithRadiusKeepsItsIntensity) {
  LightDesc d = lamp(LightType::Point, 5.0, 100.0f);
  d.radius = 0.1f;
  const Light l = make_light(d, {});
  EXPECT_NEAR(l.emission.x, 100.0 / (4 * M_PI * M_PI * 0.01), 1e-3);
  // Far away it must look like a point of intensity P / (4 pi).
  EXPECT_NEAR(irradiance_at_origin(l), 100.0 / (4 * M_PI) / 25.0, 2e-3 * 100.0 / (4 * M_PI) / 25.0 + 1e-4);
}

TEST(LightUnits, SphereLightsTooSmallForFloatAreThePointLightTheyLookLike) {
  // Radius 1e-20: P / (4 pi^2 r^2) overflows float; rendered as a point light.
  LightDesc d = lamp(LightType::Point, 2.0, float(4 * M_PI));
  d.radius = 1e-20f;
  const Light tiny = make_light(d, {});
  EXPECT_TRUE(tiny.is_delta());
  EXPECT_NEAR(irradiance_at_origin(tiny, 100), 0.25, 1e-6);
  // Radius 1e-15 seen from 1e5: the sphere's solid-angle pdf overflows there, so the
  // sample falls back to the point it looks like instead of radiance / inf.
  d = lamp(LightType::Point, 1e5, float(4 * M_PI));
  d.radius = 1e-15f;
  const Light far = make_light(d, {});
  EXPECT_FALSE(far.is_delta());
  const double e = irradiance_at_origin(far, 1000);
  EXPECT_TRUE(std::isfinite(e));
  EXPECT_NEAR(e, 1e-10, 1e-15);
}

TEST(LightUnits, DegenerateLampsEmitNothingInsteadOfFailing) {
  LightDesc area = lamp(LightType::Area, 2.0, 50.0f);
  area.size_x = area.size_y = 0;
  EXPECT_EQ(luminance(make_light(area, {}).emission), 0.0f);
  area.size_x = area.size_y = 1e-25f;  // radiance overflows float
  EXPECT_EQ(luminance(make_light(area, {}).emission), 0.0f);
  LightDesc spot = lamp(LightType::Spot, 2.0, 50.0f);
  spot.light_to_world[2] = spot.light_to_world[6] = spot.light_to_world[10] = 0;  // no Z axis
  EXPECT_EQ(luminance(make_light(spot, {}).emission), 0.0f);
}

TEST(LightUnits, AreaLightRadianceIsPowerOverFourTimesArea) {
  LightDesc d = lamp(LightType::Area, 10.0, 80.0f);
  d.shape = AreaShape::Rectangle;
  d.size_x = 2.0f;
  d.size_y = 1.0f;
  // Object scale (x3 in X) enlarges the lamp and lowers its radiance, as in Cycles.
  d.light_to_world = {3, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 10, 0, 0, 0, 1};
  const Light l = make_light(d, {});
  EXPECT_NEAR(l.area, 6.0f, 1e-5f);
  EXPECT_NEAR(l.emission.x, 80.0 / (4 * 6.0), 1e-5);
  // Irradiance 10 m below: E = L * integral over the lamp of d^2 / r^4 (both cosines d / r).
  double exact = 0;
  const int n = 600;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = ((i + 0.5) / n - 0.5) * 6.0, y = ((j + 0.5) / n - 0.5) * 1.0;
      const double r2 = x * x + y * y + 100.0;
      exact += 100.0 / (r2 * r2) * (6.0 / n) * (1.0 / n);
    }
  exact *= 80.0 / (4 * 6.0);
  EXPECT_NEAR(irradiance_at_origin(l), exact, 0.005 * exact);
  d.shape = AreaShape::Disk;
  EXPECT_NEAR(make_light(d, {}).area, M_PI / 4 * 2.0 * 2.0 * 3.0, 1e-4);  // disk: size_x both ways
}

TEST(LightUnits, AreaLightIsOneSided) {
  const Light l = make_light(lamp(LightType::Area, -1.0, 10.0f), {});  // below the origin, emitting down
  EXPECT_FALSE(l.sample({0, 0, 0}, 0.5f, 0.5f).has_value());
  EXPECT_FALSE(l.intersect(Ray{{0, 0, 0}, {0, 0, -1}, 0, 100}, 100).has_value());
}

TEST(LightUnits, SunIrradianceEqualsItsStrength) {
  for (const float angle : {0.0f, 0.00918f, 0.2f, 1.0f}) {
    LightDesc d = lamp(LightType::Sun, 0.0, 3.0f);
    d.angle = angle;
    const Light l = make_light(d, {});
    const double e = irradiance_at_origin(l, 100000);
    // Uniform radiance over the cone gives E at normal incidence exactly.
    EXPECT_NEAR(e, 3.0, 3.0 * 2e-3) << "angle " << angle;
  }
}

TEST(LightUnits, SpotConeAndBlend) {
  LightDesc d = lamp(LightType::Spot, 1.0, float(4 * M_PI));
  d.spot_size = float(M_PI / 2);  // 45 degrees half angle
  d.spot_blend = 0.5f;
  const Light l = make_light(d, {});
  const auto on_axis = l.sample({0, 0, 0}, 0.5f, 0.5f);
  ASSERT_TRUE(on_axis);
  EXPECT_NEAR(on_axis->radiance.x, 1.0, 1e-5);  // cos(0) * I / 1^2
  EXPECT_FALSE(l.sample({2, 0, 0}, 0.5f, 0.5f).has_value());  // 63 degrees: outside
  // Inside the blend zone the falloff is smoothstep times cos.
  const float cos_spot = std::cos(float(M_PI / 4)), smooth = (1 - cos_spot) * 0.5f;
  const Vec3 p{std::tan(0.7f), 0, 0};  // 0.7 rad off axis
  const auto s = l.sample(p, 0.5f, 0.5f);
  ASSERT_TRUE(s);
  const float a = std::cos(0.7f), t = (a - cos_spot) / smooth;
  EXPECT_NEAR(s->radiance.x * length_squared(p - Vec3{0, 0, 1}), a * t * t * (3 - 2 * t), 1e-4);
}

TEST(LightUnits, NonFiniteInputIsRejectedWithTheName) {
  LightDesc d = lamp(LightType::Point, 1.0, 1.0f);
  d.name = "Broken Lamp";
  d.power.g = NAN;
  try {
    make_light(d, {});
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("Broken Lamp"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------
// sample() against the pdf of the same direction, by χ² over the sphere of
// directions seen from the shading point, and pointwise.

void expect_sampling_matches_pdf(const Light& l, const Vec3& p, const char* what) {
  const int tb = 64, pb = 64;
  // Aim the sphere's pole at the light so its small solid angle spans many bins.
  const Vec3 axis = l.type == LightType::Sun ? -l.direction : normalize(l.position - p);
  const Frame f = Frame::from_normal(axis);
  auto pdf_of = [&](const Vec3& dir) -> double {
    if (l.type == LightType::Sun) {
      const auto h = l.eval_distant(dir);
      return h ? h->pdf : 0.0;
    }
    const auto h = l.intersect(Ray{p, dir, 0, std::numeric_limits<float>::infinity()},
                               std::numeric_limits<float>::infinity());
    return h ? h->pdf : 0.0;
  };
  // Bins in theta are squeezed towards the pole: theta = pi * s^4 for s uniform.
  auto bin_of = [&](const Vec3& world) {
    const Vec3 d = f.to_local(world);
    const double theta = std::acos(std::clamp(double(d.z), -1.0, 1.0));
    const double s = std::pow(theta / M_PI, 0.25);
    double phi = std::atan2(d.y, d.x);
    if (phi < 0) phi += 2 * M_PI;
    return std::min(tb - 1, int(s * tb)) * pb + std::min(pb - 1, int(phi / (2 * M_PI) * pb));
  };
  std::vector<double> expected(tb * pb, 0.0);
  const int sub = 12;  // the pdf jumps at the light's silhouette: integrate finely
  for (int ti = 0; ti < tb; ++ti)
    for (int pi = 0; pi < pb; ++pi) {
      double sum = 0;
      for (int a = 0; a < sub; ++a)
        for (int b = 0; b < sub; ++b) {
          const double s0 = double(ti) / tb, s1 = double(ti + 1) / tb;
          const double s = s0 + (a + 0.5) / sub * (s1 - s0);
          const double theta = M_PI * std::pow(s, 4), dtheta = M_PI * 4 * std::pow(s, 3) * (s1 - s0);
          const double phi = (pi + (b + 0.5) / sub) * 2 * M_PI / pb;
          const Vec3 local{float(std::sin(theta) * std::cos(phi)), float(std::sin(theta) * std::sin(phi)),
                           float(std::cos(theta))};
          sum += pdf_of(f.to_world(local)) * std::sin(theta) * dtheta * (2 * M_PI / pb) / sub;
        }
      expected[std::size_t(ti) * pb + pi] = sum / sub;
    }
  Pcg32 rng(31, 32);
  int pointwise_failures = 0;
  const auto r = test::chi2_test(
      [&] {
        const auto s = l.sample(p, rng.next_float(), rng.next_float());
        if (!s) return -1;
        const double q = pdf_of(s->wi);
        if (std::abs(q - s->pdf) > 2e-3 * s->pdf) ++pointwise_failures;
        return bin_of(s->wi);
      },
      expected, 100000);
  EXPECT_GT(r.p_value, 1e-4) << what << ": " << r.summary();
  EXPECT_LT(r.escaped, 1e-3) << what;
  EXPECT_LT(pointwise_failures, 20) << what << ": pdf of a sampled direction differs from intersect()'s";
}

TEST(LightSampling, AreaRectangleMatchesPdf) {
  LightDesc d = lamp(LightType::Area, 1.0, 10.0f);
  d.shape = AreaShape::Rectangle;
  d.size_x = 1.5f;
  d.size_y = 0.5f;
  expect_sampling_matches_pdf(make_light(d, {}), {0.3f, -0.2f, 0}, "rectangle");
}

// Beyond kSolidAngleSamplingDiagonals the rectangle is sampled by area: its pdf varies
// over the lamp (d^2 / (A cos)) where the solid-angle pdf is one constant, and
// intersect() must give the same pdf for the same direction.
TEST(LightSampling, FarRectangleIsAreaSampledAndMatchesPdf) {
  LightDesc d = lamp(LightType::Area, 1.0, 10.0f);
  d.shape = AreaShape::Rectangle;
  d.size_x = 0.3f;
  d.size_y = 0.4f;  // diagonal 0.5: solid-angle sampling within 1.0 of the centre
  const Light l = make_light(d, {});
  const auto pdf_spread = [&](const Vec3& p) {
    const auto a = l.sample(p, 0.05f, 0.05f), b = l.sample(p, 0.95f, 0.95f);
    EXPECT_TRUE(a && b);
    return a && b ? std::abs(a->pdf / b->pdf - 1.0f) : 0.0f;
  };
  const Vec3 near{0.2f, 0, 0.1f}, far{0.4f, 0, -0.02f};  // 0.92 and 1.10 from the lamp's centre (z = 1)
  EXPECT_LT(pdf_spread(near), 1e-4f) << "solid-angle sampling: one pdf for every direction";
  EXPECT_GT(pdf_spread(far), 0.05f) << "area sampling: the pdf follows d^2 / cos";
  const auto s = l.sample(far, 0.3f, 0.6f);
  ASSERT_TRUE(s);
  const float cos_l = -dot(l.direction, s->wi);
  EXPECT_NEAR(s->pdf, s->distance * s->distance / (l.area * cos_l), 1e-4f * s->pdf);
  expect_sampling_matches_pdf(l, far, "far rectangle");
}

TEST(LightSampling, AreaEllipseMatchesPdf) {
  LightDesc d = lamp(LightType::Area, 1.0, 10.0f);
  d.shape = AreaShape::Ellipse;
  d.size_x = 2.0f;
  d.size_y = 0.7f;
  expect_sampling_matches_pdf(make_light(d, {}), {0.5f, 0.1f, 0}, "ellipse");
}

TEST(LightSampling, PointWithRadiusMatchesPdf) {
  LightDesc d = lamp(LightType::Point, 1.0, 10.0f);
  d.radius = 0.4f;
  expect_sampling_matches_pdf(make_light(d, {}), {0.2f, 0.1f, 0}, "point");
}

TEST(LightSampling, SunMatchesPdf) {
  LightDesc d = lamp(LightType::Sun, 0.0, 1.0f);
  d.angle = 0.3f;
  d.light_to_world = {1, 0, 0, 0, 0, 0.8, -0.6, 0, 0, 0.6, 0.8, 0, 0, 0, 0, 1};
  expect_sampling_matches_pdf(make_light(d, {}), {0, 0, 0}, "sun");
}

TEST(LightSampling, EmissiveTriangleMatchesPdf) {
  const EmissiveTriangle tri{{-0.5f, -0.3f, 1.0f}, {1.2f, 0.1f, 0.2f}, {0.2f, 0.9f, -0.1f}, Rgb(2.0f), 0};
  EmissiveTriangle t = tri;
  t.area = 0.5f * length(cross(t.e1, t.e2));
  LightDesc d = lamp(LightType::Point, 3.0, 5.0f);
  const LightSampler sampler({make_light(d, {})}, {t}, 1.0f);
  const Vec3 p{0.1f, 0.1f, 0};
  // Möller–Trumbore, for the pdf a BSDF ray would see.
  auto pdf_of = [&](const Vec3& dir) -> double {
    const Vec3 pv = cross(dir, t.e2);
    const float det = dot(t.e1, pv);
    if (std::abs(det) < 1e-12f) return 0;
    const Vec3 tv = p - t.p0;
    const float u = dot(tv, pv) / det;
    const Vec3 qv = cross(tv, t.e1);
    const float v = dot(dir, qv) / det;
    const float dist = dot(t.e2, qv) / det;
    if (u < 0 || v < 0 || u + v > 1 || dist <= 0) return 0;
    const float cos_l = std::abs(dot(normalize(cross(t.e1, t.e2)), dir));
    return sampler.pmf(p, {}, 1) * dist * dist / (t.area * cos_l);
  };
  Pcg32 rng(41, 42);
  const int tb = 32, pb = 32;
  const Vec3 centre = t.p0 + (t.e1 + t.e2) * (1.0f / 3);
  const Frame f = Frame::from_normal(normalize(centre - p));
  auto bin_of = [&](const Vec3& w) {
    const Vec3 d = f.to_local(w);
    const double theta = std::acos(std::clamp(double(d.z), -1.0, 1.0));
    double phi = std::atan2(d.y, d.x);
    if (phi < 0) phi += 2 * M_PI;
    return std::min(tb - 1, int(theta / (M_PI / 2) * tb)) * pb + std::min(pb - 1, int(phi / (2 * M_PI) * pb));
  };
  std::vector<double> expected(tb * pb, 0.0);
  const int sub = 16;
  for (int ti = 0; ti < tb; ++ti)
    for (int pi = 0; pi < pb; ++pi) {
      double s = 0;
      for (int a = 0; a < sub; ++a)
        for (int b = 0; b < sub; ++b) {
          const double theta = (ti + (a + 0.5) / sub) * (M_PI / 2) / tb, phi = (pi + (b + 0.5) / sub) * 2 * M_PI / pb;
          const Vec3 local{float(std::sin(theta) * std::cos(phi)), float(std::sin(theta) * std::sin(phi)),
                           float(std::cos(theta))};
          s += pdf_of(f.to_world(local)) * std::sin(theta);
        }
      expected[std::size_t(ti) * pb + pi] = s * (M_PI / 2 / tb) * (2 * M_PI / pb) / (sub * sub);
    }
  int triangle_samples = 0;
  const auto r = test::chi2_test(
      [&] {
        for (;;) {  // condition on choosing the triangle: skip the point lamp
          const auto es = sampler.sample(p, {}, rng.next_float(), rng.next_float(), rng.next_float());
          if (!es || es->emitter == 0) continue;
          ++triangle_samples;
          EXPECT_NEAR(es->sample.pdf, pdf_of(es->sample.wi), 2e-3 * es->sample.pdf);
          return bin_of(es->sample.wi);
        }
      },
      [&] {
        auto e = expected;
        const double pmf = sampler.pmf(p, {}, 1);
        for (double& x : e) x /= pmf;  // conditioned on the triangle
        return e;
      }(),
      100000);
  EXPECT_GT(r.p_value, 1e-4) << r.summary();
  // Selection: probability proportional to power (point lamp P vs triangle 2 pi L A).
  const double wp = luminance(Rgb(5.0f)), wt = 2 * M_PI * 2.0 * t.area;
  EXPECT_NEAR(sampler.pmf(p, {}, 0), wp / (wp + wt), 1e-5);
  EXPECT_NEAR(sampler.pmf(p, {}, 1), wt / (wp + wt), 1e-5);
}

}  // namespace
}  // namespace strata
