#pragma once
/// \file io/lexer.hpp
/// The first stage of the observation-file reader: each line (line_source.hpp cuts them) checked
/// byte by byte (tab and printable ASCII, or valid UTF-8), its CR of a CRLF line end and its
/// comment
/// ('#' to the end of the line) dropped, the rest split into tokens at spaces and tabs; and the
/// numbers of the tokens ('.' or ',' as the decimal separator).

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace resection {

/// Longest accepted line, in bytes (a guard against binary files and runaway input).
inline constexpr std::size_t kMaxLineLength = 4096;

namespace detail {

/// Length of the valid UTF-8 sequence starting at s[i], or 0 when it is not valid.
inline std::size_t utf8_sequence_length(std::string_view s, std::size_t i) {
  const auto c = static_cast<unsigned char>(s[i]);
  std::size_t n = 0;
  unsigned min_code = 0;
  unsigned code = 0;
  if (c < 0x80) return 1;
  if ((c & 0xE0) == 0xC0)
    n = 2, code = c & 0x1F, min_code = 0x80;
  else if ((c & 0xF0) == 0xE0)
    n = 3, code = c & 0x0F, min_code = 0x800;
  else if ((c & 0xF8) == 0xF0)
    n = 4, code = c & 0x07, min_code = 0x10000;
  else
    return 0;
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    const auto cc = static_cast<unsigned char>(s[i + k]);
    if ((cc & 0xC0) != 0x80) return 0;
    code = (code << 6) | (cc & 0x3F);
  }
  if (code < min_code || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return 0;
  return n;
}

/// Checks the bytes of one line (without its LF, and without the CR of a CRLF): tab and printable
/// ASCII, or valid UTF-8 other than a byte-order mark (which only the first line may start with,
/// and without_bom() removes). Returns the error message, or an empty string.
inline std::string check_line_bytes(std::string_view line) {
  for (std::size_t i = 0; i < line.size();) {
    const auto c = static_cast<unsigned char>(line[i]);
    if (c == '\r')
      return "a carriage return (\\r) not followed by a line feed: use LF or CRLF line ends";
    if (c == 0) return "a NUL byte: this is binary data, not an observation file";
    if ((c < 0x20 && c != '\t') || c == 0x7F) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "0x%02X", c);
      return std::string("a control character (") + buf + "): this is not a text observation file";
    }
    const std::size_t n = utf8_sequence_length(line, i);
    if (n == 0) return "the text is not valid UTF-8";
    if (line.substr(i, n) == "\xEF\xBB\xBF")  // U+FEFF; the one that may open the file is gone
      return "a byte-order mark (U+FEFF, invisible) after the start of the file, as `cat` of "
             "two files leaves it: remove it";
    i += n;
  }
  return {};
}

/// The text with a UTF-8 byte-order mark at its start removed.
inline std::string_view without_bom(std::string_view text) {
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  return text;
}

/// The tokens of `text` (split at spaces and tabs) into `tokens`, which is cleared first.
inline void split_tokens(std::string_view text, std::vector<std::string_view>& tokens) {
  tokens.clear();
  for (std::size_t i = 0; i < text.size();) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < text.size() && text[i] != ' ' && text[i] != '\t') ++i;
    if (i > start) tokens.push_back(text.substr(start, i - start));
  }
}

/// One line with something on it: its number and its tokens (views into the line's text).
struct Line {
  int number = 0;
  std::vector<std::string_view> tokens;
};

/// The message of a line longer than kMaxLineLength.
inline std::string line_too_long() {
  return "the line is longer than " + std::to_string(kMaxLineLength) +
         " bytes: is this an observation file?";
}

/// Lexes one line (`raw`, without its LF) numbered `number` into `line`: drops the CR of a CRLF
/// line end and the comment, checks the bytes (check_line_bytes()) and splits the rest into
/// tokens. False when the line has no tokens (blank, comment only) or is not text (then
/// `error` says why).
inline bool lex_line(std::string_view raw, int number, Line& line, std::string& error) {
  line.number = number;
  line.tokens.clear();
  if (!raw.empty() && raw.back() == '\r') raw.remove_suffix(1);  // CRLF: the CR not counted
  if (raw.size() > kMaxLineLength) {
    error = line_too_long();
    return false;
  }
  error = check_line_bytes(raw);
  if (!error.empty()) return false;
  split_tokens(raw.substr(0, raw.find('#')), line.tokens);
  return !line.tokens.empty();
}

/// Parses one number with '.' or ',' as decimal separator; false unless the whole token is a
/// finite double. *why receives the reason on failure.
inline bool parse_number(std::string_view token, double& value, std::string* why) {
  std::string s(token);
  const auto commas = std::count(s.begin(), s.end(), ',');
  const auto dots = std::count(s.begin(), s.end(), '.');
  if (commas + dots > 1) {
    *why = "has more than one decimal separator";
    return false;
  }
  std::replace(s.begin(), s.end(), ',', '.');
  const char* first = s.data();
  const char* last = s.data() + s.size();
  // from_chars takes no leading '+'
  if (last - first > 1 && first[0] == '+' && first[1] != '-') ++first;
  const auto res = std::from_chars(first, last, value, std::chars_format::general);
  if (res.ec == std::errc::result_out_of_range) {
    *why = "is out of the range of a double-precision number";
    return false;
  }
  if (res.ec != std::errc() || res.ptr != last) {
    *why = "is not a number";
    return false;
  }
  if (!std::isfinite(value)) {
    *why = "is not a finite number";
    return false;
  }
  return true;
}

/// A latitude or longitude written in degrees, minutes and seconds, `[-]D:M:S[.s][H]` or
/// `[-]D°M′S[.s]″[H]` (`'` and `"` for ′ and ″), with the hemisphere H one of N S E W (S and W
/// negative; not with a minus sign): into `degrees`, the letter into *hemisphere (0: none).
/// False when `t` is not one (*why says so when it looks like one but is wrong).
inline bool parse_dms(std::string_view token, double& degrees, std::string* why,
                      char* hemisphere = nullptr) {
  std::string text(token);
  for (const char* mark : {"\xC2\xB0", "\xE2\x80\xB2", "'"})  // ° ′ ': a separator
    for (std::size_t at; (at = text.find(mark)) != std::string::npos;)
      text.replace(at, std::string_view(mark).size(), ":");
  for (const char* mark : {"\xE2\x80\xB3", "\""})  // ″ ": the seconds' end
    for (std::size_t at; (at = text.find(mark)) != std::string::npos;)
      text.erase(at, std::string_view(mark).size());
  std::string_view t = text;
  if (t.find(':') == std::string_view::npos) return false;
  *why =
      "is not an angle d:m:s (degrees:minutes:seconds or d°m′s″, minutes and seconds below 60, "
      "then N S E W or a - before it, not both)";
  double sign = 1;
  const bool letter =
      !t.empty() && (t.back() == 'N' || t.back() == 'S' || t.back() == 'E' || t.back() == 'W');
  if (letter && (t.back() == 'S' || t.back() == 'W')) sign = -1;
  if (hemisphere != nullptr) *hemisphere = letter ? t.back() : '\0';
  if (letter) t.remove_suffix(1);
  if (!t.empty() && t.front() == '-') {
    if (letter) return false;  // -23:00:00S: which of the two?
    sign = -1, t.remove_prefix(1);
  }
  double part[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    const std::size_t colon = k < 2 ? t.find(':') : t.size();
    std::string inner;
    if (colon == std::string_view::npos || colon == 0 ||
        !parse_number(t.substr(0, colon), part[k], &inner) || part[k] < 0 ||
        (k < 2 && part[k] != std::floor(part[k])) || (k > 0 && part[k] >= 60))
      return false;
    t.remove_prefix(std::min(t.size(), colon + 1));
  }
  why->clear();
  degrees = sign * (part[0] + part[1] / 60 + part[2] / 3600);
  return true;
}

}  // namespace detail
}  // namespace resection
