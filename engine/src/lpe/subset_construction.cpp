#include "lpe/subset_construction.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "lpe/subset_table.h"

namespace strata::lpe {

namespace {

/// Epsilon closures with one array of visit marks reused for all of them: clearing a
/// per-call array would cost the NFA's size each time. A closure keeps only the states
/// with symbol moves or an accept mask: the others cannot tell two DFA states apart,
/// and dropping them makes the sets smaller and merges DFA states before minimization.
class EpsilonClosure {
 public:
  explicit EpsilonClosure(const Nfa& nfa) : nfa_(nfa), mark_(nfa.states.size(), 0) {}

  /// Replaces `set` (any order, repeats allowed) by its closure's distinguishing states,
  /// sorted. Returns the number of states visited.
  std::size_t close(std::vector<int>& set) {
    ++generation_;
    std::size_t kept = 0;
    for (int s : set)
      if (visit(s)) set[kept++] = s;
    set.resize(kept);
    for (std::size_t i = 0; i < set.size(); ++i)
      for (int t : nfa_.states[std::size_t(set[i])].epsilon)
        if (visit(t)) set.push_back(t);
    const std::size_t visited = set.size();
    std::erase_if(set, [&](int s) { return !distinguishes(nfa_.states[std::size_t(s)]); });
    std::sort(set.begin(), set.end());
    return visited;
  }

 private:
  static bool distinguishes(const Nfa::State& s) { return !s.edges.empty() || s.accept != 0; }
  bool visit(int s) {
    if (mark_[std::size_t(s)] == generation_) return false;
    mark_[std::size_t(s)] = generation_;
    return true;
  }

  const Nfa& nfa_;
  std::vector<std::uint64_t> mark_;
  std::uint64_t generation_ = 0;
};

/// Counts the NFA states the construction visits and the DFA states it makes.
class Budget {
 public:
  explicit Budget(const std::vector<std::string>& expressions) : expressions_(expressions) {}

  void spend(std::size_t steps) {
    steps_ += steps;
    if (steps_ > LpeLimits::kMaxSubsetSteps)
      throw LpeLimitError(expressions_, "the automaton needs more than " + std::to_string(LpeLimits::kMaxSubsetSteps) +
                                            " steps to build");
  }
  void check_states(std::size_t states) const {
    if (states > LpeLimits::kMaxDfaStates)
      throw LpeLimitError(expressions_,
                          "the automaton needs more than " + std::to_string(LpeLimits::kMaxDfaStates) + " states");
  }

 private:
  const std::vector<std::string>& expressions_;
  std::size_t steps_ = 0;
};

using Moves = std::array<std::vector<int>, kSymbolCount>;

/// The NFA states reached from `set` by each symbol (before closure; may repeat).
void collect_moves(const Nfa& nfa, std::span<const int> set, Moves& moves) {
  for (auto& m : moves) m.clear();
  for (int s : set)
    for (const Nfa::Edge& e : nfa.states[std::size_t(s)].edges)
      for (int sym = 0; sym < kSymbolCount; ++sym)
        if (e.symbols & (1u << sym)) moves[std::size_t(sym)].push_back(e.to);
}

}  // namespace

Dfa determinize(const Nfa& nfa, int start, const std::vector<std::string>& expressions) {
  Budget budget(expressions);
  EpsilonClosure closure(nfa);
  SubsetTable subsets;
  Dfa dfa;
  auto intern = [&](std::vector<int>& set) {
    budget.spend(closure.close(set));
    const auto [id, is_new] = subsets.intern(set);
    if (is_new) {
      budget.check_states(subsets.size());
      RuleMask accept = 0;
      for (int s : set) accept |= nfa.states[std::size_t(s)].accept;
      dfa.accept.push_back(accept);
    }
    return std::int32_t(id);
  };
  std::vector<int> initial{start};
  dfa.start = intern(initial);
  Moves moves;
  for (std::size_t d = 0; d < subsets.size(); ++d) {
    const std::span<const int> set = subsets.members(int(d));
    budget.spend(set.size());
    collect_moves(nfa, set, moves);  // before interning, which may move `set`
    for (auto& m : moves) dfa.table.push_back(intern(m));
  }
  return dfa;
}

}  // namespace strata::lpe
