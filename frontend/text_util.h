// Small text helpers shared by the DSL lexer and the table importers: line splitting with
// 1-based positions, whitespace tokens with columns, strict number parsing.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace polyc::frontend {

struct TextLine {
  std::string_view text; // without the line break (and without a trailing '\r')
  int number;            // 1-based
};
std::vector<TextLine> split_lines(std::string_view text);

struct Word {
  std::string_view text;
  int column; // 1-based
};
// Splits at spaces and tabs.
std::vector<Word> split_words(std::string_view line);
// The items of a list such as "x,y,dx" (command-line options), empty items dropped; items are
// not trimmed.
std::vector<std::string> split_list(std::string_view text, char separator = ',');

// The whole of `s` as a finite double (no leading '+' needed, "1e5", ".5", "-3." accepted).
std::optional<double> parse_number(std::string_view s);
std::optional<long> parse_integer(std::string_view s);

std::string lower(std::string_view s);
bool iequals(std::string_view a, std::string_view b);
std::string quote(std::string_view s); // 'text' for messages, cut when long
// Text for names and sources: control characters (tabs too) become spaces, ends trimmed, at
// most `max` bytes. The DSL lexer applies the same rule to strings, so printing round-trips.
std::string clean_text(std::string_view s, size_t max = 400);
// An imported lens is named after its file: the path's last component without its extension.
std::string lens_name_from_path(std::string_view path);

} // namespace polyc::frontend
