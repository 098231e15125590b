// Recursive-descent parser of OSL's light path expression syntax (see
// lpe/lpe_automaton.h for the grammar Strata accepts). It enforces LpeLimits as it
// goes: the nesting depth bounds its own recursion and the tree's height, and the
// NFA states of each node are summed so that repeats that multiply beyond the limit
// fail before anything large is built.
#include "lpe/lpe_parser.h"

#include <algorithm>
#include <cctype>

#include "lpe/expression_excerpt.h"
#include "lpe/nfa.h"
#include "strata/lpe/lpe_automaton.h"

namespace strata::lpe {

namespace {

constexpr SymbolSet bit(PathSymbol s) { return SymbolSet(1u << s); }

SymbolSet scatter_events(bool reflect, bool transmit, bool d, bool g, bool s) {
  SymbolSet out = 0;
  for (int t = 0; t < 2; ++t) {
    if (!(t == 0 ? reflect : transmit)) continue;
    if (d) out |= bit(scatter_symbol(t == 1, Scatter::Diffuse));
    if (g) out |= bit(scatter_symbol(t == 1, Scatter::Glossy));
    if (s) out |= bit(scatter_symbol(t == 1, Scatter::Singular));
  }
  return out;
}

/// The events a single letter stands for, or -1 when it is not a letter of the syntax.
int letter_events(char c) {
  switch (c) {
    case 'C':
    case 'E':
      return bit(kSymbolCamera);
    case 'L':
      return bit(kSymbolLamp) | bit(kSymbolObjectEmission);
    case 'O':
      return bit(kSymbolObjectEmission);
    case 'B':
      return bit(kSymbolBackground);
    case 'R':
      return scatter_events(true, false, true, true, true);
    case 'T':
      return scatter_events(false, true, true, true, true);
    case 'V':  // volume scattering: Strata has no volumes yet
    case 's':  // straight (transparent) events: none yet
      return 0;
    case 'D':
      return scatter_events(true, true, true, false, false);
    case 'G':
      return scatter_events(true, true, false, true, false);
    case 'S':
      return scatter_events(true, true, false, false, true);
    default:
      return -1;
  }
}

// The throwing paths are out of line (and take no std::string), so that the frames
// of the recursive descent stay small: its depth times theirs is the stack it needs.
[[noreturn]] void throw_syntax_error(const std::string& text, std::size_t offset, const char* expected) {
  throw LpeSyntaxError(text, offset, expected);
}

[[noreturn]] void throw_nesting_error(const std::string& text, std::size_t offset) {
  throw LpeSyntaxError(text, offset,
                       "at most " + std::to_string(LpeLimits::kMaxNesting) + " levels of nested groups and repeats");
}

[[noreturn]] void throw_too_many_nfa_states(const std::string& text, std::size_t offset) {
  throw LpeLimitError(
      text, offset, "the expression needs more than " + std::to_string(LpeLimits::kMaxNfaStates) + " automaton states");
}

class Parser {
 public:
  explicit Parser(const std::string& text) : text_(text) {}

  std::unique_ptr<Node> parse_all() {
    skip_space();
    if (at_end()) fail("an expression");
    auto node = parse_alternation();
    skip_space();
    if (!at_end()) fail("'|', an event or the end of the expression");
    return node;
  }

 private:
  const std::string& text_;
  std::size_t pos_ = 0;
  int open_groups_ = 0;

  [[noreturn]] void fail(const char* expected) const { throw_syntax_error(text_, pos_, expected); }
  void check_nfa_states(std::size_t states) const {
    if (states > LpeLimits::kMaxNfaStates) throw_too_many_nfa_states(text_, pos_);
  }

  /// Gives `node` its height and NFA state count from its children, within the limits.
  std::unique_ptr<Node> finish(std::unique_ptr<Node> node, std::size_t offset) const {
    int below = 0;
    for (const auto& child : node->children) below = std::max(below, child->height);
    node->height = below + 1;
    if (node->height > LpeLimits::kMaxNesting) throw_nesting_error(text_, offset);
    node->nfa_states = Nfa::states_for(*node);
    check_nfa_states(node->nfa_states);
    return node;
  }
  bool at_end() const { return pos_ >= text_.size(); }
  char peek() const { return at_end() ? '\0' : text_[pos_]; }
  void skip_space() {
    while (!at_end() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  void expect(char c, const char* what) {
    skip_space();
    if (peek() != c) fail(what);
    ++pos_;
  }

  std::unique_ptr<Node> parse_alternation() {
    const std::size_t begin = pos_;
    auto first = parse_concatenation();
    skip_space();
    if (peek() != '|') return first;
    auto alt = std::make_unique<Node>();
    alt->kind = Node::Kind::Alternation;
    std::size_t states = first->nfa_states;
    alt->children.push_back(std::move(first));
    while (peek() == '|') {
      ++pos_;
      alt->children.push_back(parse_concatenation());
      check_nfa_states(states += alt->children.back()->nfa_states);
      skip_space();
    }
    return finish(std::move(alt), begin);
  }

  bool starts_atom() {
    skip_space();
    const char c = peek();
    return c == '(' || c == '[' || c == '<' || c == '.' || c == '\'' || letter_events(c) >= 0;
  }

  std::unique_ptr<Node> parse_concatenation() {
    if (!starts_atom()) fail("an event (a letter, '.', '<', '[', '(' or a quoted label)");
    const std::size_t begin = pos_;
    auto cat = std::make_unique<Node>();
    cat->kind = Node::Kind::Concat;
    std::size_t states = 0;
    while (starts_atom()) {
      cat->children.push_back(parse_repeat());
      check_nfa_states(states += cat->children.back()->nfa_states);
    }
    if (cat->children.size() == 1) return std::move(cat->children.front());
    return finish(std::move(cat), begin);
  }

  int parse_number() {
    skip_space();
    if (!std::isdigit(static_cast<unsigned char>(peek()))) fail("a number");
    int n = 0;
    while (std::isdigit(static_cast<unsigned char>(peek()))) {
      n = n * 10 + (peek() - '0');
      if (n > 64) fail("a repeat count of at most 64");
      ++pos_;
    }
    return n;
  }

  std::unique_ptr<Node> parse_repeat() {
    auto node = parse_atom();
    for (;;) {
      skip_space();
      const std::size_t op = pos_;
      const char c = peek();
      int lo, hi;
      if (c == '*') {
        lo = 0, hi = -1;
        ++pos_;
      } else if (c == '+') {
        lo = 1, hi = -1;
        ++pos_;
      } else if (c == '?') {
        lo = 0, hi = 1;
        ++pos_;
      } else if (c == '{') {
        ++pos_;
        lo = parse_number();
        hi = lo;
        skip_space();
        if (peek() == ',') {
          ++pos_;
          skip_space();
          hi = peek() == '}' ? -1 : parse_number();
          if (hi >= 0 && hi < lo) fail("an upper bound not below the lower bound");
        }
        expect('}', "'}'");
      } else {
        return node;
      }
      auto rep = std::make_unique<Node>();
      rep->kind = Node::Kind::Repeat;
      rep->min = lo;
      rep->max = hi;
      rep->children.push_back(std::move(node));
      node = finish(std::move(rep), op);
    }
  }

  static std::unique_ptr<Node> symbols(SymbolSet s) {
    auto n = std::make_unique<Node>();
    n->symbols = s;
    return n;
  }

  void skip_label() {
    ++pos_;  // opening quote
    while (!at_end() && peek() != '\'') ++pos_;
    if (at_end()) fail("a closing quote");
    ++pos_;
  }

  /// One event item: a letter, '.', a <...> group or a 'label'.
  SymbolSet parse_single_event() {
    skip_space();
    const char c = peek();
    if (c == '.') {
      ++pos_;
      return kAllSymbols;
    }
    if (c == '<') return parse_group();
    if (c == '\'') {
      skip_label();
      return 0;
    }
    const int e = letter_events(c);
    if (e < 0) fail("an event letter (C E R T L O B D G S), '.', '<' or a quoted label");
    ++pos_;
    return SymbolSet(e);
  }

  SymbolSet parse_set() {
    ++pos_;  // '['
    skip_space();
    const bool negate = peek() == '^';
    if (negate) ++pos_;
    SymbolSet s = 0;
    skip_space();
    if (peek() == ']') fail("an event inside '[...]'");
    while (peek() != ']') {
      if (at_end()) fail("']'");
      s |= parse_single_event();
      skip_space();
    }
    ++pos_;
    return negate ? SymbolSet(kAllSymbols & ~s) : s;
  }

  /// Inside <...>: which event types (first item) and which scatterings (second).
  struct TypeSpec {
    bool camera = false, lamp = false, object = false, background = false, reflect = false, transmit = false;
  };
  struct ScatterSpec {
    bool none = false, d = false, g = false, s = false;
  };

  void add_type_letter(char c, TypeSpec& t) {
    switch (c) {
      case 'C': case 'E': t.camera = true; break;
      case 'L': t.lamp = t.object = true; break;
      case 'O': t.object = true; break;
      case 'B': t.background = true; break;
      case 'R': t.reflect = true; break;
      case 'T': t.transmit = true; break;
      case 'V': break;
      default: fail("an event type (C E R T L O B V), '.' or a set of them");
    }
  }
  void add_scatter_letter(char c, ScatterSpec& s) {
    switch (c) {
      case 'D': s.d = true; break;
      case 'G': s.g = true; break;
      case 'S': s.s = true; break;
      case 's': break;
      default: fail("a scattering type (D G S s), '.' or a set of them");
    }
  }

  template <typename Spec, typename Add>
  Spec parse_group_item(Spec all, Add add) {
    skip_space();
    Spec spec{};
    if (peek() == '.') {
      ++pos_;
      return all;
    }
    if (peek() == '[') {
      ++pos_;
      skip_space();
      const bool negate = peek() == '^';
      if (negate) ++pos_;
      skip_space();
      while (peek() != ']') {
        if (at_end()) fail("']'");
        add(peek(), spec);
        ++pos_;
        skip_space();
      }
      ++pos_;
      if (negate) spec = complement(spec);
      return spec;
    }
    add(peek(), spec);
    ++pos_;
    return spec;
  }
  static TypeSpec complement(TypeSpec t) {
    return {!t.camera, !t.lamp, !t.object, !t.background, !t.reflect, !t.transmit};
  }
  static ScatterSpec complement(ScatterSpec s) { return {!s.none, !s.d, !s.g, !s.s}; }

  SymbolSet parse_group() {
    ++pos_;  // '<'
    const TypeSpec types = parse_group_item(TypeSpec{true, true, true, true, true, true},
                                            [this](char c, TypeSpec& t) { add_type_letter(c, t); });
    ScatterSpec scatter{true, true, true, true};
    bool labels_required = false;
    skip_space();
    if (peek() != '>') {
      if (peek() == '\'') {
        labels_required = true;
      } else {
        scatter = parse_group_item(ScatterSpec{true, true, true, true}, [this](char c, ScatterSpec& s) { add_scatter_letter(c, s); });
        if (scatter.d && scatter.g && scatter.s) scatter.none = true;  // '.' or [DGS]: "any"
      }
      skip_space();
      while (peek() == '\'') {
        skip_label();
        labels_required = true;
        skip_space();
      }
    }
    expect('>', "'>' or a quoted label");
    if (labels_required) return 0;  // no event carries a custom label yet
    SymbolSet s = 0;
    if (scatter.none) {
      if (types.camera) s |= bit(kSymbolCamera);
      if (types.lamp) s |= bit(kSymbolLamp);
      if (types.object) s |= bit(kSymbolObjectEmission);
      if (types.background) s |= bit(kSymbolBackground);
    }
    s |= scatter_events(types.reflect, types.transmit, scatter.d, scatter.g, scatter.s);
    return s;
  }

  std::unique_ptr<Node> parse_atom() {
    skip_space();
    const char c = peek();
    if (c == '(') {
      if (++open_groups_ > LpeLimits::kMaxNesting) throw_nesting_error(text_, pos_);
      ++pos_;
      auto inner = parse_alternation();
      expect(')', "')'");
      --open_groups_;
      return inner;
    }
    if (c == '[') return symbols(parse_set());
    return symbols(parse_single_event());
  }
};

}  // namespace

std::unique_ptr<Node> parse(const std::string& expression) {
  if (character_position(expression, expression.size()) > LpeLimits::kMaxCharacters)
    throw LpeLimitError(expression, byte_offset_of_character(expression, LpeLimits::kMaxCharacters),
                        "the expression exceeds " + std::to_string(LpeLimits::kMaxCharacters) + " characters");
  return Parser(expression).parse_all();
}

}  // namespace strata::lpe
