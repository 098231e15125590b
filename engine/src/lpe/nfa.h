// Thompson NFA of light path expression syntax trees (internal to lpe/): each tree
// becomes a fragment between an entry and an exit state, joined by epsilon moves.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "lpe/lpe_parser.h"
#include "strata/lpe/lpe_automaton.h"

namespace strata::lpe {

struct Nfa {
  struct Edge {
    SymbolSet symbols;
    int to;
  };
  struct State {
    std::vector<int> epsilon;
    std::vector<Edge> edges;
    RuleMask accept = 0;
  };
  std::vector<State> states;

  int add();
  /// Adds the fragment for `node` between new states; returns (entry, exit).
  std::pair<int, int> build(const Node& node);

  /// States build() adds for `node`, from the counts its children carry: the parser
  /// sums them as it goes, so a repeat too large to build is rejected before.
  static std::size_t states_for(const Node& node);
};

}  // namespace strata::lpe
