#pragma once
/// \file io/blocks.hpp
/// A file of several images: the `photo NAME` lines that start the images' blocks.

#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "lexer.hpp"

namespace resection::detail {

/// True when the line (without its comment) starts with the word `photo`.
inline bool is_photo_line(std::string_view body) {
  std::size_t i = 0;
  while (i < body.size() && (body[i] == ' ' || body[i] == '\t')) ++i;
  return body.substr(i, 5) == "photo" &&
         (i + 5 >= body.size() || body[i + 5] == ' ' || body[i + 5] == '\t' || body[i + 5] == '\r');
}

/// The `photo` lines read so far: the names and their lines (a hash table: a file of 10⁵
/// images checks each name in constant time).
using PhotoNames = std::unordered_map<std::string, int>;

/// The error of the `photo` line `raw` numbered `number` (its bytes, its name, a name given
/// twice), or an empty string; else its name goes to *name and to `names`.
inline std::string read_photo_line(std::string_view raw, int number, PhotoNames& names,
                                   std::string* name) {
  Line line;
  std::string bad;
  lex_line(raw, number, line, bad);
  if (!bad.empty()) return bad;
  if (line.tokens.size() != 2)
    return "`photo` takes 1 value (the image's name, without spaces), not " +
           std::to_string(line.tokens.size() - 1);
  *name = std::string(line.tokens[1]);
  const auto [it, added] = names.emplace(*name, number);
  if (!added)
    return "photo `" + *name + "` is given twice (first on line " + std::to_string(it->second) +
           ")";
  return {};
}

}  // namespace resection::detail
