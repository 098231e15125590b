#include "lpe/expression_excerpt.h"

#include <algorithm>

namespace strata::lpe {

namespace {

constexpr std::size_t kExcerptCharacters = 60;

bool starts_character(char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }

}  // namespace

std::size_t character_position(std::string_view text, std::size_t byte_offset) {
  const std::string_view before = text.substr(0, byte_offset);
  return std::size_t(std::count_if(before.begin(), before.end(), starts_character));
}

std::size_t byte_offset_of_character(std::string_view text, std::size_t character) {
  std::size_t seen = 0;
  for (std::size_t i = 0; i < text.size(); ++i)
    if (starts_character(text[i]) && seen++ == character) return i;
  return text.size();
}

std::string quoted_excerpt(std::string_view text, std::size_t byte_offset) {
  const std::size_t length = character_position(text, text.size());
  if (length <= kExcerptCharacters) return "\"" + std::string(text) + "\"";
  // The error sits a third of the way in: what led to it matters more than what follows.
  const std::size_t at = character_position(text, byte_offset);
  const std::size_t first = std::min(at - std::min(at, kExcerptCharacters / 3), length - kExcerptCharacters);
  const std::size_t begin = byte_offset_of_character(text, first);
  const std::size_t end = byte_offset_of_character(text, first + kExcerptCharacters);
  return "\"" + std::string(first > 0 ? "..." : "") + std::string(text.substr(begin, end - begin)) +
         std::string(end < text.size() ? "..." : "") + "\"";
}

}  // namespace strata::lpe
