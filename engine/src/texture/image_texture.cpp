// Image textures through OpenImageIO and OpenColorIO (see texture/image_texture.h).
#include "strata/texture/image_texture.h"
#include "strata/texture/srgb_curve.h"

#include <OpenColorIO/OpenColorIO.h>
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/texture.h>

#include <stdlib.h>

#include <cstdlib>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "strata/core/error.h"
#include "strata/texture/finest_level_image.h"
#include "strata/texture/image_format.h"

namespace strata {

namespace OCIO = OCIO_NAMESPACE;

namespace {

std::string quoted(const std::string& s) { return "'" + s + "'"; }

OIIO::TextureOpt::Wrap wrap_of(TextureExtension e) {
  switch (e) {
    case TextureExtension::Extend: return OIIO::TextureOpt::WrapClamp;
    case TextureExtension::Clip: return OIIO::TextureOpt::WrapBlack;
    case TextureExtension::Repeat: break;
  }
  return OIIO::TextureOpt::WrapPeriodic;
}

OIIO::TextureOpt::InterpMode interp_of(TextureInterpolation i) {
  switch (i) {
    case TextureInterpolation::Closest: return OIIO::TextureOpt::InterpClosest;
    case TextureInterpolation::Cubic: return OIIO::TextureOpt::InterpBicubic;
    case TextureInterpolation::Linear: break;
  }
  return OIIO::TextureOpt::InterpBilinear;
}

/// One private texture system for the process, never destroyed: destroying one
/// while the render threads (TBB workers) live on left per-thread cache state behind
/// that crashed Blender later (seen in `blender -b` after a few textured renders).
/// Each TextureSet's files live in its own temp directory and are invalidated when
/// the set goes away.
OIIO::TextureSystem* process_texture_system() {
  static OIIO::TextureSystem* system = [] {
    OIIO::TextureSystem* ts = OIIO::TextureSystem::create(false);
    ts->attribute("max_memory_MB", 1024.0f);
    ts->attribute("autotile", 64);
    return ts;
  }();
  return system;
}

/// The OCIO config at `path`, parsed once per process and again only when the file
/// changes (parsing Blender's is a noticeable part of a textured render's set-up). Never
/// destroyed, like the texture system: no config outlives OCIO's own state at exit.
OCIO::ConstConfigRcPtr config_from_file(const std::string& path) {
  struct Parsed {
    std::filesystem::file_time_type written;
    OCIO::ConstConfigRcPtr config;
  };
  static auto* cache = new std::map<std::string, Parsed>;
  static std::mutex mutex;
  std::error_code error;
  const auto written = std::filesystem::last_write_time(path, error);
  std::lock_guard lock(mutex);
  if (const auto it = cache->find(path); !error && it != cache->end() && it->second.written == written)
    return it->second.config;
  OCIO::ConstConfigRcPtr config = OCIO::Config::CreateFromFile(path.c_str());  // throws on a bad file
  if (!error) (*cache)[path] = {written, config};
  return config;
}

/// The texels of the linear pyramid of an 8-bit sRGB image: each the mean over its
/// square of what Cycles' finest-level lookup returns there, linear(bilinear of the
/// stored values), from 4 x 4 points, so every coarser level averages what Cycles'
/// many full-resolution samples would (its darker edges between two colours
/// included). In place on float RGBA; `repeat` wraps the neighbours, else clamps.
void linearise_as_cycles_samples(OIIO::ImageBuf& rgba, bool repeat) {
  const OIIO::ImageBuf stored = rgba.copy(OIIO::TypeDesc::FLOAT);
  const int w = rgba.spec().width, h = rgba.spec().height;
  const float* src = static_cast<const float*>(stored.localpixels());
  float* dst = static_cast<float*>(rgba.localpixels());
  const auto index = [&](int i, int n) { return repeat ? ((i % n) + n) % n : std::clamp(i, 0, n - 1); };
  // The curve from a table (linear between 4096 entries): pow() at 48 points a texel
  // is slow on large images.
  constexpr int kTable = 4096;
  static const std::vector<float> table = [] {
    std::vector<float> t(kTable + 2);
    for (int i = 0; i <= kTable; ++i) t[i] = srgb_to_linear(float(i) / kTable);
    t[kTable + 1] = t[kTable];
    return t;
  }();
  const auto linear = [&](float v) {
    const float x = std::clamp(v, 0.0f, 1.0f) * kTable;
    const int i = int(x);
    return table[i] + (table[i + 1] - table[i]) * (x - float(i));
  };
  // The 4 x 4 points of texel (x, y) sit at offsets -3/8, -1/8, 1/8, 3/8 from its
  // centre: each interpolates a 2 x 2 block of its 3 x 3 neighbourhood with fixed
  // weights (first texel of the block, and weight of the second).
  constexpr int kSub = 4;
  constexpr int kFirst[kSub] = {0, 0, 1, 1};
  constexpr float kWeight[kSub] = {0.625f, 0.875f, 0.125f, 0.375f};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float* nb[3][3];
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) nb[j][i] = src + 4 * (std::size_t(index(y - 1 + j, h)) * w + index(x - 1 + i, w));
      float sum[4] = {0, 0, 0, 0};
      for (int sy = 0; sy < kSub; ++sy)
        for (int sx = 0; sx < kSub; ++sx) {
          const int i = kFirst[sx], j = kFirst[sy];
          const float tx = kWeight[sx], ty = kWeight[sy];
          const float w00 = (1 - tx) * (1 - ty), w10 = tx * (1 - ty), w01 = (1 - tx) * ty, w11 = tx * ty;
          for (int c = 0; c < 4; ++c) {
            const float v = nb[j][i][c] * w00 + nb[j][i + 1][c] * w10 + nb[j + 1][i][c] * w01 + nb[j + 1][i + 1][c] * w11;
            sum[c] += c < 3 ? linear(v) : v;
          }
        }
      for (int c = 0; c < 4; ++c) dst[4 * (std::size_t(y) * w + x) + c] = sum[c] * (1.0f / (kSub * kSub));
    }
}

/// Whether the processor maps every 8-bit value as the sRGB curve does (Cycles tests
/// a colour space the same way to keep such images as bytes).
bool is_srgb_curve(const OCIO::ConstCPUProcessorRcPtr& cpu) {
  for (int i = 0; i < 256; ++i) {
    float rgb[3] = {i / 255.0f, i / 255.0f, i / 255.0f};
    cpu->applyRGB(rgb);
    const float want = srgb_to_linear(i / 255.0f);
    for (float c : rgb)
      if (std::abs(c - want) > 1e-4f * std::max(1.0f, want)) return false;
  }
  return true;
}

}  // namespace

struct TextureSet::Impl {
  struct Entry {
    OIIO::TextureSystem::TextureHandle* handle = nullptr;
    OIIO::TextureOpt options;
    bool missing = true;
    /// An 8-bit sRGB image keeps its stored values and is linearised after the
    /// finest-level lookup, as Cycles does, so it interpolates as Cycles does too.
    /// Lookups whose footprint spans a texel or more read `linear_handle`, a MIP map
    /// of linear values (linearise_as_cycles_samples): interpolating stored values
    /// across the wider texels of coarse levels darkens every edge between two
    /// colours, and linearised texels alone lack the darker edges Cycles' many
    /// finest-level samples give.
    bool srgb_after_lookup = false;
    OIIO::TextureSystem::TextureHandle* linear_handle = nullptr;
    /// The finest level in memory, for lookups without a footprint (finest_level_reads).
    std::unique_ptr<FinestLevelImage> finest;
    int width = 0, height = 0;
    std::size_t bytes = 0;
    /// A UDIM image: (tile number, entry of the tile), sorted by tile number.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> udim_tiles;
  };
  std::vector<Entry> entries;
  std::vector<std::string> files;
  OIIO::TextureSystem* system = nullptr;
  std::filesystem::path temp_dir;

  ~Impl() {
    if (system)
      for (const std::string& f : files) system->invalidate(OIIO::ustring(f), true);
    if (!temp_dir.empty()) {
      std::error_code ec;
      std::filesystem::remove_all(temp_dir, ec);
    }
  }

  void make_temp_dir() {
    std::string templ = (std::filesystem::temp_directory_path() / "strata-textures-XXXXXX").string();
    if (!mkdtemp(templ.data())) throw std::runtime_error("cannot create a temporary directory for textures");
    temp_dir = templ;
  }

  /// How the set reads texture i, from the finest level only, filtered, or both
  /// (TextureSet's constructor).
  struct Reads {
    bool finest = false, filtered = true;
  };
  /// Loads texture i into entries[i]; a problem leaves it missing, with a warning.
  void load(std::size_t i, const std::vector<TextureDesc>& textures, const OCIO::ConstConfigRcPtr& config,
            const Reads& reads, std::vector<std::string>& warnings);
  /// A MIP-mapped file of `image` in the set's temp directory, opened by the texture
  /// system; null (with a warning) when either fails.
  OIIO::TextureSystem::TextureHandle* make_mip_file(const OIIO::ImageBuf& image, const std::string& name,
                                                   const std::string& what, std::vector<std::string>& warnings);
};

namespace {

/// Whether a decoded image of this header's size is one a render can hold as float
/// RGBA with its MIP maps (a gigapixel: 16 GiB); a corrupt header may claim any size.
bool fits_in_memory(const OIIO::ImageSpec& header) {
  constexpr std::int64_t kMaxSide = std::int64_t(1) << 17, kMaxPixels = std::int64_t(1) << 30;
  const std::int64_t w = header.width, h = header.height, depth = std::max(1, header.depth);
  return w <= kMaxSide && h <= kMaxSide && depth <= kMaxSide && w * h * depth <= kMaxPixels;
}

/// The OCIO config textures are converted with: the given file, else $OCIO's; none
/// (with a warning) leaves every texture as stored.
OCIO::ConstConfigRcPtr load_colour_config(const std::string& color_config, std::vector<std::string>& warnings) {
  OCIO::ConstConfigRcPtr config;
  std::string config_problem;
  const char* env = std::getenv("OCIO");
  try {
    if (!color_config.empty())
      config = config_from_file(color_config);
    else if (env && *env)
      config = OCIO::GetCurrentConfig();
    else
      config_problem = "none given and $OCIO is not set";
  } catch (const OCIO::Exception& e) {
    config_problem = e.what();
  }
  if (!config)
    warnings.push_back("colour management: cannot load the OCIO config " + quoted(color_config) + " (" +
                       config_problem + "); textures are used as stored");
  return config;
}

OIIO::TextureOpt lookup_options(const TextureDesc& d) {
  OIIO::TextureOpt options;
  options.swrap = options.twrap = wrap_of(d.extension);
  options.interpmode = interp_of(d.interpolation);
  // Anisotropic: the MIP level from the footprint's short axis, up to 32 probes
  // along its long one, so a floor seen at grazing keeps its detail across the view.
  options.mipmode = OIIO::TextureOpt::MipModeAniso;
  return options;
}

/// A UDIM image is its tiles, each a plain image texture of the set: (tile number,
/// texture), sorted by number.
std::vector<std::pair<std::uint32_t, std::uint32_t>> udim_tiles_of(const TextureDesc& d,
                                                                   const std::vector<TextureDesc>& textures,
                                                                   const std::string& what) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> tiles;
  for (const auto& [number, texture] : d.udim_tiles) {
    if (number < 1001 || texture >= textures.size() || !textures[texture].udim_tiles.empty())
      throw Error(what + ": UDIM tile " + std::to_string(number) + " must be a number from 1001 and name a " +
                  "plain image texture");
    tiles.push_back({number, texture});
  }
  std::sort(tiles.begin(), tiles.end());
  return tiles;
}

OIIO::ImageSpec straight_alpha_config() {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // Blender's straight alpha
  return config;
}

/// The name OIIO picks a reader by (its extension): packed bytes are named by their
/// content (a packed file's path may have none, or a wrong one).
std::string source_name(const TextureDesc& d) {
  const std::string_view packed_extension = d.data.empty() ? std::string_view() : image_extension_of(d.data);
  return !packed_extension.empty() ? "packed" + std::string(packed_extension) : d.path.empty() ? d.name : d.path;
}

/// An image being decoded from its file, or from its packed bytes in memory (an
/// IOProxy): the config and the bytes' reader outlive the buffer that reads them.
struct SourceImage {
  OIIO::ImageSpec config = straight_alpha_config();
  std::unique_ptr<OIIO::Filesystem::IOMemReader> proxy;
  OIIO::ImageBuf buf;
  explicit SourceImage(const TextureDesc& d)
      : proxy(d.data.empty() ? nullptr : std::make_unique<OIIO::Filesystem::IOMemReader>(d.data.data(), d.data.size())),
        buf(source_name(d), 0, 0, nullptr, &config, proxy.get()) {}
};

/// Reads the pixels as float; false (with a warning) for a header too large to hold
/// or an unreadable image.
bool read_pixels(SourceImage& image, const TextureDesc& d, const std::string& what,
                 std::vector<std::string>& warnings) {
  OIIO::ImageBuf& buf = image.buf;
  if (const OIIO::ImageSpec& header = buf.spec(); !fits_in_memory(header)) {
    warnings.push_back(what + ": its header claims " + std::to_string(header.width) + " x " +
                       std::to_string(header.height) + " pixels, more than an image texture may hold; rendering it pink");
    return false;
  }
  if (!buf.read(0, 0, true, OIIO::TypeDesc::FLOAT) || buf.spec().width <= 0 || buf.spec().height <= 0) {
    std::string err = buf.geterror();
    if (err.empty()) err = "unreadable";
    warnings.push_back(what + ": cannot read " + (d.data.empty() ? quoted(d.path) : "its packed data") + " (" + err +
                       "); rendering it pink");
    return false;
  }
  return true;
}

/// Four float channels R, G, B, A, straight alpha, in one local buffer (OCIO writes 4
/// floats per pixel in place); false (with a warning) when that cannot be made.
bool to_float_rgba(const OIIO::ImageBuf& buf, OIIO::ImageBuf& rgba, const std::string& what,
                   std::vector<std::string>& warnings) {
  const int nch = buf.spec().nchannels;
  const int gray_alpha[] = {0, 0, 0, 1}, gray[] = {0, 0, 0, -1}, rgb[] = {0, 1, 2, -1}, full[] = {0, 1, 2, 3};
  const float fill[] = {0, 0, 0, 1};
  const int* order = nch == 1 ? gray : nch == 2 ? gray_alpha : nch == 3 ? rgb : full;
  // Named R, G, B, A: with the source's names (a grey file's Y, repeated) the texture
  // lookups read a grey image's green as 1 and its alpha as the grey.
  const std::string names[] = {"R", "G", "B", "A"};
  OIIO::ImageBufAlgo::channels(rgba, buf, 4, OIIO::cspan<int>(order, 4), OIIO::cspan<float>(fill, 4),
                               OIIO::cspan<std::string>(names, 4));
  if (rgba.spec().format != OIIO::TypeDesc::FLOAT || !rgba.localpixels()) rgba = rgba.copy(OIIO::TypeDesc::FLOAT);
  if (rgba.spec().format != OIIO::TypeDesc::FLOAT || !rgba.localpixels() || rgba.spec().nchannels != 4) {
    warnings.push_back(what + ": cannot convert its pixels to float RGBA; rendering it pink");
    return false;
  }
  return true;
}

/// Stored values -> scene linear, baked once per image, except for an 8-bit image in
/// an sRGB-curve space, which keeps its bytes' values (returns true: linearised after
/// lookup, as Cycles does). Problems leave the image as stored, with a warning.
bool to_scene_linear(const OCIO::ConstConfigRcPtr& config, const TextureDesc& d, OIIO::TypeDesc stored_format,
                     OIIO::ImageBuf& rgba, const std::string& what, std::vector<std::string>& warnings) {
  try {
    OCIO::ConstColorSpaceRcPtr space = config->getColorSpace(d.colorspace.c_str());
    if (!space) {
      warnings.push_back(what + ": unknown colour space " + quoted(d.colorspace) + "; using it as stored");
      return false;
    }
    if (space->isData()) return false;
    OCIO::ConstColorSpaceRcPtr linear = config->getColorSpace(OCIO::ROLE_SCENE_LINEAR);
    if (linear && std::string(linear->getName()) == space->getName()) return false;
    auto processor = config->getProcessor(space->getName(), OCIO::ROLE_SCENE_LINEAR);
    auto cpu = processor->getDefaultCPUProcessor();
    if (stored_format == OIIO::TypeDesc::UINT8 && is_srgb_curve(cpu)) return true;
    const OIIO::ROI roi = rgba.roi();
    OCIO::PackedImageDesc image(rgba.localpixels(), roi.width(), roi.height(), 4);
    cpu->apply(image);
  } catch (const OCIO::Exception& ex) {
    warnings.push_back(what + ": colour conversion from " + quoted(d.colorspace) + " failed (" + ex.what() +
                       "); using it as stored");
  }
  return false;
}

}  // namespace

OIIO::TextureSystem::TextureHandle* TextureSet::Impl::make_mip_file(const OIIO::ImageBuf& image,
                                                                    const std::string& name, const std::string& what,
                                                                    std::vector<std::string>& warnings) {
  const std::string path = (temp_dir / name).string();
  OIIO::ImageSpec tx_config;
  tx_config.format = OIIO::TypeDesc::FLOAT;
  tx_config.attribute("maketx:highlightcomp", 0);
  tx_config.attribute("maketx:filtername", "box");
  tx_config.attribute("compression", "zip");
  std::stringstream log;
  if (!OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxTexture, image, path, tx_config, &log)) {
    warnings.push_back(what + ": cannot build its MIP map (" + OIIO::geterror() + "); rendering it pink");
    return nullptr;
  }
  files.push_back(path);
  OIIO::TextureSystem::TextureHandle* handle = system->get_texture_handle(OIIO::ustring(path));
  if (!handle) warnings.push_back(what + ": the texture system cannot open it; rendering it pink");
  return handle;
}

void TextureSet::Impl::load(std::size_t i, const std::vector<TextureDesc>& textures,
                            const OCIO::ConstConfigRcPtr& config, const Reads& reads,
                            std::vector<std::string>& warnings) {
  const TextureDesc& d = textures[i];
  Entry& e = entries[i];
  e.options = lookup_options(d);
  const std::string what = "image " + quoted(d.name);
  if (!d.udim_tiles.empty()) {
    e.udim_tiles = udim_tiles_of(d, textures, what);
    e.missing = false;  // each tile reports its own file
    return;
  }
  // A missing file never reaches OIIO, which would probe every format plugin for it.
  std::error_code exists_error;
  if (d.data.empty() && !std::filesystem::is_regular_file(d.path, exists_error)) {
    warnings.push_back(what + ": file " + quoted(d.path) + " not found; rendering it pink");
    return;
  }
  SourceImage source(d);
  OIIO::ImageBuf rgba;
  if (!read_pixels(source, d, what, warnings) || !to_float_rgba(source.buf, rgba, what, warnings)) return;
  if (config) e.srgb_after_lookup = to_scene_linear(config, d, source.buf.nativespec().format, rgba, what, warnings);

  e.width = rgba.spec().width;
  e.height = rgba.spec().height;
  e.bytes = 0;
  const bool finest = reads.finest && e.options.interpmode == OIIO::TextureOpt::InterpBilinear;
  if (finest) {
    // Level 0 of the MIP file is these texels unchanged (before the linear pyramid).
    e.finest = std::make_unique<FinestLevelImage>(e.width, e.height, static_cast<const float*>(rgba.localpixels()),
                                                  d.extension);
    e.bytes += e.finest->memory_bytes();
  }
  const bool mip = !finest || reads.filtered;
  if (mip) {
    e.handle = make_mip_file(rgba, "texture" + std::to_string(i) + ".exr", what, warnings);
    if (!e.handle) return;
    e.bytes += std::size_t(e.width) * e.height * 4 * sizeof(float) * 4 / 3;
  }
  if (mip && e.srgb_after_lookup) {
    // Minified lookups average light: a second pyramid, of linear values.
    linearise_as_cycles_samples(rgba, d.extension == TextureExtension::Repeat);
    e.linear_handle = make_mip_file(rgba, "texture" + std::to_string(i) + "-linear.exr", what, warnings);
    if (!e.linear_handle) return;
    e.bytes *= 2;
  }
  e.missing = false;
}

TextureSet::TextureSet() = default;
TextureSet::~TextureSet() = default;
TextureSet::TextureSet(TextureSet&&) noexcept = default;
TextureSet& TextureSet::operator=(TextureSet&&) noexcept = default;

TextureSet::TextureSet(const std::vector<TextureDesc>& textures, const std::string& color_config,
                       std::vector<std::string>& warnings, const std::vector<bool>& finest_level_reads,
                       const std::vector<bool>& filtered_reads)
    : impl_(std::make_unique<Impl>()) {
  if (textures.empty()) return;
  impl_->make_temp_dir();
  impl_->system = process_texture_system();
  const OCIO::ConstConfigRcPtr config = load_colour_config(color_config, warnings);
  impl_->entries.resize(textures.size());
  for (std::size_t i = 0; i < textures.size(); ++i) {
    Impl::Reads reads;
    reads.finest = i < finest_level_reads.size() && finest_level_reads[i];
    reads.filtered = filtered_reads.empty() || (i < filtered_reads.size() && filtered_reads[i]);
    impl_->load(i, textures, config, reads, warnings);
  }
}

std::size_t TextureSet::size() const { return impl_ ? impl_->entries.size() : 0; }

bool TextureSet::missing(std::uint32_t texture) const { return impl_->entries[texture].missing; }

TextureSample TextureSet::lookup(std::uint32_t texture, float u, float v, const UvFootprint& footprint) const {
  const Impl::Entry& e = impl_->entries[texture];
  if (!e.udim_tiles.empty()) {
    // Cycles' tile choice (svm_node_tex_image): truncated UV, columns 0-9; the tile's
    // own extension applies to the UV made relative to it; no tile there: pink.
    if (!(u >= 0 && v >= 0 && u < 10 && v < 1e4f)) return {Rgb(1.0f, 0.0f, 1.0f), 1.0f};
    const int tu = int(u), tv = int(v);
    const std::uint32_t number = 1001u + std::uint32_t(tu) + 10u * std::uint32_t(tv);
    const auto it = std::lower_bound(e.udim_tiles.begin(), e.udim_tiles.end(), std::make_pair(number, 0u));
    if (it == e.udim_tiles.end() || it->first != number) return {Rgb(1.0f, 0.0f, 1.0f), 1.0f};
    return lookup(it->second, u - float(tu), v - float(tv), footprint);
  }
  if (e.missing) return {Rgb(1.0f, 0.0f, 1.0f), 1.0f};
  float result[4] = {1.0f, 0.0f, 1.0f, 1.0f};
  // OIIO's (s, t) has t down the image: t = 1 - v, so dt = -dv. Closest stays a point
  // lookup at the finest level, as Cycles' Closest is.
  UvFootprint f = e.options.interpmode == OIIO::TextureOpt::InterpClosest ? UvFootprint{} : footprint;
  bool linearise = e.srgb_after_lookup;
  OIIO::TextureSystem::TextureHandle* handle = e.handle;
  if (linearise) {
    const float texels = std::max(std::hypot(f.du_dx * e.width, f.dv_dx * e.height),
                                  std::hypot(f.du_dy * e.width, f.dv_dy * e.height));
    if (texels >= 1.0f) {
      handle = e.linear_handle;
      linearise = false;
    } else {
      f = {};  // under a texel: the finest level, as Cycles interpolates it
    }
  }
  const bool point = f.du_dx == 0 && f.dv_dx == 0 && f.du_dy == 0 && f.dv_dy == 0;
  // A point lookup of a texture kept at its finest level (normal maps) needs neither
  // the texture system nor a copy of its options.
  if (!handle) {
    // Read only at its finest level (no MIP map): any footprint is ignored.
    if (!e.finest->bilinear(u, 1.0f - v, result)) return {Rgb(1.0f, 0.0f, 1.0f), 1.0f};
  } else if (!(point && e.finest && e.finest->bilinear(u, 1.0f - v, result))) {
    OIIO::TextureOpt options = e.options;  // the system may write into it
    if (!impl_->system->texture(handle, nullptr, options, u, 1.0f - v, f.du_dx, -f.dv_dx, f.du_dy, -f.dv_dy, 4,
                                result))
      return {Rgb(1.0f, 0.0f, 1.0f), 1.0f};
  }
  if (linearise)
    for (int c = 0; c < 3; ++c) result[c] = srgb_to_linear(result[c]);
  return {Rgb(result[0], result[1], result[2]), result[3], e.srgb_after_lookup};
}

std::size_t TextureSet::memory_bytes() const {
  std::size_t bytes = 0;
  if (impl_)
    for (const auto& e : impl_->entries) bytes += e.bytes;
  return bytes;
}

}  // namespace strata
