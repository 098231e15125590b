// Recognising an image file's format from its first bytes, for packed images: Blender
// keeps a packed file's bytes with whatever path it had, which may have no extension
// or a wrong one, and OpenImageIO picks its reader by the extension.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

namespace strata {

/// The usual file extension (".png", ".exr", ...) of the format whose signature
/// `bytes` start with; empty when no known signature matches (e.g. Targa, which has none).
std::string_view image_extension_of(std::span<const std::uint8_t> bytes);

}  // namespace strata
