// Finest-level lookups without the texture system (texture/finest_level_image.h):
// a TextureSet told that a texture is read at its finest level (normal maps) must
// return, for every lookup without a footprint, exactly the bits OpenImageIO's
// TextureSystem returns: float and 8-bit sRGB images, power-of-two and other sizes,
// every extension, coordinates inside, outside and on texel centres and edges.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>  // getpid

#include "strata/math/rng.h"
#include "strata/texture/finest_level_image.h"
#include "strata/texture/image_texture.h"

namespace strata {
namespace {

const char* kBlenderOcio = "/usr/share/blender/datafiles/colormanagement/config.ocio";

/// A width x height image of random texels: float RGBA EXR, or 8-bit RGB PNG. Named by
/// its seed and the process, so tests run side by side (ctest -j) never share a file.
std::string write_image(int width, int height, bool bytes, std::uint64_t seed) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("strata_finest_" + std::to_string(width) + "x" + std::to_string(height) + "_" +
                     std::to_string(seed) + "_" + std::to_string(::getpid()) + (bytes ? ".png" : ".exr"));
  Pcg32 rng(seed, 3);
  const int channels = bytes ? 3 : 4;
  std::vector<float> texels(std::size_t(width) * height * channels);
  for (float& t : texels) t = bytes ? float(rng.next_u32() % 256) / 255.0f : 2.0f * rng.next_float() - 0.25f;
  auto out = OIIO::ImageOutput::create(path.string());
  OIIO::ImageSpec spec(width, height, channels, bytes ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
  EXPECT_TRUE(out && out->open(path.string(), spec) && out->write_image(OIIO::TypeDesc::FLOAT, texels.data()));
  out->close();
  return path.string();
}

TextureDesc texture(const std::string& path, const char* colorspace, TextureExtension ext) {
  TextureDesc d;
  d.name = path;
  d.path = path;
  d.colorspace = colorspace;
  d.extension = ext;
  d.interpolation = TextureInterpolation::Linear;
  return d;
}

bool same_bits(const TextureSample& a, const TextureSample& b) {
  const float x[4] = {a.color.x, a.color.y, a.color.z, a.alpha}, y[4] = {b.color.x, b.color.y, b.color.z, b.alpha};
  return std::memcmp(x, y, sizeof x) == 0;
}

TEST(FinestLevelImage, ReturnsTheTextureSystemsValuesBitForBit) {
  if (!std::filesystem::exists(kBlenderOcio)) GTEST_SKIP() << "no Blender OCIO config";
  struct Image {
    int width, height;
    bool bytes;  ///< 8-bit sRGB: interpolated as stored, linearised after the lookup
  };
  long lookups = 0, differing = 0;
  for (const Image im : {Image{64, 64, false}, Image{37, 23, false}, Image{1, 5, false}, Image{48, 20, true}}) {
    const std::string file = write_image(im.width, im.height, im.bytes, std::uint64_t(im.width * 131 + im.height));
    std::vector<TextureDesc> descs;
    for (const TextureExtension ext : {TextureExtension::Repeat, TextureExtension::Extend, TextureExtension::Clip})
      descs.push_back(texture(file, im.bytes ? "sRGB" : "Non-Color", ext));
    std::vector<std::string> warnings;
    const TextureSet system(descs, kBlenderOcio, warnings);
    const TextureSet finest(descs, kBlenderOcio, warnings, std::vector<bool>(descs.size(), true));
    // Read at the finest level only (normal maps): no MIP map behind it at all.
    const TextureSet finest_only(descs, kBlenderOcio, warnings, std::vector<bool>(descs.size(), true),
                                 std::vector<bool>(descs.size(), false));
    ASSERT_TRUE(warnings.empty()) << warnings.front();
    EXPECT_GT(finest.memory_bytes(), system.memory_bytes());  // it keeps the level
    EXPECT_LT(finest_only.memory_bytes(), system.memory_bytes());
    Pcg32 rng(5, 9);
    for (std::uint32_t t = 0; t < descs.size(); ++t)
      for (int i = 0; i < 30000; ++i) {
        float u, v;
        if (i % 3 == 0) {  // anywhere, past the edges too
          u = 4 * rng.next_float() - 1.5f;
          v = 4 * rng.next_float() - 1.5f;
        } else {  // on texel centres and edges (the fraction exactly 0 or 1/2), in and around the image
          u = float(int(rng.next_u32() % (4 * im.width + 8)) - 4) / float(2 * im.width);
          v = float(int(rng.next_u32() % (4 * im.height + 8)) - 4) / float(2 * im.height);
        }
        const TextureSample a = finest.lookup(t, u, v), b = system.lookup(t, u, v), c = finest_only.lookup(t, u, v);
        ++lookups;
        if (!same_bits(a, b) || !same_bits(c, b)) {
          if (++differing <= 5)
            ADD_FAILURE() << im.width << "x" << im.height << " texture " << t << " at (" << u << ", " << v
                          << "): " << a.color.x << " " << a.color.y << " " << a.color.z << " " << a.alpha
                          << " against the texture system's " << b.color.x << " " << b.color.y << " " << b.color.z
                          << " " << b.alpha;
        }
      }
  }
  std::printf("%ld finest-level lookups, %ld differ from the texture system's bits\n", lookups, differing);
  EXPECT_EQ(differing, 0);
}

TEST(FinestLevelImage, FootprintsAndHugeCoordinatesStayWithTheTextureSystem) {
  // A lookup with a footprint is filtered by the texture system (the same value with
  // or without the kept level); coordinates too large for its integer texel arithmetic
  // are refused by the kept level.
  if (!std::filesystem::exists(kBlenderOcio)) GTEST_SKIP() << "no Blender OCIO config";
  const std::string file = write_image(64, 64, false, 77);
  const std::vector<TextureDesc> descs = {texture(file, "Non-Color", TextureExtension::Repeat)};
  std::vector<std::string> warnings;
  const TextureSet system(descs, kBlenderOcio, warnings), finest(descs, kBlenderOcio, warnings, {true});
  const UvFootprint wide{0.2f, 0.0f, 0.0f, 0.2f};
  EXPECT_TRUE(same_bits(finest.lookup(0, 0.3f, 0.6f, wide), system.lookup(0, 0.3f, 0.6f, wide)));
  const std::vector<float> texels(4 * 64 * 64, 0.5f);
  const FinestLevelImage level(64, 64, texels.data(), TextureExtension::Repeat);
  float out[4];
  EXPECT_TRUE(level.bilinear(0.3f, 0.6f, out));
  EXPECT_EQ(out[0], 0.5f);
  EXPECT_FALSE(level.bilinear(1e8f, 0.5f, out));
  EXPECT_FALSE(level.bilinear(0.5f, std::nanf(""), out));
}

}  // namespace
}  // namespace strata
