// LPE error messages as the UI shows them: positions in characters (code points, as
// Python and Blender count them), and a short excerpt of a long expression.
#include <gtest/gtest.h>

#include <string>

#include "strata/lpe/lpe_automaton.h"

namespace strata {
namespace {

LpeSyntaxError syntax_error(const std::string& expression) {
  try {
    LpeAutomaton a({expression});
  } catch (const LpeSyntaxError& e) {
    return e;
  }
  ADD_FAILURE() << "no syntax error in " << expression;
  return LpeSyntaxError("", 0, "");
}

/// Whether `s` is well-formed UTF-8 (no sequence cut by the excerpt).
bool is_utf8(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const std::size_t length = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    if (length == 0 || i + length > s.size()) return false;
    for (std::size_t k = 1; k < length; ++k)
      if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return false;
    i += length;
  }
  return true;
}

TEST(LpeErrorMessages, PositionsCountCharactersNotBytes) {
  // 'é' and 'ü' take two bytes each, '€' three: X is character 10 but byte 14.
  const LpeSyntaxError e = syntax_error("C 'éü€' D X L");
  EXPECT_EQ(e.position(), 10u);
  EXPECT_NE(std::string(e.what()).find("at position 10 expected"), std::string::npos) << e.what();
  // A character the syntax does not know is one position, however many bytes.
  EXPECT_EQ(syntax_error("C ü L").position(), 2u);
  EXPECT_EQ(syntax_error("C 'ü' ü L").position(), 6u);
}

TEST(LpeErrorMessages, LongExpressionsAreQuotedByAShortExcerpt) {
  const std::string expression = "C" + std::string(40000, 'D') + "X" + std::string(20000, 'G') + "L";
  const LpeSyntaxError e = syntax_error(expression);
  const std::string message = e.what();
  EXPECT_EQ(e.position(), 40001u);
  EXPECT_LT(message.size(), 200u) << message;
  EXPECT_NE(message.find("\"..." + std::string(20, 'D') + "X"), std::string::npos) << message;  // what led to it
  EXPECT_NE(message.find("XGGGG"), std::string::npos) << message;
  EXPECT_NE(message.find("GGG...\""), std::string::npos) << message;
  EXPECT_NE(message.find("at position 40001 expected"), std::string::npos) << message;
}

TEST(LpeErrorMessages, ExcerptsDoNotCutCharacters) {
  std::string labels;
  for (int i = 0; i < 2000; ++i) labels += "'é€' ";
  const LpeSyntaxError e = syntax_error("C " + labels + "X" + labels + "L");
  EXPECT_EQ(e.position(), 2u + 2000 * 5);
  EXPECT_TRUE(is_utf8(e.what())) << e.what();
  EXPECT_LT(std::string(e.what()).size(), 250u);
}

TEST(LpeErrorMessages, ShortExpressionsAreQuotedWhole) {
  const std::string expression = "C D D D D D D D D D D D D D D D D D D D D D D D D D D D X L";
  const LpeSyntaxError e = syntax_error(expression);
  EXPECT_NE(std::string(e.what()).find("\"" + expression + "\""), std::string::npos) << e.what();
}

}  // namespace
}  // namespace strata
