// DFA minimization (internal to lpe/): Hopcroft's partition refinement, which takes
// O(n log n) per symbol where refining until nothing changes (Moore) takes a pass
// over all states per step of the longest distinguishing path.
#pragma once

#include "lpe/dfa.h"

namespace strata::lpe {

/// The minimal DFA of the same language as `dfa` (complete), less the states from
/// which nothing can be accepted: moves to them become LpeAutomaton::kDeadState.
/// States keep the order of the first of their `dfa` states.
Dfa minimize(const Dfa& dfa);

}  // namespace strata::lpe
