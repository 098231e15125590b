// Light path expressions (OSL's LPE syntax) compiled together into one minimized
// DFA over the path alphabet (lpe/path_event.h). A path carries one small integer
// state; each vertex advances it with one table lookup; kDeadState means no
// requested expression can match any more, so classification stops for that path.
//
// Syntax (OSL's, with E accepted as C so Heckbert's eye-first strings work):
//   C E R T L O B      an event of that type, any scattering
//   D G S              any event with that scattering
//   .                  any event
//   <t s>              event type t and scattering s (each a letter, '.', or a set)
//   [...] [^...]       union of the single-event items inside / its complement
//   'label'            a custom label (Strata assigns none yet: matches nothing)
//   x y  x|y  (x)  x*  x+  x?  x{n}  x{n,}  x{n,m}
// Whitespace is ignored. Strata's L matches lamps and emissive surfaces (Heckbert's
// "light"); O matches emissive surfaces only. Compilation is bounded by LpeLimits
// (lpe_limits.h): beyond them it fails with LpeLimitError (lpe_error.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "strata/lpe/lpe_error.h"
#include "strata/lpe/lpe_limits.h"
#include "strata/lpe/path_event.h"

namespace strata {

using RuleMask = std::uint64_t;  ///< one bit per expression (at most 64)

class LpeAutomaton {
 public:
  static constexpr std::int32_t kDeadState = -1;
  static constexpr std::size_t kMaxRules = 64;

  /// Compiles expressions 0..n-1 (bit i of an accept mask = expression i). Throws
  /// LpeSyntaxError for a malformed expression and LpeLimitError for one (or a set)
  /// beyond LpeLimits; std::invalid_argument for more than kMaxRules expressions.
  explicit LpeAutomaton(const std::vector<std::string>& expressions);
  LpeAutomaton() = default;

  /// State after the camera event: every path starts here.
  std::int32_t start() const { return start_; }
  std::int32_t advance(std::int32_t state, PathSymbol symbol) const {
    return state < 0 ? kDeadState : table_[std::size_t(state) * kSymbolCount + symbol];
  }
  /// Expressions that accept a path that is in `state` (after its last event).
  RuleMask accepted(std::int32_t state) const { return state < 0 ? 0 : accept_[std::size_t(state)]; }
  std::size_t state_count() const { return accept_.size(); }
  std::size_t rule_count() const { return rule_count_; }

 private:
  std::int32_t start_ = kDeadState;
  std::vector<std::int32_t> table_;  ///< state_count x kSymbolCount
  std::vector<RuleMask> accept_;
  std::size_t rule_count_ = 0;
};

}  // namespace strata
