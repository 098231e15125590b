// Texture filtering by the pixel footprint (pbrt-v4's approximate differentials):
// the camera's per-pixel change of a point on a plane, its UV footprint through the
// triangle's UVs, a minified checker rendering to its average at 1 spp, and magnified
// lookups unchanged from the finest level.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <filesystem>
#include <utility>
#include <vector>

#include "strata/camera/camera.h"
#include "strata/render/session.h"
#include "strata/scene/render_scene.h"
#include "strata/scene/surface_point.h"
#include "strata/texture/image_texture.h"
#include "support/test_scenes.h"

namespace strata {
namespace {

/// A size x size 8-bit checker of one-texel squares, black and white.
std::string write_checker(int size) {
  const auto path = std::filesystem::temp_directory_path() / ("strata_checker_" + std::to_string(size) + ".png");
  std::vector<unsigned char> pixels(std::size_t(size) * size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) pixels[std::size_t(y) * size + x] = (x + y) % 2 ? 255 : 0;
  auto out = OIIO::ImageOutput::create(path.string());
  OIIO::ImageSpec spec(size, size, 1, OIIO::TypeDesc::UINT8);
  EXPECT_TRUE(out && out->open(path.string(), spec) && out->write_image(OIIO::TypeDesc::UINT8, pixels.data()));
  out->close();
  return path.string();
}

/// A size x size 8-bit image of vertical stripes `width` texels wide, black first.
std::string write_stripes(int size, int width) {
  const auto path = std::filesystem::temp_directory_path() / ("strata_stripes_" + std::to_string(size) + ".png");
  std::vector<unsigned char> pixels(std::size_t(size) * size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) pixels[std::size_t(y) * size + x] = (x / width) % 2 ? 255 : 0;
  auto out = OIIO::ImageOutput::create(path.string());
  OIIO::ImageSpec spec(size, size, 1, OIIO::TypeDesc::UINT8);
  EXPECT_TRUE(out && out->open(path.string(), spec) && out->write_image(OIIO::TypeDesc::UINT8, pixels.data()));
  out->close();
  return path.string();
}

TextureDesc checker_desc(int size, TextureInterpolation interpolation) {
  TextureDesc d;
  d.name = "Checker";
  d.path = write_checker(size);
  d.colorspace = "Non-Color";
  d.interpolation = interpolation;
  return d;
}

/// A 2 x 2 plane at the origin facing +Z, UV 0..1 across it, with a diffuse material
/// whose Color is the checker; a camera at height `height` looking down, its frame
/// covering +-0.9 of the plane; a white world.
SceneDesc checker_plane(int texels, TextureInterpolation interpolation, double height) {
  SceneDesc s;
  MeshDesc plane = test::plane_mesh("Plane", 2.0f);
  plane.corner_uvs = {0, 0, 1, 0, 1, 1, 0, 0, 1, 1, 0, 1};
  s.meshes.push_back(plane);
  ClosureDesc diffuse;
  diffuse.roughness = 0;  // Lambert: a white world makes the pixel exactly its albedo
  diffuse.textures.push_back({ClosureInput::Color, 0, TextureOutput::Color});
  s.materials.push_back(MaterialDesc{"Checker", {}, {diffuse}});
  s.instances.push_back({"Plane", 0, test::translation(0, 0, 0), {0}});
  s.textures.push_back(checker_desc(texels, interpolation));
  s.camera = test::camera_looking_down(0, 0, height, Projection::Perspective, 0.9 / height);
  s.world.background = {1, 1, 1};
  return s;
}

std::vector<float> render(const SceneDesc& scene, const RenderSettings& settings, const FilmDesc& film) {
  Session session(scene, settings, film);
  session.start();
  while (!session.wait(1.0)) {
  }
  std::vector<float> px(std::size_t(film.width) * film.height * 4);
  session.read_pass("Combined", px.data(), px.size());
  return px;
}

/// Root mean square of the red channel's difference from `value`.
double rms_from(const std::vector<float>& px, double value) {
  double s = 0;
  for (std::size_t i = 0; i < px.size(); i += 4) s += (px[i] - value) * (px[i] - value);
  return std::sqrt(s / double(px.size() / 4));
}

TEST(PixelFootprint, FacingPlaneMovesByTheFrameStepTimesDistance) {
  const FilmDesc film = test::film(40, 20);
  for (const Projection projection : {Projection::Perspective, Projection::Orthographic}) {
    CameraDesc d = test::camera_looking_down(0, 0, 5, projection, 0.4);
    d.half_height = 0.2;
    const Camera camera(d, film, Vec3d(0.0));
    // Pixels are 0.02 frame units square; at depth 5 a perspective pixel is 0.1 wide.
    const float step = projection == Projection::Perspective ? 0.1f : 0.02f;
    for (const Vec3 p : {Vec3(0, 0, 0), Vec3(1.5f, -0.7f, 0)}) {  // centre and off-centre: a facing plane
      const PixelFootprint f = camera.pixel_footprint(p, Vec3(0, 0, 1));
      EXPECT_NEAR(f.dp_dx.x, step, 1e-5f);
      EXPECT_NEAR(f.dp_dy.y, step, 1e-5f);
      EXPECT_NEAR(f.dp_dx.y, 0.0f, 1e-5f);
      EXPECT_NEAR(length(Vec3(f.dp_dx.z, f.dp_dy.z, f.dp_dy.x)), 0.0f, 1e-5f);
    }
    // A plane tilted by 60 degrees about X stretches y by 1 / cos 60 at the centre
    // (perspective: less, 0.1933 here, as the neighbouring ray meets it nearer).
    const Vec3 n(0, -std::sin(1.0471976f), std::cos(1.0471976f));
    const PixelFootprint tilted = camera.pixel_footprint(Vec3(0, 0, 0), n);
    EXPECT_NEAR(length(tilted.dp_dy), projection == Projection::Perspective ? 0.19330f : 2 * step, 1e-4f);
    EXPECT_NEAR(dot(tilted.dp_dy, n), 0.0f, 1e-5f);
  }
}

TEST(PixelFootprint, SurfacePointsOfTexturedMaterialsMapItToUV) {
  std::vector<std::string> warnings;
  const SceneDesc s = checker_plane(8, TextureInterpolation::Linear, 4);
  // With more samples per pixel the footprint shrinks as pbrt-v4's, by
  // max(1/8, 1/sqrt(samples)): the samples themselves average the texture over the pixel.
  for (const auto& [samples, scale] : {std::pair{1u, 1.0f}, {16u, 0.25f}, {64u, 0.125f}, {1024u, 0.125f}}) {
    RenderSettings rs;
    rs.samples = samples;
    const RenderScene scene(s, test::film(32, 32), rs, warnings);
    Hit hit;
    hit.primitive = 1;
    hit.u = hit.v = 0.3f;
    const SurfacePoint sp = make_surface_point(scene, Ray{Vec3(0.3f, 0.6f, 4), Vec3(0, 0, -1)}, hit);
    // A pixel is 2 * 0.9 / 32 across the plane, which is 2 wide in UV 0..1.
    const float expected = 0.9f / 32 * scale;
    EXPECT_NEAR(sp.uv_footprint.du_dx, expected, 1e-5f) << samples << " samples";
    EXPECT_NEAR(sp.uv_footprint.dv_dy, expected, 1e-5f) << samples << " samples";
    EXPECT_NEAR(sp.uv_footprint.dv_dx, 0.0f, 1e-6f);
    EXPECT_NEAR(sp.uv_footprint.du_dy, 0.0f, 1e-6f);
  }
}

// 256 one-texel squares across 32 pixels (7.2 texels a pixel): the finest level
// aliases to black or white at 1 sample, the footprint's MIP levels give the average.
TEST(TextureFiltering, MinifiedCheckerRendersToItsAverageAtOneSample) {
  RenderSettings rs;
  rs.samples = 1;
  const FilmDesc film = test::film(32, 32);
  const double filtered = rms_from(render(checker_plane(256, TextureInterpolation::Linear, 4), rs, film), 0.5);
  // Closest interpolation stays a point lookup at the finest level (as Cycles').
  const double finest = rms_from(render(checker_plane(256, TextureInterpolation::Closest, 4), rs, film), 0.5);
  EXPECT_GT(finest, 0.3);
  EXPECT_LT(filtered, 0.02) << "finest-level RMS " << finest;
  EXPECT_LT(filtered, 0.05 * finest);
}

// Magnified lookups (footprints under a texel) stay at the finest level, unchanged.
TEST(TextureFiltering, MagnifiedLookupsMatchTheFinestLevel) {
  std::vector<std::string> warnings;
  const TextureSet set({checker_desc(8, TextureInterpolation::Linear), checker_desc(8, TextureInterpolation::Cubic)},
                       "", warnings);
  int compared = 0;
  for (std::uint32_t t = 0; t < 2; ++t)
    for (int i = 0; i < 200; ++i) {
      const float u = 0.013f + 0.0097f * float(i), v = 0.91f - 0.0043f * float(i);
      const float a = 0.37f * float(i);
      const float r = 0.2f / 8;  // a fifth of a texel
      const UvFootprint f{r * std::cos(a), r * std::sin(a), -r * std::sin(a), r * std::cos(a)};
      const TextureSample point = set.lookup(t, u, v), filtered = set.lookup(t, u, v, f);
      EXPECT_NEAR(filtered.color.x, point.color.x, 1e-6f) << "texture " << t << " at " << u << ", " << v;
      ++compared;
    }
  EXPECT_EQ(compared, 400);
  // A footprint of several texels does average (the same lookup code sees it).
  const UvFootprint wide{4.0f / 8, 0, 0, 4.0f / 8};
  EXPECT_NEAR(set.lookup(0, 0.3f, 0.3f, wide).color.x, 0.5f, 0.02f);
}

// Anisotropic filtering: a footprint 16 texels long along a stripe and half a texel
// across it (a floor seen at grazing, the stripes running away from the viewer) keeps
// the stripe, as the many finest-level samples under it would; an isotropic filter
// sized by the long axis would blur the stripes to grey (0.5).
TEST(TextureFiltering, ElongatedFootprintsBlurOnlyAlongTheirLength) {
  std::vector<std::string> warnings;
  TextureDesc d = checker_desc(64, TextureInterpolation::Linear);
  d.name = "Stripes";
  d.path = write_stripes(64, 4);
  const TextureSet set({d}, "", warnings);
  for (int i = 0; i < 16; ++i) {
    const float tilt = 0.002f * float(i - 8);  // the long axis within 1 degree of the stripes
    const float along = 16.0f / 64, across = 0.5f / 64;
    // d(u, v)/dx along the stripe (v), d(u, v)/dy across it (u).
    const UvFootprint f{along * tilt, along, across, -across * tilt};
    const float v = 0.3f + 0.02f * float(i);
    EXPECT_GT(set.lookup(0, 6.0f / 64, v, f).color.x, 0.9f) << "white stripe, footprint " << i;
    EXPECT_LT(set.lookup(0, 10.0f / 64, v, f).color.x, 0.1f) << "black stripe, footprint " << i;
  }
}

// An 8-bit sRGB image interpolates its stored values at the finest level, then
// linearises (as Cycles); its minified lookups give the mean of those finest-level
// lookups over the footprint, what Cycles' many samples average to. On a one-texel
// black and white checker that is 0.245, neither linear(0.5) = 0.214 (averaging stored
// values) nor 0.5 (averaging linearised texels).
TEST(TextureFiltering, MinifiedSrgbBytesAverageTheFinestLevelLookups) {
  const char* blender_ocio = "/usr/share/blender/datafiles/colormanagement/config.ocio";
  if (!std::filesystem::exists(blender_ocio)) GTEST_SKIP() << "no Blender OCIO config";
  std::vector<std::string> warnings;
  TextureDesc d = checker_desc(64, TextureInterpolation::Linear);
  d.colorspace = "sRGB";
  const TextureSet set({d}, blender_ocio, warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  // Halfway between a black and a white texel at the finest level: linear(0.5).
  EXPECT_NEAR(set.lookup(0, 1.0f / 64, 0.5f / 64).color.x, 0.2140f, 2e-3f);
  double mean = 0;
  const int n = 64 * 8;  // 8 x 8 points a texel
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) mean += set.lookup(0, (x + 0.5f) / n, (y + 0.5f) / n).color.x;
  mean /= double(n) * n;
  const UvFootprint wide{8.0f / 64, 0, 0, 8.0f / 64};
  EXPECT_NEAR(set.lookup(0, 0.3f, 0.6f, wide).color.x, mean, 0.005) << "finest-level mean " << mean;
  EXPECT_GT(mean, 0.23);  // not the stored values' average, linear(0.5)
  EXPECT_LT(mean, 0.26);  // nor the linear texels' 0.5
}

}  // namespace
}  // namespace strata
