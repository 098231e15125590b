// Character positions and short quotations of (UTF-8) expressions for error
// messages: the UI counts characters, not bytes, and a message must stay readable
// however long the expression is.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace strata::lpe {

/// Code points of `text` before byte_offset (continuation bytes are not counted, so
/// malformed UTF-8 still gives a position within the text).
std::size_t character_position(std::string_view text, std::size_t byte_offset);

/// Byte offset of code point `character` in `text` (text.size() past its end).
std::size_t byte_offset_of_character(std::string_view text, std::size_t character);

/// `text` in double quotes: whole when short, else about 60 characters around
/// byte_offset with "..." where it was cut.
std::string quoted_excerpt(std::string_view text, std::size_t byte_offset);

}  // namespace strata::lpe
