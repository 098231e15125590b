// Why a light path expression cannot be compiled. Both kinds carry the 0-based
// character (UTF-8 code point) position of the problem when there is one, and quote
// at most a short excerpt of the expression, so a pasted megabyte stays readable.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace strata {

class LpeError : public std::runtime_error {
 public:
  static constexpr std::size_t kNoPosition = std::size_t(-1);
  /// Character position of the problem in the expression, or kNoPosition.
  std::size_t position() const { return position_; }

 protected:
  LpeError(const std::string& message, std::size_t position) : std::runtime_error(message), position_(position) {}

 private:
  std::size_t position_;
};

/// A malformed expression, with what was expected at position().
class LpeSyntaxError : public LpeError {
 public:
  /// byte_offset: where in the UTF-8 `expression` the parser stopped.
  LpeSyntaxError(const std::string& expression, std::size_t byte_offset, const std::string& expected);
};

/// A well-formed expression too large to compile within LpeLimits (lpe_limits.h).
class LpeLimitError : public LpeError {
 public:
  /// One expression, whose part at byte_offset exceeds a limit as `problem` says.
  LpeLimitError(const std::string& expression, std::size_t byte_offset, const std::string& problem);
  /// Expressions compiled together (one or several) that exceed a limit as a whole.
  LpeLimitError(const std::vector<std::string>& expressions, const std::string& problem);
};

}  // namespace strata
