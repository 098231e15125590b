// NFA -> DFA by subset construction (internal to lpe/), within LpeLimits.
#pragma once

#include <string>
#include <vector>

#include "lpe/dfa.h"
#include "lpe/nfa.h"

namespace strata::lpe {

/// The DFA of `nfa` from state `start`: complete (the empty set is a state, so every
/// entry of the table is a state). Throws LpeLimitError naming `expressions` when it
/// needs more than LpeLimits::kMaxDfaStates states or kMaxSubsetSteps steps.
Dfa determinize(const Nfa& nfa, int start, const std::vector<std::string>& expressions);

}  // namespace strata::lpe
