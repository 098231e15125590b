// LPE parsing and matching, and the proof that the default passes partition the
// path space.
#include "strata/lpe/lpe_automaton.h"

#include <gtest/gtest.h>

#include <bit>
#include <set>

#include "strata/lpe/default_passes.h"

namespace strata {
namespace {

/// Symbols of a path written as text: C, L, O, B, or R/T followed by D/G/S.
std::vector<PathSymbol> path(const std::string& s) {
  std::vector<PathSymbol> out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == ' ') continue;
    if (c == 'C') out.push_back(kSymbolCamera);
    else if (c == 'L') out.push_back(kSymbolLamp);
    else if (c == 'O') out.push_back(kSymbolObjectEmission);
    else if (c == 'B') out.push_back(kSymbolBackground);
    else {
      const char t = s[++i];
      const Scatter sc = t == 'D' ? Scatter::Diffuse : (t == 'G' ? Scatter::Glossy : Scatter::Singular);
      out.push_back(scatter_symbol(c == 'T', sc));
    }
  }
  return out;
}

RuleMask run(const LpeAutomaton& a, const std::string& p) {
  const auto syms = path(p);
  EXPECT_EQ(syms.front(), kSymbolCamera);
  std::int32_t s = a.start();
  for (std::size_t i = 1; i < syms.size(); ++i) s = a.advance(s, syms[i]);
  return a.accepted(s);
}

bool matches(const std::string& expr, const std::string& p) { return run(LpeAutomaton({expr}), p) & 1; }

TEST(Lpe, LettersGroupsSetsAndRepeats) {
  EXPECT_TRUE(matches("C D L", "C RD L"));
  EXPECT_TRUE(matches("E D L", "C TD O"));  // E is C; L covers emissive surfaces
  EXPECT_FALSE(matches("C D L", "C RG L"));
  EXPECT_FALSE(matches("C O", "C L"));
  EXPECT_TRUE(matches("C<RD>L", "C RD L"));
  EXPECT_FALSE(matches("C<RD>L", "C TD L"));
  EXPECT_TRUE(matches("C<T.>L", "C TS L"));
  EXPECT_TRUE(matches("C<.S>L", "C RS L"));
  EXPECT_TRUE(matches("C<L.>", "C L"));
  EXPECT_TRUE(matches("C [GS]+ L", "C RG TS RS L"));
  EXPECT_FALSE(matches("C [GS]+ L", "C RG RD L"));
  EXPECT_TRUE(matches("C [^D]* L", "C RG TS L"));
  EXPECT_FALSE(matches("C [^D]* L", "C RD L"));
  EXPECT_TRUE(matches("C D{2} L", "C RD RD L"));
  EXPECT_FALSE(matches("C D{2} L", "C RD L"));
  EXPECT_TRUE(matches("C D{1,3} L", "C RD RD RD L"));
  EXPECT_FALSE(matches("C D{1,3} L", "C RD RD RD RD L"));
  EXPECT_TRUE(matches("C D{2,} L", "C RD RD RD RD L"));
  EXPECT_TRUE(matches("C (D|G) S? L", "C RG L"));
  EXPECT_TRUE(matches("C (D|G) S? L", "C RD RS L"));
  EXPECT_TRUE(matches("C .* B", "C RD RG TS B"));
  EXPECT_FALSE(matches("C 'mylabel' L", "C RD L"));  // labels parse, match nothing yet
}

TEST(Lpe, SeveralExpressionsShareOneAutomaton) {
  const LpeAutomaton a({"C D L", "C .* L", "C G .* B"});
  EXPECT_EQ(run(a, "C RD L"), 0b011u);
  EXPECT_EQ(run(a, "C RG RD L"), 0b010u);
  EXPECT_EQ(run(a, "C RG RD B"), 0b100u);
  EXPECT_EQ(run(a, "C B"), 0u);
}

TEST(Lpe, DeadStateStopsClassification) {
  const LpeAutomaton a({"C D L"});
  std::int32_t s = a.advance(a.start(), scatter_symbol(false, Scatter::Glossy));
  EXPECT_EQ(s, LpeAutomaton::kDeadState);
  EXPECT_EQ(a.advance(s, kSymbolLamp), LpeAutomaton::kDeadState);
  EXPECT_EQ(a.accepted(s), 0u);
  // An expression that cannot match a camera path: the start itself is dead.
  EXPECT_EQ(LpeAutomaton({"D L"}).start(), LpeAutomaton::kDeadState);
}

TEST(Lpe, MinimizationKeepsTheAutomatonSmall) {
  // (D|D|D)* D L and D+ L are the same language: both must minimize alike.
  const LpeAutomaton a({"C (D|D|D)* D L"}), b({"C D+ L"});
  EXPECT_EQ(a.state_count(), b.state_count());
  EXPECT_LE(a.state_count(), 4u);
}

TEST(Lpe, SyntaxErrorsGiveThePositionAndWhatWasExpected) {
  const auto error_at = [](const std::string& e) -> std::pair<std::size_t, std::string> {
    try {
      LpeAutomaton a({e});
    } catch (const LpeSyntaxError& err) {
      return {err.position(), err.what()};
    }
    return {std::string::npos, ""};
  };
  auto [p1, m1] = error_at("C D (L");
  EXPECT_EQ(p1, 6u);
  EXPECT_NE(m1.find("')'"), std::string::npos) << m1;
  auto [p2, m2] = error_at("C X L");
  EXPECT_EQ(p2, 2u);
  EXPECT_NE(m2.find("C X L"), std::string::npos) << m2;  // the message quotes the expression
  EXPECT_NE(m2.find("an event"), std::string::npos) << m2;
  EXPECT_EQ(error_at("C D{3,1} L").first, 7u);  // at the upper bound
  EXPECT_EQ(error_at("C <RX> L").first, 4u);
  EXPECT_EQ(error_at("").first, 0u);
  EXPECT_EQ(error_at("C [] L").first, 3u);
  EXPECT_EQ(error_at("C 'open L").first, 9u);
}

/// The default passes as one automaton.
LpeAutomaton default_automaton() {
  std::vector<std::string> e;
  for (const auto& p : kDefaultPathPasses) e.emplace_back(p.expression);
  return LpeAutomaton(e);
}

TEST(DefaultPasses, PartitionEveryPathOnTheAutomaton) {
  // Proof over all path lengths: explore every state reachable from the start by
  // scattering events; from each, every terminal event (lamp, emissive surface,
  // world) must be accepted by exactly one default pass. The automaton is finite, so
  // this covers every path string C (R|T)(D|G|S)* (L|O|B).
  const LpeAutomaton a = default_automaton();
  std::set<std::int32_t> seen{a.start()};
  std::vector<std::int32_t> todo{a.start()};
  while (!todo.empty()) {
    const std::int32_t s = todo.back();
    todo.pop_back();
    for (const PathSymbol t : {kSymbolLamp, kSymbolObjectEmission, kSymbolBackground}) {
      const RuleMask m = a.accepted(a.advance(s, t));
      ASSERT_EQ(std::popcount(m), 1) << "state " << s << ", terminal " << int(t) << ": mask " << m;
    }
    for (int sym = kSymbolReflectDiffuse; sym < kSymbolCount; ++sym) {
      const std::int32_t n = a.advance(s, PathSymbol(sym));
      ASSERT_NE(n, LpeAutomaton::kDeadState) << "a path prefix no default pass can finish";
      if (seen.insert(n).second) todo.push_back(n);
    }
  }
  EXPECT_GE(seen.size(), 4u);
}

TEST(DefaultPasses, PartitionEveryPathUpToTheBounceLimits) {
  // The same by brute force over every path string of up to 7 scattering events.
  const LpeAutomaton a = default_automaton();
  std::size_t paths = 0;
  std::vector<std::pair<std::int32_t, int>> stack{{a.start(), 0}};
  while (!stack.empty()) {
    auto [s, depth] = stack.back();
    stack.pop_back();
    for (const PathSymbol t : {kSymbolLamp, kSymbolObjectEmission, kSymbolBackground}) {
      ASSERT_EQ(std::popcount(a.accepted(a.advance(s, t))), 1);
      ++paths;
    }
    if (depth == 7) continue;
    for (int sym = kSymbolReflectDiffuse; sym < kSymbolCount; ++sym) stack.push_back({a.advance(s, PathSymbol(sym)), depth + 1});
  }
  EXPECT_EQ(paths, 3u * (1 + 6 + 36 + 216 + 1296 + 7776 + 46656 + 279936));
}

TEST(DefaultPasses, ClassifyTheLecturesExamples) {
  const LpeAutomaton a = default_automaton();
  auto pass_of = [&](const std::string& p) {
    const RuleMask m = run(a, p);
    return std::string(kDefaultPathPasses[std::countr_zero(m)].name);
  };
  EXPECT_EQ(pass_of("C L"), "Emission");
  EXPECT_EQ(pass_of("C B"), "Environment");
  EXPECT_EQ(pass_of("C RD L"), "Diffuse Direct");
  EXPECT_EQ(pass_of("C RD B"), "Diffuse Direct");
  EXPECT_EQ(pass_of("C RD RD O"), "Diffuse Indirect");
  EXPECT_EQ(pass_of("C RD TS TS L"), "Caustic");  // light through glass onto a wall
  EXPECT_EQ(pass_of("C RD RS RD L"), "Diffuse Indirect");
  EXPECT_EQ(pass_of("C RS L"), "Glossy Direct");
  EXPECT_EQ(pass_of("C RG RD L"), "Glossy Indirect");
}

}  // namespace
}  // namespace strata
