// Image textures for shading: every TextureDesc of a scene loaded once per render,
// converted to scene-linear with OpenColorIO (baked per image at load: an 8-bit
// image is read as its stored values, then converted from its colour space, as
// Blender does), MIP-mapped into a tiled float file the set owns in a private temp
// directory (deleted with the set), and looked up through one OpenImageIO
// TextureSystem (cached, filtered). A file that cannot be read renders Blender's
// pink (1, 0, 1) and leaves a warning naming the image.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "strata/math/vec.h"
#include "strata/texture/srgb_curve.h"
#include "strata/texture/texture_desc.h"

namespace strata {

/// How a lookup's UV changes across one image pixel (Blender UV units per pixel, from
/// ray differentials: scene/surface_point.h). It picks the MIP level and filter width;
/// zero means a point lookup at the finest level.
struct UvFootprint {
  float du_dx = 0, dv_dx = 0, du_dy = 0, dv_dy = 0;
};

struct TextureSample {
  Rgb color;  ///< scene linear, straight (not premultiplied by alpha)
  float alpha = 1;
  /// An 8-bit sRGB image, which Cycles premultiplies by alpha in its stored (sRGB)
  /// values: its associated colour is srgb_to_linear(srgb(color) x alpha).
  bool srgb_bytes = false;

  /// The colour premultiplied by alpha, as Cycles associates it.
  Rgb associated() const {
    if (alpha >= 1.0f) return color;
    if (!srgb_bytes) return color * alpha;
    Rgb c;
    for (int i = 0; i < 3; ++i) c[i] = srgb_to_linear(linear_to_srgb(color[i]) * alpha);
    return c;
  }
};

class TextureSet {
 public:
  TextureSet();
  /// Loads every texture; problems become warnings ("image 'name': ..."), never errors.
  /// `finest_level_reads[i]` (when given): texture i is looked up at its finest level
  /// (normal maps), so a Linear one keeps that level in memory and its footprint-free
  /// lookups skip the texture system (texture/finest_level_image.h: the same values).
  /// `filtered_reads[i]` (when given): texture i is also looked up over a footprint
  /// (colour inputs). A Linear texture read only at its finest level gets no MIP map:
  /// building and writing it took longer than rendering a small frame.
  TextureSet(const std::vector<TextureDesc>& textures, const std::string& color_config,
             std::vector<std::string>& warnings, const std::vector<bool>& finest_level_reads = {},
             const std::vector<bool>& filtered_reads = {});
  ~TextureSet();
  TextureSet(TextureSet&&) noexcept;
  TextureSet& operator=(TextureSet&&) noexcept;

  std::size_t size() const;
  bool empty() const { return size() == 0; }
  /// Filtered lookup at Blender UV (u, v) (v up, image row 0 at the top), with the
  /// texture's extension and interpolation, trilinear over the MIP levels the
  /// footprint covers. Closest interpolation ignores the footprint (Cycles' unfiltered
  /// texel). Thread-safe, allocates nothing.
  TextureSample lookup(std::uint32_t texture, float u, float v, const UvFootprint& footprint = {}) const;
  /// Whether texture i could not be read (it renders pink).
  bool missing(std::uint32_t texture) const;
  std::size_t memory_bytes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace strata
