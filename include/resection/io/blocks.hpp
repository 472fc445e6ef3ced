#pragma once
/// \file io/blocks.hpp
/// A file of several images: the `photo NAME` lines that start the images' blocks, found
/// before anything else is read, so that an error in a `photo` line (no name, a name given
/// twice) is the whole file's.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "lexer.hpp"

namespace resection::detail {

/// A part of an observation file's text and the line number of its first line. A file of
/// several images is read, per image, as two segments: the shared lines before the first
/// `photo` line, then the image's block.
struct Segment {
  std::string_view text;
  int first_line = 1;
};

/// Where the block of one image starts.
struct BlockStart {
  std::size_t line_begin = 0;  ///< offset of the photo line
  std::size_t begin = 0;       ///< offset of the block's first line (after the photo line)
  int line = 0;                ///< the photo line
  std::string name;
};

/// True when the line (without its comment) starts with the word `photo`.
inline bool is_photo_line(std::string_view body) {
  std::size_t i = 0;
  while (i < body.size() && (body[i] == ' ' || body[i] == '\t')) ++i;
  return body.substr(i, 5) == "photo" &&
         (i + 5 >= body.size() || body[i + 5] == ' ' || body[i + 5] == '\t' || body[i + 5] == '\r');
}

/// The error of a `photo` line (its bytes, its name, a name given twice), or an empty string;
/// else its start is appended to `starts`.
inline std::string read_photo_line(std::string_view line, std::size_t line_begin, std::size_t next,
                                   int number, std::vector<BlockStart>& starts) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (line.size() > kMaxLineLength)
    return "the line is longer than " + std::to_string(kMaxLineLength) + " bytes";
  std::string bad = check_line_bytes(line);
  if (!bad.empty()) return bad;
  std::vector<std::string_view> tokens;
  split_tokens(line.substr(0, line.find('#')), tokens);
  if (tokens.size() != 2)
    return "`photo` takes 1 value (the image's name, without spaces), not " +
           std::to_string(tokens.size() - 1);
  for (const auto& st : starts)
    if (st.name == tokens[1])
      return "photo `" + std::string(tokens[1]) + "` is given twice (first on line " +
             std::to_string(st.line) + ")";
  starts.push_back({line_begin, next, number, std::string(tokens[1])});
  return {};
}

/// The `photo` lines of a text, in order (none: a file of one image). On an error in one of
/// them, *error_line and *error are set and the starts found so far returned.
inline std::vector<BlockStart> find_blocks(std::string_view text, int* error_line,
                                           std::string* error) {
  std::vector<BlockStart> starts;
  int number = 0;
  for (std::size_t pos = 0; pos < text.size();) {
    ++number;
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    const std::size_t line_begin = pos;
    pos = end + 1;
    if (number == 1) line = without_bom(line);
    if (!is_photo_line(line.substr(0, line.find('#')))) continue;
    *error = read_photo_line(line, line_begin, std::min(pos, text.size()), number, starts);
    if (!error->empty()) {
      *error_line = number;
      return starts;
    }
  }
  return starts;
}

}  // namespace resection::detail
