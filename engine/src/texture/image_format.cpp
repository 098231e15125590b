// Image format signatures (see texture/image_format.h).
#include "strata/texture/image_format.h"

#include <algorithm>
#include <array>

namespace strata {

namespace {

struct Signature {
  std::size_t offset;
  std::string_view magic;
  std::string_view extension;
};

using namespace std::string_view_literals;

// Each format's published magic number, at its offset in the file.
constexpr std::array kSignatures{
    Signature{0, "\x89PNG\r\n\x1a\n"sv, ".png"},
    Signature{0, "\xff\xd8\xff"sv, ".jpg"},
    Signature{0, "v/1\x01"sv, ".exr"},
    Signature{0, "#?RADIANCE"sv, ".hdr"},
    Signature{0, "#?RGBE"sv, ".hdr"},
    Signature{0, "II*\0"sv, ".tif"},
    Signature{0, "MM\0*"sv, ".tif"},
    Signature{0, "BM"sv, ".bmp"},
    Signature{0, "DDS "sv, ".dds"},
    Signature{0, "8BPS"sv, ".psd"},
    Signature{0, "SDPX"sv, ".dpx"},
    Signature{0, "XPDS"sv, ".dpx"},
    Signature{0, "\x80\x2a\x5f\xd7"sv, ".cin"},
    Signature{0, "GIF8"sv, ".gif"},
    Signature{0, "\x00\x00\x00\x0cjP  "sv, ".jp2"},
    Signature{0, "\xff\x4f\xff\x51"sv, ".j2c"},
    Signature{8, "WEBP"sv, ".webp"},
    Signature{0, "\x01\xda"sv, ".sgi"},
};

bool starts_with(std::span<const std::uint8_t> bytes, const Signature& s) {
  if (bytes.size() < s.offset + s.magic.size()) return false;
  return std::equal(s.magic.begin(), s.magic.end(), bytes.begin() + std::ptrdiff_t(s.offset),
                    [](char m, std::uint8_t b) { return std::uint8_t(m) == b; });
}

}  // namespace

std::string_view image_extension_of(std::span<const std::uint8_t> bytes) {
  for (const Signature& s : kSignatures)
    if (starts_with(bytes, s)) return s.extension;
  return {};
}

}  // namespace strata
