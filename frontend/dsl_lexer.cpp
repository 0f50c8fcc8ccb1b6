// The .lens lexer (see dsl_lexer.h).
#include "frontend/dsl_lexer.h"

#include "frontend/text_util.h"

#include <cctype>
#include <cmath>

namespace polyc::frontend {
namespace {

bool ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
// ':' joins a maker to a glass name (OHARA:S-BAH11).
bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == ':'; }
bool digit(char c) { return std::isdigit(static_cast<unsigned char>(c)); }

} // namespace

const char* token_kind_name(Token::Kind k) {
  switch (k) {
  case Token::Kind::Identifier: return "a name";
  case Token::Kind::Number: return "a number";
  case Token::Kind::String: return "a string";
  case Token::Kind::LBrace: return "'{'";
  case Token::Kind::RBrace: return "'}'";
  case Token::Kind::LBracket: return "'['";
  case Token::Kind::RBracket: return "']'";
  case Token::Kind::Comma: return "','";
  case Token::Kind::Slash: return "'/'";
  case Token::Kind::End: return "the end of the file";
  }
  return "?";
}

std::vector<Token> lex_dsl(std::string_view text, DiagnosticEngine& diag) {
  std::vector<Token> tokens;
  size_t i = 0;
  int line = 1;
  size_t line_start = 0;
  bool space_before = true;
  auto column = [&](size_t pos) { return int(pos - line_start) + 1; };
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      line_start = ++i;
      space_before = true;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++i;
      space_before = true;
      continue;
    }
    if (c == '#') {
      while (i < text.size() && text[i] != '\n') ++i;
      space_before = true;
      continue;
    }
    // A lens is a few thousand tokens; the cap bounds memory for any 4 MiB input.
    constexpr size_t kMaxTokens = 200000;
    if (tokens.size() >= kMaxTokens) {
      diag.error(line, column(i),
                 "too many tokens (more than " + std::to_string(kMaxTokens) + "): this is not a lens file");
      break;
    }
    Token t;
    t.line = line;
    t.column = column(i);
    t.attached = !space_before;
    const size_t start = i;
    auto single = [&](Token::Kind k) {
      t.kind = k;
      ++i;
    };
    if (c == '{') single(Token::Kind::LBrace);
    else if (c == '}') single(Token::Kind::RBrace);
    else if (c == '[') single(Token::Kind::LBracket);
    else if (c == ']') single(Token::Kind::RBracket);
    else if (c == ',') single(Token::Kind::Comma);
    else if (c == '/') single(Token::Kind::Slash);
    else if (c == '"') {
      ++i;
      bool closed = false;
      while (i < text.size() && text[i] != '\n') {
        if (text[i] == '\\' && i + 1 < text.size() && (text[i + 1] == '"' || text[i + 1] == '\\')) {
          t.value += text[i + 1];
          i += 2;
          continue;
        }
        if (text[i] == '"') {
          closed = true;
          ++i;
          break;
        }
        const char ch = text[i++];
        t.value += (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ? ' ' : ch;
      }
      t.kind = Token::Kind::String;
      if (!closed) diag.error(t.line, t.column, "unterminated string: add the closing '\"' on the same line");
      if (t.value.size() > 1024) {
        diag.error(t.line, t.column, "string longer than 1024 characters");
        t.value.resize(1024);
      }
    } else if (digit(c) || c == '.' ||
               ((c == '-' || c == '+') && i + 1 < text.size() && (digit(text[i + 1]) || text[i + 1] == '.'))) {
      ++i;
      while (i < text.size() && (digit(text[i]) || text[i] == '.')) ++i;
      if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
        size_t j = i + 1;
        if (j < text.size() && (text[j] == '+' || text[j] == '-')) ++j;
        if (j < text.size() && digit(text[j])) {
          i = j;
          while (i < text.size() && digit(text[i])) ++i;
        }
      }
      t.kind = Token::Kind::Number;
      t.text = text.substr(start, i - start);
      auto v = parse_number(t.text);
      if (!v)
        diag.error(t.line, t.column, "malformed number " + quote(t.text) + ": write e.g. 12.5, -0.3 or 1e-5",
                   int(t.text.size()));
      else if (std::abs(*v) > 1e12)
        diag.error(t.line, t.column, "number " + quote(t.text) + " is out of range (|x| <= 1e12)", int(t.text.size()));
      t.number = v.value_or(0);
    } else if (ident_start(c)) {
      while (i < text.size() && ident_char(text[i])) ++i;
      t.kind = Token::Kind::Identifier;
      if (i - start > 128) diag.error(t.line, t.column, "name longer than 128 characters", 128);
    } else {
      // Skip the whole UTF-8 sequence so the message shows once per character.
      size_t n = 1;
      while (i + n < text.size() && (static_cast<unsigned char>(text[i + n]) & 0xC0) == 0x80) ++n;
      diag.error(t.line, t.column,
                 "unexpected character " + quote(text.substr(i, n)) +
                     (c == ';' ? ": statements need no ';'" : ": comments start with '#'"));
      i += n;
      space_before = true;
      continue;
    }
    if (t.kind != Token::Kind::Number && t.kind != Token::Kind::String) t.text = text.substr(start, i - start);
    if (t.kind == Token::Kind::String) t.text = text.substr(start, i - start);
    tokens.push_back(std::move(t));
    space_before = false;
    if (diag.error_count() >= DiagnosticEngine::kMaxErrors) break;
  }
  Token end;
  end.kind = Token::Kind::End;
  end.line = line;
  end.column = column(i);
  tokens.push_back(end);
  return tokens;
}

} // namespace polyc::frontend
