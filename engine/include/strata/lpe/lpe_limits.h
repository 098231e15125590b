// Bounds on the work of compiling light path expressions, so that a fuzzed or pasted
// expression fails with a clear error (lpe_error.h) instead of exhausting the stack,
// the memory or the user's patience. Expressions anyone writes by hand stay far
// below them; each limit also keeps the worst accepted compilation within a fraction
// of a second.
#pragma once

#include <cstddef>

namespace strata {

struct LpeLimits {
  /// Characters (code points) of one expression: longer ones are LpeLimitError.
  static constexpr std::size_t kMaxCharacters = 65536;
  /// Groups and repeat operators nested in one another: deeper is LpeSyntaxError.
  /// It bounds every recursion over the syntax tree, the parser's included, within a
  /// 1 MiB thread stack also under AddressSanitizer (its frames are several times larger).
  static constexpr int kMaxNesting = 64;
  /// States of the NFA with every repeat expanded, which repeat counts multiply.
  static constexpr std::size_t kMaxNfaStates = std::size_t(1) << 18;
  /// States of the DFA before minimization (subset construction).
  static constexpr std::size_t kMaxDfaStates = std::size_t(1) << 16;
  /// NFA states visited by the subset construction in all (its time and memory).
  static constexpr std::size_t kMaxSubsetSteps = std::size_t(1) << 24;
};

}  // namespace strata
