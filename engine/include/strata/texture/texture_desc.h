// TextureDesc: an Image Texture node's image and sampling, as the add-on exports it (scene/scene_desc.h).
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace strata {

enum class TextureExtension { Repeat, Extend, Clip };
enum class TextureInterpolation { Linear, Closest, Cubic };

/// An Image Texture node's image and sampling. Pixels come from `path`, or from
/// `data` (the bytes of a packed file, decoded in memory) when it is not empty.
struct TextureDesc {
  std::string name;          ///< Blender image name, for messages
  std::string path;          ///< absolute file path
  std::vector<std::uint8_t> data;  ///< packed file bytes; empty: read `path`
  std::string colorspace = "sRGB"; ///< OCIO colour space of the stored values ("Non-Color": none)
  TextureExtension extension = TextureExtension::Repeat;
  TextureInterpolation interpolation = TextureInterpolation::Linear;
  /// A UDIM image (Blender's Tiled source): (tile number, index of the plain texture in
  /// SceneDesc::textures that holds the tile), tile 1001 + u + 10 v covering
  /// [u, u + 1) x [v, v + 1). Non-empty: `path` and `data` are unused.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> udim_tiles;
};

}  // namespace strata
