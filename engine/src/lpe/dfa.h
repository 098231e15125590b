// A complete DFA over the path alphabet (internal to lpe/): the subset
// construction's output and the minimization's input and output.
#pragma once

#include <cstdint>
#include <vector>

#include "strata/lpe/lpe_automaton.h"

namespace strata::lpe {

struct Dfa {
  std::vector<std::int32_t> table;  ///< state x kSymbolCount; may hold LpeAutomaton::kDeadState
  std::vector<RuleMask> accept;
  std::int32_t start = LpeAutomaton::kDeadState;

  std::size_t state_count() const { return accept.size(); }
  std::int32_t next(std::size_t state, int symbol) const { return table[state * kSymbolCount + std::size_t(symbol)]; }
};

}  // namespace strata::lpe
