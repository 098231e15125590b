// LPE compilation: syntax trees -> one Thompson NFA (accepting states tagged with
// their expression) -> DFA by subset construction -> minimized by partition
// refinement (Moore), with states that can accept nothing merged into kDeadState.
#include "strata/lpe/lpe_automaton.h"

#include <algorithm>
#include <map>

#include "lpe/lpe_parser.h"

namespace strata {

LpeSyntaxError::LpeSyntaxError(const std::string& expression, std::size_t position, const std::string& expected)
    : std::runtime_error("light path expression \"" + expression + "\": at position " + std::to_string(position) +
                         " expected " + expected),
      position_(position) {}

namespace {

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

  int add() {
    states.emplace_back();
    return int(states.size()) - 1;
  }

  /// Adds the fragment for `node` between new states; returns (entry, exit).
  std::pair<int, int> build(const lpe::Node& node) {
    using Kind = lpe::Node::Kind;
    switch (node.kind) {
      case Kind::Symbols: {
        const int a = add(), b = add();
        if (node.symbols) states[a].edges.push_back({node.symbols, b});
        return {a, b};
      }
      case Kind::Concat: {
        auto [entry, exit] = build(*node.children.front());
        for (std::size_t i = 1; i < node.children.size(); ++i) {
          auto [e, x] = build(*node.children[i]);
          states[exit].epsilon.push_back(e);
          exit = x;
        }
        return {entry, exit};
      }
      case Kind::Alternation: {
        const int a = add(), b = add();
        for (const auto& child : node.children) {
          auto [e, x] = build(*child);
          states[a].epsilon.push_back(e);
          states[x].epsilon.push_back(b);
        }
        return {a, b};
      }
      case Kind::Repeat: {
        const lpe::Node& child = *node.children.front();
        const int a = add();
        int exit = a;
        for (int i = 0; i < node.min; ++i) {  // mandatory copies
          auto [e, x] = build(child);
          states[exit].epsilon.push_back(e);
          exit = x;
        }
        if (node.max < 0) {  // then any number more
          auto [e, x] = build(child);
          states[exit].epsilon.push_back(e);
          states[x].epsilon.push_back(e);
          const int b = add();
          states[exit].epsilon.push_back(b);
          states[x].epsilon.push_back(b);
          return {a, b};
        }
        const int b = add();
        states[exit].epsilon.push_back(b);
        for (int i = node.min; i < node.max; ++i) {  // optional copies
          auto [e, x] = build(child);
          states[exit].epsilon.push_back(e);
          states[x].epsilon.push_back(b);
          exit = x;
        }
        return {a, b};
      }
    }
    return {add(), add()};
  }

  std::vector<int> closure(std::vector<int> set) const {
    std::vector<bool> seen(states.size(), false);
    for (int s : set) seen[s] = true;
    for (std::size_t i = 0; i < set.size(); ++i)
      for (int t : states[set[i]].epsilon)
        if (!seen[t]) {
          seen[t] = true;
          set.push_back(t);
        }
    std::sort(set.begin(), set.end());
    return set;
  }
};

}  // namespace

LpeAutomaton::LpeAutomaton(const std::vector<std::string>& expressions) : rule_count_(expressions.size()) {
  if (expressions.size() > kMaxRules)
    throw std::invalid_argument("at most " + std::to_string(kMaxRules) + " light path expressions per render");
  // --- NFA --------------------------------------------------------------------
  Nfa nfa;
  const int start = nfa.add();
  for (std::size_t i = 0; i < expressions.size(); ++i) {
    const auto tree = lpe::parse(expressions[i]);
    auto [entry, exit] = nfa.build(*tree);
    nfa.states[start].epsilon.push_back(entry);
    nfa.states[exit].accept |= RuleMask(1) << i;
  }

  // --- DFA by subset construction ---------------------------------------------
  std::map<std::vector<int>, int> ids;
  std::vector<std::vector<int>> sets;
  std::vector<std::int32_t> table;
  std::vector<RuleMask> accept;
  auto intern = [&](std::vector<int> set) {
    auto [it, inserted] = ids.emplace(set, int(sets.size()));
    if (inserted) {
      RuleMask m = 0;
      for (int s : set) m |= nfa.states[s].accept;
      accept.push_back(m);
      sets.push_back(std::move(set));
      table.resize(sets.size() * kSymbolCount, 0);
    }
    return it->second;
  };
  const int dfa_start = intern(nfa.closure({start}));
  for (std::size_t d = 0; d < sets.size(); ++d) {
    for (int sym = 0; sym < kSymbolCount; ++sym) {
      std::vector<int> next;
      for (int s : sets[d])
        for (const Nfa::Edge& e : nfa.states[s].edges)
          if (e.symbols & (1u << sym)) next.push_back(e.to);
      std::sort(next.begin(), next.end());
      next.erase(std::unique(next.begin(), next.end()), next.end());
      const int target = intern(nfa.closure(std::move(next)));
      table[d * kSymbolCount + sym] = target;
    }
  }
  const std::size_t n = sets.size();

  // --- states that can still reach acceptance (others are dead) ----------------
  std::vector<bool> live(n, false);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t d = 0; d < n; ++d) {
      if (live[d]) continue;
      bool l = accept[d] != 0;
      for (int sym = 0; sym < kSymbolCount && !l; ++sym) l = live[table[d * kSymbolCount + sym]];
      if (l) live[d] = changed = true;
    }
  }

  // --- minimization: refine the partition by accept mask until stable ---------
  std::vector<int> cls(n);
  {
    std::map<std::pair<bool, RuleMask>, int> initial;
    for (std::size_t d = 0; d < n; ++d)
      cls[d] = initial.emplace(std::make_pair(bool(live[d]), accept[d]), int(initial.size())).first->second;
  }
  for (std::size_t classes = 0;;) {
    std::map<std::vector<int>, int> signature_ids;
    std::vector<int> next(n);
    for (std::size_t d = 0; d < n; ++d) {
      std::vector<int> sig{cls[d]};
      for (int sym = 0; sym < kSymbolCount; ++sym) sig.push_back(cls[table[d * kSymbolCount + sym]]);
      next[d] = signature_ids.emplace(sig, int(signature_ids.size())).first->second;
    }
    cls = next;
    if (signature_ids.size() == classes) break;
    classes = signature_ids.size();
  }

  // --- renumber live classes densely; the dead class becomes kDeadState ----------
  std::map<int, std::int32_t> dense;
  for (std::size_t d = 0; d < n; ++d)
    if (live[d]) dense.emplace(cls[d], std::int32_t(dense.size()));
  auto map_state = [&](int d) { return live[d] ? dense.at(cls[d]) : kDeadState; };
  table_.assign(dense.size() * kSymbolCount, kDeadState);
  accept_.assign(dense.size(), 0);
  for (std::size_t d = 0; d < n; ++d) {
    if (!live[d]) continue;
    const std::int32_t m = dense.at(cls[d]);
    accept_[m] = accept[d];
    for (int sym = 0; sym < kSymbolCount; ++sym) table_[m * kSymbolCount + sym] = map_state(table[d * kSymbolCount + sym]);
  }
  start_ = advance(map_state(dfa_start), kSymbolCamera);
}

}  // namespace strata
