// Texture lookups through TextureSet on a generated 2x2 8-bit PNG: texel values,
// sRGB linearised with Blender's OCIO config and Non-Color not, extension modes,
// a missing file pink with a warning naming the image.
#include "strata/texture/image_texture.h"

#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

namespace strata {
namespace {

const char* kBlenderOcio = "/usr/share/blender/datafiles/colormanagement/config.ocio";

std::string write_png() {
  const auto path = std::filesystem::temp_directory_path() / "strata_texture_test.png";
  // Row 0 at the top: red, green / blue, grey 128.
  const unsigned char pixels[] = {255, 0, 0, 0, 255, 0, 0, 0, 255, 128, 128, 128};
  auto out = OIIO::ImageOutput::create(path.string());
  OIIO::ImageSpec spec(2, 2, 3, OIIO::TypeDesc::UINT8);
  EXPECT_TRUE(out && out->open(path.string(), spec) && out->write_image(OIIO::TypeDesc::UINT8, pixels));
  out->close();
  return path.string();
}

float srgb_to_linear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

TextureDesc desc(const std::string& path, const char* colorspace, TextureExtension ext) {
  TextureDesc d;
  d.name = "Checker";
  d.path = path;
  d.colorspace = colorspace;
  d.extension = ext;
  d.interpolation = TextureInterpolation::Closest;
  return d;
}

TEST(ImageTexture, TexelsAndColourSpaces) {
  if (!std::filesystem::exists(kBlenderOcio)) GTEST_SKIP() << "no Blender OCIO config";
  const std::string png = write_png();
  std::vector<std::string> warnings;
  TextureSet set({desc(png, "sRGB", TextureExtension::Repeat), desc(png, "Non-Color", TextureExtension::Repeat)},
                 kBlenderOcio, warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  // Blender UV: v up, so the top-left texel (red) is at (0.25, 0.75).
  const TextureSample red = set.lookup(1, 0.25f, 0.75f), grey_raw = set.lookup(1, 0.75f, 0.25f);
  EXPECT_NEAR(red.color.x, 1.0f, 1e-4f);
  EXPECT_NEAR(red.color.y, 0.0f, 1e-4f);
  EXPECT_NEAR(grey_raw.color.x, 128.0f / 255.0f, 1e-4f);  // Non-Color: stored values
  const TextureSample grey_lin = set.lookup(0, 0.75f, 0.25f);
  EXPECT_NEAR(grey_lin.color.x, srgb_to_linear(128.0f / 255.0f), 2e-3f);  // sRGB: linearised
  EXPECT_NEAR(set.lookup(0, 0.25f, 0.25f).color.z, 1.0f, 1e-3f);  // blue, bottom-left
  // REPEAT wraps: u + 1 gives the same texel.
  EXPECT_NEAR(set.lookup(1, 1.25f, 0.75f).color.x, 1.0f, 1e-4f);
  EXPECT_EQ(set.lookup(1, 0.25f, 0.75f).alpha, 1.0f);
}

// Grey, grey + alpha and RGBA files become RGBA as Cycles reads them: grey into all
// three colour channels, alpha 1 where the file has none, straight alpha kept.
TEST(ImageTexture, GreyAndAlphaChannelsBecomeRgba) {
  const auto dir = std::filesystem::temp_directory_path();
  // One 2x1 row per layout: texel 0, then texel 1.
  const float grey[] = {0.25f, 0.75f}, grey_alpha[] = {0.25f, 0.5f, 0.75f, 1.0f},
              rgba[] = {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f, 0.7f, 0.8f};
  std::vector<TextureDesc> descs;
  for (const auto& [channels, pixels] : {std::pair<int, const float*>{1, grey}, {2, grey_alpha}, {4, rgba}}) {
    const std::string path = (dir / ("strata_texture_test_" + std::to_string(channels) + ".exr")).string();
    auto out = OIIO::ImageOutput::create(path);
    OIIO::ImageSpec spec(2, 1, channels, OIIO::TypeDesc::FLOAT);
    ASSERT_TRUE(out && out->open(path, spec) && out->write_image(OIIO::TypeDesc::FLOAT, pixels));
    out->close();
    descs.push_back(desc(path, "Non-Color", TextureExtension::Clip));
  }
  {  // and an 8-bit grey PNG, as Blender saves a BW image
    const std::string path = (dir / "strata_texture_test_grey8.png").string();
    const unsigned char bytes[] = {64, 191};
    auto out = OIIO::ImageOutput::create(path);
    OIIO::ImageSpec spec(2, 1, 1, OIIO::TypeDesc::UINT8);
    ASSERT_TRUE(out && out->open(path, spec) && out->write_image(OIIO::TypeDesc::UINT8, bytes));
    out->close();
    descs.push_back(desc(path, "Non-Color", TextureExtension::Clip));
  }
  std::vector<std::string> warnings;
  const TextureSet set(descs, "", warnings);
  const auto expect = [&](std::uint32_t t, float u, Rgb c, float a) {
    const TextureSample s = set.lookup(t, u, 0.5f);
    EXPECT_NEAR(s.color.x, c.x, 1e-6f) << t << " " << u;
    EXPECT_NEAR(s.color.y, c.y, 1e-6f) << t << " " << u;
    EXPECT_NEAR(s.color.z, c.z, 1e-6f) << t << " " << u;
    EXPECT_NEAR(s.alpha, a, 1e-6f) << t << " " << u;
  };
  expect(0, 0.25f, Rgb(0.25f), 1.0f);
  expect(0, 0.75f, Rgb(0.75f), 1.0f);
  expect(1, 0.25f, Rgb(0.25f), 0.5f);
  expect(1, 0.75f, Rgb(0.75f), 1.0f);
  expect(2, 0.25f, Rgb(0.1f, 0.2f, 0.3f), 0.4f);
  expect(2, 0.75f, Rgb(0.5f, 0.6f, 0.7f), 0.8f);
  expect(3, 0.25f, Rgb(64.0f / 255.0f), 1.0f);
  expect(3, 0.75f, Rgb(191.0f / 255.0f), 1.0f);
}

// Cycles keeps an 8-bit sRGB image as bytes and linearises after interpolating:
// halfway between red (255, 0, 0) and green (0, 255, 0) red is linear(0.5) = 0.214,
// not 0.5 (what interpolating linearised texels gives; 5 % brighter R and B on the
// checker sphere of blend_scenes/materials.blend before this).
TEST(ImageTexture, SrgbBytesInterpolateBeforeLinearising) {
  if (!std::filesystem::exists(kBlenderOcio)) GTEST_SKIP() << "no Blender OCIO config";
  const std::string png = write_png();
  std::vector<std::string> warnings;
  TextureDesc d = desc(png, "sRGB", TextureExtension::Repeat);
  d.interpolation = TextureInterpolation::Linear;
  TextureSet set({d}, kBlenderOcio, warnings);
  const TextureSample mid = set.lookup(0, 0.5f, 0.75f);
  EXPECT_NEAR(mid.color.x, srgb_to_linear(0.5f), 2e-3f);
  EXPECT_NEAR(mid.color.y, srgb_to_linear(0.5f), 2e-3f);
}

/// A one-colour-space OCIO config besides scene linear: "Curve", stored = linear^(1/e).
void write_power_config(const std::filesystem::path& path, int exponent) {
  std::ofstream f(path);
  f << "ocio_profile_version: 1\nsearch_path: \"\"\nstrictparsing: true\n"
       "roles:\n  scene_linear: Linear\n  default: Linear\n"
       "displays:\n  sRGB:\n    - !<View> {name: Raw, colorspace: Linear}\n"
       "colorspaces:\n"
       "  - !<ColorSpace>\n    name: Linear\n    isdata: false\n"
       "  - !<ColorSpace>\n    name: Curve\n    isdata: false\n"
       "    to_reference: !<ExponentTransform> {value: ["
    << exponent << ", " << exponent << ", " << exponent << ", 1]}\n";
}

// The config is parsed once per process: a file changed since is read again.
TEST(ImageTexture, AChangedColourConfigIsReadAgain) {
  const std::string png = write_png();
  const auto config = std::filesystem::temp_directory_path() / "strata_texture_test.ocio";
  const float grey = 128.0f / 255.0f;
  std::vector<std::string> warnings;
  write_power_config(config, 2);
  const TextureSet squared({desc(png, "Curve", TextureExtension::Repeat)}, config.string(), warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_NEAR(squared.lookup(0, 0.75f, 0.25f).color.x, grey * grey, 1e-4f);
  const TextureSet again({desc(png, "Curve", TextureExtension::Repeat)}, config.string(), warnings);
  EXPECT_NEAR(again.lookup(0, 0.75f, 0.25f).color.x, grey * grey, 1e-4f);
  write_power_config(config, 3);
  // A later modification time, whatever the file system's clock resolution.
  std::filesystem::last_write_time(config, std::filesystem::last_write_time(config) + std::chrono::seconds(2));
  const TextureSet cubed({desc(png, "Curve", TextureExtension::Repeat)}, config.string(), warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_NEAR(cubed.lookup(0, 0.75f, 0.25f).color.x, grey * grey * grey, 1e-4f);
  std::filesystem::remove(config);
}

TEST(ImageTexture, ExtensionModes) {
  const std::string png = write_png();
  std::vector<std::string> warnings;
  TextureSet set({desc(png, "Non-Color", TextureExtension::Clip), desc(png, "Non-Color", TextureExtension::Extend)},
                 "", warnings);
  const TextureSample clipped = set.lookup(0, 1.25f, 0.75f);
  EXPECT_EQ(clipped.color.x, 0.0f);
  EXPECT_EQ(clipped.alpha, 0.0f);
  EXPECT_NEAR(set.lookup(1, 1.25f, 0.75f).color.y, 1.0f, 1e-4f);  // EXTEND: the edge texel (green)
}

TEST(ImageTexture, MissingFileIsPinkWithAWarning) {
  std::vector<std::string> warnings;
  TextureSet set({desc("/nonexistent/strata/none.png", "sRGB", TextureExtension::Repeat)}, "", warnings);
  ASSERT_FALSE(warnings.empty());
  bool named = false;
  for (const auto& w : warnings) named |= w.find("'Checker'") != std::string::npos && w.find("pink") != std::string::npos;
  EXPECT_TRUE(named);
  EXPECT_TRUE(set.missing(0));
  const TextureSample s = set.lookup(0, 0.3f, 0.3f);
  EXPECT_EQ(s.color.x, 1.0f);
  EXPECT_EQ(s.color.y, 0.0f);
  EXPECT_EQ(s.color.z, 1.0f);
}

// UDIM: tile 1001 + u + 10 v holds [u, u + 1) x [v, v + 1), looked up relative to
// it; where there is no tile (none at 1011 here, or u outside 0-9) it is pink, as in
// Cycles. The 2 x 2 image's top-left texel is red, its top-right green.
TEST(ImageTexture, UdimTilesCoverTheirUnitSquares) {
  const std::string png = write_png();
  std::vector<std::string> warnings;
  TextureDesc tile_a = desc(png, "Non-Color", TextureExtension::Repeat), tile_b = tile_a, udim = tile_a;
  tile_b.path = "/nonexistent/strata/tile.1012.png";  // a tile whose file is missing: pink, named
  udim.path.clear();
  udim.udim_tiles = {{1012, 1}, {1002, 0}};
  const TextureSet set({tile_a, tile_b, udim}, "", warnings);
  const auto is_pink = [](const TextureSample& s) { return s.color.x == 1 && s.color.y == 0 && s.color.z == 1; };
  EXPECT_NEAR(set.lookup(2, 1.25f, 0.75f).color.x, 1.0f, 1e-4f);  // tile 1002, its top-left: red
  EXPECT_NEAR(set.lookup(2, 1.75f, 0.75f).color.y, 1.0f, 1e-4f);  // its top-right: green
  EXPECT_NEAR(set.lookup(2, 1.75f, 0.75f).color.x, 0.0f, 1e-4f);
  EXPECT_TRUE(is_pink(set.lookup(2, 0.25f, 0.75f)));   // tile 1001: none
  EXPECT_TRUE(is_pink(set.lookup(2, 1.25f, 1.75f)));   // tile 1012: its file is missing
  EXPECT_TRUE(is_pink(set.lookup(2, -0.25f, 0.75f)));  // left of the tiles
  EXPECT_TRUE(is_pink(set.lookup(2, 11.25f, 0.75f)));  // u past column 9 is no tile
  EXPECT_FALSE(set.missing(2));
  int named = 0;
  for (const auto& w : warnings) named += w.find("tile.1012.png") != std::string::npos;
  EXPECT_EQ(named, 1);
  // Tiles must be plain images and numbers from 1001.
  TextureDesc bad = udim;
  bad.udim_tiles = {{1000, 0}};
  EXPECT_THROW(TextureSet({tile_a, bad}, "", warnings), std::exception);
  bad.udim_tiles = {{1001, 1}};
  EXPECT_THROW(TextureSet({tile_a, bad}, "", warnings), std::exception);
}

}  // namespace
}  // namespace strata
