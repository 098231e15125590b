#include "lpe/nfa.h"

namespace strata::lpe {

int Nfa::add() {
  states.emplace_back();
  return int(states.size()) - 1;
}

std::pair<int, int> Nfa::build(const Node& node) {
  using Kind = Node::Kind;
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
      const Node& child = *node.children.front();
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

std::size_t Nfa::states_for(const Node& node) {
  std::size_t children = 0;
  for (const auto& child : node.children) children += child->nfa_states;
  switch (node.kind) {
    case Node::Kind::Symbols:
      return 2;
    case Node::Kind::Concat:
      return children;
    case Node::Kind::Alternation:
      return 2 + children;
    case Node::Kind::Repeat: {
      const std::size_t copies = node.max < 0 ? std::size_t(node.min) + 1 : std::size_t(node.max);
      return 2 + copies * children;
    }
  }
  return 2;
}

}  // namespace strata::lpe
