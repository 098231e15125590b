// The bounds of LPE compilation (lpe_limits.h): inputs found by fuzzing that used to
// overflow the stack, exhaust memory or compile for minutes now fail quickly with an
// LpeSyntaxError or LpeLimitError, and long ordinary expressions compile in linear time.
#include <gtest/gtest.h>
#include <pthread.h>

#include <chrono>
#include <functional>
#include <string>

#include "strata/lpe/lpe_automaton.h"

namespace strata {
namespace {

/// How compiling one expression ended.
struct Outcome {
  enum class Kind { Compiled, SyntaxError, LimitError } kind = Kind::Compiled;
  std::size_t position = LpeError::kNoPosition;
  std::string message;
  std::size_t states = 0;
  double seconds = 0;
};

Outcome compile(const std::vector<std::string>& expressions) {
  Outcome out;
  const auto begin = std::chrono::steady_clock::now();
  try {
    out.states = LpeAutomaton(expressions).state_count();
  } catch (const LpeSyntaxError& e) {
    out = {Outcome::Kind::SyntaxError, e.position(), e.what()};
  } catch (const LpeLimitError& e) {
    out = {Outcome::Kind::LimitError, e.position(), e.what()};
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  return out;
}
Outcome compile(const std::string& expression) { return compile(std::vector<std::string>{expression}); }

/// Compiles on a thread with a 1 MiB stack, smaller than the main thread's, as a
/// render or UI worker thread may have.
Outcome compile_on_small_stack(const std::string& expression) {
  Outcome out;
  std::function<void()> work = [&] { out = compile(expression); };
  pthread_attr_t attributes;
  pthread_attr_init(&attributes);
  pthread_attr_setstacksize(&attributes, std::size_t(1) << 20);
  pthread_t thread;
  const auto run = [](void* f) -> void* {
    (*static_cast<std::function<void()>*>(f))();
    return nullptr;
  };
  EXPECT_EQ(pthread_create(&thread, &attributes, run, &work), 0);
  pthread_join(thread, nullptr);
  pthread_attr_destroy(&attributes);
  return out;
}

std::string repeated(const std::string& s, std::size_t n) {
  std::string out;
  for (std::size_t i = 0; i < n; ++i) out += s;
  return out;
}

TEST(LpeLimits, DeeplyNestedGroupsAreASyntaxErrorNotAStackOverflow) {
  const Outcome deep = compile(std::string(30000, '(') + "D" + std::string(30000, ')'));
  EXPECT_EQ(deep.kind, Outcome::Kind::SyntaxError);
  EXPECT_EQ(deep.position, std::size_t(LpeLimits::kMaxNesting));  // the first '(' too many
  EXPECT_NE(deep.message.find(std::to_string(LpeLimits::kMaxNesting) + " levels of nested groups"), std::string::npos)
      << deep.message;
  // Longer than the character limit: refused before parsing.
  EXPECT_EQ(compile(std::string(100000, '(') + "D" + std::string(100000, ')')).kind, Outcome::Kind::LimitError);
}

TEST(LpeLimits, NestingFailsCleanlyOnASmallThreadStack) {
  const Outcome groups = compile_on_small_stack(std::string(10000, '(') + "D" + std::string(10000, ')'));
  EXPECT_EQ(groups.kind, Outcome::Kind::SyntaxError) << groups.message;
  // Repeat operators nest in the tree without parentheses: each wraps the one before.
  const Outcome repeats = compile_on_small_stack("C D" + std::string(60000, '?'));
  EXPECT_EQ(repeats.kind, Outcome::Kind::SyntaxError) << repeats.message;
  EXPECT_EQ(repeats.position, 3u + LpeLimits::kMaxNesting - 1);  // the operator making the tree too high
}

TEST(LpeLimits, ExpressionsAtTheNestingLimitCompileOnASmallThreadStack) {
  const int n = LpeLimits::kMaxNesting;
  EXPECT_EQ(compile_on_small_stack(std::string(std::size_t(n), '(') + "D" + std::string(std::size_t(n), ')')).kind,
            Outcome::Kind::Compiled);
  EXPECT_EQ(compile_on_small_stack("D" + std::string(std::size_t(n - 1), '?')).kind, Outcome::Kind::Compiled);
  // Each level a sequence and an alternative: the tree is twice as high as the groups are deep.
  std::string e = "D";
  for (int i = 0; i < n / 2 - 1; ++i) e = "(D " + e + "|G)";
  EXPECT_EQ(compile_on_small_stack(e).kind, Outcome::Kind::Compiled);
}

TEST(LpeLimits, ExponentialDeterminizationIsRefusedQuickly) {
  // "A D 64 events before the end" needs a DFA state per subset of the last 64 events.
  const Outcome o = compile("C .* D .{64} L");
  EXPECT_EQ(o.kind, Outcome::Kind::LimitError);
  EXPECT_EQ(o.position, LpeError::kNoPosition);
  EXPECT_NE(o.message.find("\"C .* D .{64} L\""), std::string::npos) << o.message;
  EXPECT_NE(o.message.find("more than 65536 states; simplify it"), std::string::npos) << o.message;
  EXPECT_LT(o.seconds, 5.0);
  // Below the limit the same shape still compiles, to its exact minimal size.
  EXPECT_EQ(compile("C .* D .{12} L").states, 12289u);
}

TEST(LpeLimits, MultipliedRepeatsAreRefusedBeforeBuilding) {
  const Outcome o = compile("((D{64}){64}){64}");
  EXPECT_EQ(o.kind, Outcome::Kind::LimitError);
  EXPECT_EQ(o.position, 17u);  // after the repeat that multiplies beyond the limit
  EXPECT_NE(o.message.find("more than 262144 automaton states"), std::string::npos) << o.message;
  EXPECT_LT(o.seconds, 1.0);
  EXPECT_EQ(compile("(D{64}){64}").states, 4097u);  // one repeat fewer is fine
}

TEST(LpeLimits, SubsetConstructionWorkIsBounded) {
  // A small language whose subsets are large: each DFA state holds thousands of NFA states.
  const Outcome o = compile("C (.{0,64}){64} L");
  EXPECT_EQ(o.kind, Outcome::Kind::LimitError);
  EXPECT_NE(o.message.find("steps to build"), std::string::npos) << o.message;
  EXPECT_LT(o.seconds, 5.0);
}

TEST(LpeLimits, OverlongExpressionsAreRefusedWithAShortMessage) {
  const Outcome o = compile(repeated("D ", 100000));
  EXPECT_EQ(o.kind, Outcome::Kind::LimitError);
  EXPECT_EQ(o.position, LpeLimits::kMaxCharacters);
  EXPECT_NE(o.message.find("exceeds 65536 characters"), std::string::npos) << o.message;
  EXPECT_LT(o.message.size(), 200u);
}

TEST(LpeLimits, LongSequencesCompileInLinearTime) {
  const Outcome o = compile(std::string("C") + repeated(" D", 8000) + " L");
  ASSERT_EQ(o.kind, Outcome::Kind::Compiled) << o.message;
  EXPECT_EQ(o.states, 8003u);  // camera, 8000 diffuse events, the lamp, and the accepting end
  EXPECT_LT(o.seconds, 1.0);
}

TEST(LpeLimits, ExpressionsTogetherAreBoundedAsAWhole) {
  // Each alone is small; together the DFA tracks both windows of 13 events at once.
  const std::vector<std::string> both{"C .* D .{13} L", "C .* G .{13} L"};
  EXPECT_EQ(compile({both[0]}).kind, Outcome::Kind::Compiled);
  const Outcome o = compile(both);
  EXPECT_EQ(o.kind, Outcome::Kind::LimitError);
  EXPECT_NE(o.message.find("light path expressions \"C .* D .{13} L\", \"C .* G .{13} L\" together"), std::string::npos)
      << o.message;
  EXPECT_NE(o.message.find("simplify them"), std::string::npos) << o.message;
  EXPECT_LT(o.seconds, 5.0);
}

}  // namespace
}  // namespace strata
