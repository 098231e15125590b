// Parser of light path expressions into a small syntax tree (internal to lpe/).
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "strata/lpe/path_event.h"

namespace strata::lpe {

struct Node {
  enum class Kind { Symbols, Concat, Alternation, Repeat } kind = Kind::Symbols;
  SymbolSet symbols = 0;  ///< Symbols: the events this item matches
  std::vector<std::unique_ptr<Node>> children;
  int min = 0, max = 0;        ///< Repeat: max < 0 means unbounded
  int height = 1;              ///< levels of nodes from here down, this one included
  std::size_t nfa_states = 2;  ///< states Nfa::build adds for this subtree
};

/// Throws LpeSyntaxError with the position and what was expected, LpeLimitError for
/// an expression beyond LpeLimits' characters or NFA states. The tree is at most
/// LpeLimits::kMaxNesting high, so recursion over it is safe.
std::unique_ptr<Node> parse(const std::string& expression);

}  // namespace strata::lpe
