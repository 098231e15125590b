// LPE compilation: syntax trees -> one Thompson NFA (accepting states tagged with
// their expression) -> DFA by subset construction -> minimized by Hopcroft's
// partition refinement, with states that can accept nothing merged into kDeadState.
// Each stage is bounded by LpeLimits, so no input can exhaust the stack or memory.
#include "strata/lpe/lpe_automaton.h"

#include <memory>
#include <utility>

#include "lpe/dfa_minimization.h"
#include "lpe/lpe_parser.h"
#include "lpe/nfa.h"
#include "lpe/subset_construction.h"

namespace strata {

namespace {

/// The syntax trees, whose NFAs together stay within LpeLimits::kMaxNfaStates.
std::vector<std::unique_ptr<lpe::Node>> parse_within_limits(const std::vector<std::string>& expressions) {
  std::vector<std::unique_ptr<lpe::Node>> trees;
  std::size_t nfa_states = 1;  // the shared start
  for (const std::string& e : expressions) {
    trees.push_back(lpe::parse(e));
    nfa_states += trees.back()->nfa_states;
  }
  if (nfa_states > LpeLimits::kMaxNfaStates)
    throw LpeLimitError(expressions,
                        "the automaton needs more than " + std::to_string(LpeLimits::kMaxNfaStates) + " states");
  return trees;
}

}  // namespace

LpeAutomaton::LpeAutomaton(const std::vector<std::string>& expressions) : rule_count_(expressions.size()) {
  if (expressions.size() > kMaxRules)
    throw std::invalid_argument("at most " + std::to_string(kMaxRules) + " light path expressions per render");
  const auto trees = parse_within_limits(expressions);
  lpe::Nfa nfa;
  const int start = nfa.add();
  for (std::size_t i = 0; i < trees.size(); ++i) {
    auto [entry, exit] = nfa.build(*trees[i]);
    nfa.states[start].epsilon.push_back(entry);
    nfa.states[exit].accept |= RuleMask(1) << i;
  }
  lpe::Dfa dfa = lpe::minimize(lpe::determinize(nfa, start, expressions));
  table_ = std::move(dfa.table);
  accept_ = std::move(dfa.accept);
  start_ = advance(dfa.start, kSymbolCamera);
}

}  // namespace strata
