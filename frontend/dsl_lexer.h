// Tokens of the .lens DSL (docs/lens-language.md): identifiers, numbers, strings,
// punctuation { } [ ] , / and `#` comments. Every token knows its line and column.
#pragma once

#include "frontend/diagnostics.h"

#include <string>
#include <string_view>
#include <vector>

namespace polyc::frontend {

struct Token {
  enum class Kind { Identifier, Number, String, LBrace, RBrace, LBracket, RBracket, Comma, Slash, End };
  Kind kind = Kind::End;
  std::string_view text; // as written (for String: without quotes, escapes unresolved)
  std::string value;     // String: the unescaped contents
  double number = 0;     // Number
  int line = 1, column = 1;
  bool attached = false; // no whitespace between this token and the previous one
};

// Lexes the whole text; bad characters are reported and skipped. The last token is End.
std::vector<Token> lex_dsl(std::string_view text, DiagnosticEngine& diag);

const char* token_kind_name(Token::Kind k);

} // namespace polyc::frontend
