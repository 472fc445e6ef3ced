#pragma once
/// \file io/line_source.hpp
/// Where the reader's lines come from: a text in memory (TextLines) or a stream read in chunks
/// (StreamLines). Neither holds more than one chunk and the line being read, so a stream is
/// never read whole: memory is bounded by kMaxLineLength and what the reader keeps, and endless
/// or binary input (/dev/zero, a line with no end) stops within the first kilobytes.

#include <algorithm>
#include <cstddef>
#include <istream>
#include <string>
#include <string_view>

#include "lexer.hpp"

namespace resection::detail {

/// The message of line that is longer than kMaxLineLength, from its first bytes: binary data
/// (a NUL byte, a control character, not UTF-8: check_line_bytes()) or a line too long.
inline std::string overlong_line(std::string_view start) {
  // The last 3 bytes may cut a UTF-8 sequence: not checked.
  std::string bad = check_line_bytes(start.substr(0, kMaxLineLength - 3));
  return bad.empty() ? line_too_long() : bad;
}

/// How the lines of a source ended.
struct LinesEnd {
  int last = 0;          ///< the number of the last line read
  std::string too_long;  ///< line `last` is longer than kMaxLineLength, why (overlong_line())
  bool failed = false;   ///< the stream could not be read (an I/O error, a directory)
  bool empty = false;    ///< no byte at all, or only a UTF-8 byte-order mark
};

/// The lines of a text in memory.
class TextLines {
 public:
  explicit TextLines(std::string_view text) : text_(text) {}

  /// The next line (without its LF) into `raw`; false at the end, or at a line longer than
  /// kMaxLineLength (end().too_long says why).
  bool next(std::string_view& raw) {
    if (pos_ >= text_.size()) return false;
    std::size_t stop = text_.find('\n', pos_);
    if (stop == std::string_view::npos) stop = text_.size();
    ++number_;
    const bool cr = stop > pos_ && text_[stop - 1] == '\r';  // a CRLF line end: the CR not counted
    if (stop - pos_ > kMaxLineLength + (cr ? 1 : 0)) {
      too_long_ = overlong_line(text_.substr(pos_, kMaxLineLength));
      return false;
    }
    raw = text_.substr(pos_, stop - pos_);
    pos_ = stop + 1;
    return true;
  }

  int number() const { return number_; }
  std::size_t size_hint() const { return text_.size(); }  ///< the text's bytes
  LinesEnd end() const { return {number_, too_long_, false, without_bom(text_).empty()}; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int number_ = 0;
  std::string too_long_;
};

/// The lines of a stream, read in chunks of 64 KiB.
class StreamLines {
 public:
  explicit StreamLines(std::istream& in) : in_(in) {}

  /// The bytes left in a seekable stream (a file), else 0: a hint, never relied on.
  std::size_t size_hint() {
    const std::istream::pos_type here = in_.tellg();
    if (here == std::istream::pos_type(-1) || !in_.seekg(0, std::ios::end)) {
      in_.clear();
      return 0;
    }
    const std::istream::pos_type end = in_.tellg();
    in_.seekg(here);
    in_.clear();
    return end != std::istream::pos_type(-1) && end > here ? std::size_t(end - here) : 0;
  }

  /// The next line (without its LF) into `raw`, valid until the next call; false at the end,
  /// at a line longer than kMaxLineLength (end().too_long says why) or on a read error
  /// (end().failed).
  bool next(std::string_view& raw) {
    for (;;) {
      pos_ = std::min(pos_, buffer_.size());  // past the end after a last line without LF
      const std::size_t stop = buffer_.find('\n', pos_);
      const std::size_t length = (stop == std::string::npos ? buffer_.size() : stop) - pos_;
      // The CR of a CRLF line end is not counted (an unfinished line may still end in one).
      const bool cr = length > 0 && buffer_[pos_ + length - 1] == '\r';
      if (length > kMaxLineLength + (cr || stop == std::string::npos ? 1 : 0)) {
        ++number_;
        too_long_ = overlong_line(std::string_view(buffer_).substr(pos_, kMaxLineLength));
        return false;
      }
      if (stop != std::string::npos || (eof_ && length > 0)) {
        raw = std::string_view(buffer_).substr(pos_, length);
        pos_ += length + 1;
        ++number_;
        return true;
      }
      if (eof_ || !refill()) return false;
    }
  }

  int number() const { return number_; }
  LinesEnd end() const {
    return {number_, too_long_, failed_,
            bytes_ == 0 || (bytes_ == 3 && without_bom(head_).empty())};
  }

 private:
  /// Drops the lines already returned and appends the next chunk; false on a read error.
  bool refill() {
    buffer_.erase(0, std::min(pos_, buffer_.size()));
    pos_ = 0;
    char chunk[1 << 16];
    in_.read(chunk, sizeof chunk);
    const auto got = std::size_t(in_.gcount());
    if (in_.bad()) {
      failed_ = true;
      return false;
    }
    if (head_.size() < 3) head_.append(chunk, std::min(got, 3 - head_.size()));
    bytes_ += got;
    buffer_.append(chunk, got);
    eof_ = got < sizeof chunk;
    return true;
  }

  std::istream& in_;
  std::string buffer_;     ///< the chunk(s) holding the line being read
  std::size_t pos_ = 0;    ///< the start of the next line in buffer_
  std::string head_;       ///< the stream's first 3 bytes (a byte-order mark?)
  std::size_t bytes_ = 0;  ///< bytes read
  int number_ = 0;
  bool eof_ = false;
  std::string too_long_;
  bool failed_ = false;
};

}  // namespace resection::detail
