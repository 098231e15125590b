// Parser of light path expressions into a small syntax tree (internal to lpe/).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "strata/lpe/path_event.h"

namespace strata::lpe {

struct Node {
  enum class Kind { Symbols, Concat, Alternation, Repeat } kind = Kind::Symbols;
  SymbolSet symbols = 0;                     ///< Symbols: the events this item matches
  std::vector<std::unique_ptr<Node>> children;
  int min = 0, max = 0;                      ///< Repeat: max < 0 means unbounded
};

/// Throws LpeSyntaxError (lpe_automaton.h) with the position and what was expected.
std::unique_ptr<Node> parse(const std::string& expression);

}  // namespace strata::lpe
