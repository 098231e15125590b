#include "strata/lpe/lpe_error.h"

#include "lpe/expression_excerpt.h"

namespace strata {

namespace {

constexpr std::size_t kQuotedExpressions = 3;

std::string subject(const std::string& expression, std::size_t byte_offset) {
  return "light path expression " + lpe::quoted_excerpt(expression, byte_offset);
}

std::string at_position(const std::string& expression, std::size_t byte_offset) {
  return ": at position " + std::to_string(lpe::character_position(expression, byte_offset)) + " ";
}

/// The first few expressions quoted, and how many more there are.
std::string subject(const std::vector<std::string>& expressions) {
  if (expressions.size() == 1) return subject(expressions.front(), 0);
  std::string out = "light path expressions ";
  for (std::size_t i = 0; i < expressions.size() && i < kQuotedExpressions; ++i)
    out += (i > 0 ? ", " : "") + lpe::quoted_excerpt(expressions[i], 0);
  if (expressions.size() > kQuotedExpressions)
    out += " and " + std::to_string(expressions.size() - kQuotedExpressions) + " more";
  return out + " together";
}

}  // namespace

LpeSyntaxError::LpeSyntaxError(const std::string& expression, std::size_t byte_offset, const std::string& expected)
    : LpeError(subject(expression, byte_offset) + at_position(expression, byte_offset) + "expected " + expected,
               lpe::character_position(expression, byte_offset)) {}

LpeLimitError::LpeLimitError(const std::string& expression, std::size_t byte_offset, const std::string& problem)
    : LpeError(subject(expression, byte_offset) + at_position(expression, byte_offset) + problem + "; simplify it",
               lpe::character_position(expression, byte_offset)) {}

LpeLimitError::LpeLimitError(const std::vector<std::string>& expressions, const std::string& problem)
    : LpeError(subject(expressions) + ": " + problem + (expressions.size() == 1 ? "; simplify it" : "; simplify them"),
               kNoPosition) {}

}  // namespace strata
