#pragma once
/// \file io.hpp
/// The observation-file reader, usable by any tool (not only the CLI).
///
/// Format (one item per line; comments run from '#' to the end of the line):
///   f 153.010                     principal distance [mm] (required, > 0)
///   pp 0 0                        principal point x0 y0 [mm] (default 0 0)
///   sigma 0.40                    std dev of the photo coordinates [mm]: σ, or σx σy
///                                 (absent: unit weights, relative precision)
///   approx X0 Y0 Z0 ω φ κ         approximation: [m] and [degrees] (optional: without it the
///                                 closed-form start of closed_form.hpp is used)
///   radial K1 [K2 [K3]]           lens distortion (InteriorOrientation): mm⁻², mm⁻⁴, mm⁻⁶
///   decentering P1 P2             [mm⁻¹]
///   affinity B1 B2                [unitless]                        (absent: zero)
///   image W H PS                  the rows give (column, row) in pixels of an image of W × H px
///                                 of PS mm (PixelGrid); `sigma` and sx sy are then in px
///   sigma_ground σ | σX σY σZ     std devs of the ground coordinates [m] (0, the default: fixed)
///   prior X0 Y0 Z0 ω φ κ          priors (GNSS/IMU) [m, degrees], `-` for none, with
///   prior_sigma sX0 … sκ          their std devs [m, degrees]
///   fix NAME…                     hold X0 Y0 Z0 omega phi kappa (any subset) at `approx`
///   estimate NAME…                self-calibrate f x0 y0 K1 K2 K3 P1 P2 B1 B2 (any subset)
///   columns NAME…                 the fields of the point rows (before the first row): id x y
///                                 X Y Z (required), sx sy [mm or px], rxy, sX sY sZ [m], use
///                                 (control, check or off); `-` in an optional field: not given
///   ID x y X Y Z                  a point row: any id that is not a keyword, x y [mm], X Y Z [m]
/// Numbers take '.' or ',' as the decimal separator (the seed's table writes 153,010); fields are
/// separated by spaces or tabs; CRLF line ends, a UTF-8 byte-order mark and trailing comments
/// are accepted. The reader never throws: it returns a ReadResult whose error, if any, names
/// the file, the line and the point.

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "observations.hpp"
#include "orientation.hpp"

namespace resection {

/// What a point row is for (the `use` column).
enum class PointUse { control, check, off };

/// What went wrong while reading an observation file.
struct ReadError {
  enum class Kind {
    none,   ///< no error
    io,     ///< the file could not be opened or read
    parse,  ///< the contents are not a valid observation file
  };
  Kind kind = Kind::none;
  std::string file;     ///< the name the file was given as
  int line = 0;         ///< 1-based line number (0 for I/O errors)
  std::string message;  ///< what is wrong, naming the point id where there is one

  /// "FILE:LINE: message" (or "FILE: message" without a line).
  std::string what() const {
    return file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + message;
  }
};

/// The contents of an observation file.
struct ObservationFile {
  /// Camera, weights, control points (problem.points) and check points (problem.check_points),
  /// each with its line number; photo coordinates and σ in mm (converted from px with `image`).
  Problem<double> problem;
  /// From `approx` (angles converted to radians); empty when the file has none.
  std::optional<ExteriorOrientation<double>> approximation;
  /// From `image`: the rows were pixels (column, row); empty when they were mm.
  std::optional<PixelGrid> pixels;
  /// The rows with `use off`: read, checked, not used.
  std::vector<ControlPoint<double>> off_points;
  /// The `use` of every point row, in file order.
  std::vector<PointUse> uses;
  int line_f = 0, line_pp = 0, line_sigma = 0, line_approx = 0;  ///< where each keyword was
  int line_radial = 0, line_decentering = 0, line_affinity = 0, line_image = 0;
  int line_sigma_ground = 0, line_prior = 0, line_prior_sigma = 0, line_fix = 0;
  int line_estimate = 0, line_columns = 0;
};

/// A parse result: `error.kind == none` and the data, or the first error found.
struct ReadResult {
  ObservationFile data;
  ReadError error;
  bool ok() const { return error.kind == ReadError::Kind::none; }
};

/// Longest accepted line, in bytes (a guard against binary files and runaway input).
inline constexpr std::size_t kMaxLineLength = 4096;

/// The keywords of the format, in the order the reader documents them.
inline constexpr const char* kKeywords[] = {
    "f",     "pp",           "sigma", "approx",      "radial", "decentering", "affinity",
    "image", "sigma_ground", "prior", "prior_sigma", "fix",    "estimate",    "columns"};

/// The column names `columns` accepts.
inline constexpr const char* kColumnNames[] = {"id", "x",   "y",  "X",  "Y",  "Z",  "sx",
                                               "sy", "rxy", "sX", "sY", "sZ", "use"};

namespace detail {
/// The columns of kColumnNames, in its order (the ones after Z are optional).
enum class Column { id, x, y, X, Y, Z, sx, sy, rxy, sX, sY, sZ, use };
}  // namespace detail

namespace detail {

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

/// Levenshtein distance, for "did you mean" suggestions on short tokens.
inline std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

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

}  // namespace detail

namespace detail {
/// Checks the bytes of one line (without its LF, and without the CR of a CRLF): tab and printable
/// ASCII, or valid UTF-8. Returns the error message, or an empty string.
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
    i += n;
  }
  return {};
}

/// A part of an observation file's text and the line number of its first line. A file of
/// several images (`photo` blocks) is parsed, per image, as two segments: the shared lines before
/// the first `photo` line, then the image's block.
struct Segment {
  std::string_view text;
  int first_line = 1;
};

/// An id of a point row and its line (the id points into the file's text).
struct IdLine {
  std::string_view id;
  int line = 0;
};

/// The first duplicate id in file order, among the rows before line `before`: the id, the line
/// it was first used on and the line it comes again (0 when there is none). Sorts (O(n log n))
/// instead of hashing every id as it is read.
inline IdLine first_duplicate(std::vector<IdLine>& ids, int before, int* first_line) {
  std::stable_sort(ids.begin(), ids.end(),
                   [](const IdLine& a, const IdLine& b) { return a.id < b.id; });
  IdLine dup;
  for (std::size_t i = 1; i < ids.size(); ++i)
    if (ids[i].id == ids[i - 1].id && ids[i].line < before &&
        (dup.line == 0 || ids[i].line < dup.line)) {
      std::size_t k = i - 1;  // the first use: the smallest line of the equal run
      while (k > 0 && ids[k - 1].id == ids[i].id) --k;
      dup = ids[i];
      *first_line = ids[k].line;
    }
  return dup;
}
}  // namespace detail

namespace detail {
/// parse_observations() without the check for duplicate ids, which it collects into `ids`, over
/// one segment (a file of one image) or two (the shared lines of a file of several images, then
/// one image's block: there the block may give again what the shared lines gave, and `approx`,
/// `prior`, `prior_sigma`, `fix` and point rows belong to the block only).
inline ReadResult parse_rows(const Segment* segments, std::size_t num_segments,
                             const std::string& source, std::vector<IdLine>& ids) {
  ReadResult result;
  ObservationFile& out = result.data;
  auto fail = [&](int line, std::string message) {
    result.error.kind = ReadError::Kind::parse;
    result.error.file = source;
    result.error.line = line;
    result.error.message = std::move(message);
    return result;
  };

  const bool blocks = num_segments > 1;
  if (!blocks) {
    std::string_view text = segments[0].text;
    if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
    if (text.empty()) return fail(1, "the file is empty: expected `f`, `approx` and point rows");
  }

  bool have_f = false;
  std::vector<std::string> columns = {"id", "x", "y", "X", "Y", "Z"};
  std::vector<Column> kinds;  // the columns as indices into kColumnNames
  int first_row_line = 0;
  Eigen::Matrix<double, 6, 1> prior =
      Eigen::Matrix<double, 6, 1>::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Matrix<double, 6, 1> prior_sigma = prior;
  int line_no = 0;
  int block_line = 0;  // first line of the image block being read (0: the shared lines)
  std::vector<std::string_view> tokens;
  for (std::size_t seg = 0; seg < num_segments; ++seg) {
    std::string_view text = segments[seg].text;
    if (seg == 0 && text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
    line_no = segments[seg].first_line - 1;
    block_line = blocks && seg > 0 ? segments[seg].first_line : 0;
    const bool shared = blocks && seg == 0;
    std::size_t pos = 0;
    while (pos < text.size()) {
      ++line_no;
      std::size_t end = text.find('\n', pos);
      if (end == std::string_view::npos) end = text.size();
      std::string_view line = text.substr(pos, end - pos);
      pos = end + 1;
      if (line.size() > kMaxLineLength)
        return fail(line_no, "the line is longer than " + std::to_string(kMaxLineLength) +
                                 " bytes (" + std::to_string(line.size()) +
                                 "): is this an observation file?");
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      // Characters: tab and printable ASCII, or valid UTF-8; a lone CR or a NUL byte is an error.
      {
        std::string bad = check_line_bytes(line);
        if (!bad.empty()) return fail(line_no, std::move(bad));
      }
      const std::size_t hash = line.find('#');
      if (hash != std::string_view::npos) line = line.substr(0, hash);

      tokens.clear();
      for (std::size_t i = 0; i < line.size();) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
        const std::size_t start = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
        if (i > start) tokens.push_back(line.substr(start, i - start));
      }
      if (tokens.empty()) continue;

      const std::string_view key = tokens[0];
      const std::size_t nvalues = tokens.size() - 1;
      // Parses the values of this line into v; on error returns the message. With dash_ok a value
      // `-` gives NaN ("not given").
      double v[6] = {0, 0, 0, 0, 0, 0};
      auto numbers = [&](const std::string& what, bool dash_ok = false) -> std::string {
        for (std::size_t k = 0; k < nvalues && k < 6; ++k) {
          std::string why;
          if (dash_ok && tokens[k + 1] == "-") {
            v[k] = std::numeric_limits<double>::quiet_NaN();
            continue;
          }
          if (!detail::parse_number(tokens[k + 1], v[k], &why))
            return "value " + std::to_string(k + 1) + " of " + what + ", `" +
                   std::string(tokens[k + 1]) + "`, " + why;
        }
        return {};
      };
      // Given once; in an image block, what the shared lines gave may be given again (override).
      auto once = [&](int& where, const char* name) -> std::string {
        if (where != 0 && !(block_line > 0 && where < block_line))
          return std::string("the keyword `") + name + "` is given twice (first on line " +
                 std::to_string(where) + ")";
        where = line_no;
        return {};
      };
      // In the shared lines of a file of several images: what belongs to one image.
      auto image_only = [&](const std::string& what) {
        return what +
               " belongs to an image: put it after the image's `photo` line (the lines "
               "before the first `photo` line hold what the images share)";
      };
      // "`name` takes lo [to hi] value(s) (what), not N" unless lo ≤ N ≤ hi.
      auto count = [&](const char* name, std::size_t lo, std::size_t hi,
                       const char* what) -> std::string {
        if (nvalues >= lo && nvalues <= hi) return {};
        return std::string("`") + name + "` takes " +
               (lo == hi ? std::to_string(lo) : std::to_string(lo) + " to " + std::to_string(hi)) +
               (hi == 1 ? " value (" : " values (") + what + "), not " + std::to_string(nvalues);
      };
      std::string err;
      if (key == "f") {
        if (!(err = once(out.line_f, "f")).empty()) return fail(line_no, err);
        if (!(err = count("f", 1, 1, "the principal distance [mm]")).empty())
          return fail(line_no, err);
        if (!(err = numbers("`f`")).empty()) return fail(line_no, err);
        if (!(v[0] > 0))
          return fail(line_no,
                      "the principal distance f must be > 0 [mm], not " + std::string(tokens[1]));
        out.problem.interior.f = v[0];
        have_f = true;
      } else if (key == "pp") {
        if (!(err = once(out.line_pp, "pp")).empty()) return fail(line_no, err);
        if (!(err = count("pp", 2, 2, "x0 y0 [mm]")).empty()) return fail(line_no, err);
        if (!(err = numbers("`pp`")).empty()) return fail(line_no, err);
        out.problem.interior.x0 = v[0];
        out.problem.interior.y0 = v[1];
      } else if (key == "sigma") {
        if (!(err = once(out.line_sigma, "sigma")).empty()) return fail(line_no, err);
        if (nvalues != 1 && nvalues != 2)
          return fail(line_no,
                      "`sigma` takes 1 value (σx = σy) or 2 (σx σy) [mm, or px with "
                      "`image`], not " +
                          std::to_string(nvalues));
        if (!(err = numbers("`sigma`")).empty()) return fail(line_no, err);
        if (nvalues == 1) v[1] = v[0];
        if (!(v[0] > 0) || !(v[1] > 0))
          return fail(line_no, "a standard deviation must be > 0 [mm]");
        out.problem.image_sigma << v[0], v[1];
        out.problem.sigma_given = true;
      } else if (key == "approx") {
        if (shared) return fail(line_no, image_only("`approx`"));
        if (!(err = once(out.line_approx, "approx")).empty()) return fail(line_no, err);
        if (!(err = count("approx", 6, 6, "X0 Y0 Z0 [m], omega phi kappa [degrees]")).empty())
          return fail(line_no, err);
        if (!(err = numbers("`approx`")).empty()) return fail(line_no, err);
        out.approximation =
            ExteriorOrientation<double>::from_degrees(v[0], v[1], v[2], v[3], v[4], v[5]);
      } else if (key == "radial" || key == "decentering" || key == "affinity") {
        const bool radial = key == "radial";
        int& where = radial                 ? out.line_radial
                     : key == "decentering" ? out.line_decentering
                                            : out.line_affinity;
        const std::string name(key);
        if (!(err = once(where, name.c_str())).empty()) return fail(line_no, err);
        if (!(err = radial ? count("radial", 1, 3, "K1 [K2 [K3]], mm^-2 mm^-4 mm^-6")
                           : count(name.c_str(), 2, 2,
                                   key == "decentering" ? "P1 P2 [mm^-1]" : "B1 B2 [unitless]"))
                 .empty())
          return fail(line_no, err);
        if (!(err = numbers("`" + name + "`")).empty()) return fail(line_no, err);
        auto& io = out.problem.interior;
        if (radial)
          io.K1 = v[0], io.K2 = nvalues > 1 ? v[1] : 0.0, io.K3 = nvalues > 2 ? v[2] : 0.0;
        else if (key == "decentering")
          io.P1 = v[0], io.P2 = v[1];
        else
          io.B1 = v[0], io.B2 = v[1];
      } else if (key == "image") {
        if (!(err = once(out.line_image, "image")).empty()) return fail(line_no, err);
        if (!(err = count("image", 3, 3, "WIDTH HEIGHT [px] PIXEL_SIZE [mm]")).empty())
          return fail(line_no, err);
        if (!(err = numbers("`image`")).empty()) return fail(line_no, err);
        if (!(v[0] > 0) || !(v[1] > 0) || !(v[2] > 0))
          return fail(line_no, "the image size [px] and the pixel size [mm] must be > 0");
        out.pixels = PixelGrid{v[0], v[1], v[2]};
      } else if (key == "sigma_ground") {
        if (!(err = once(out.line_sigma_ground, "sigma_ground")).empty()) return fail(line_no, err);
        if (nvalues != 1 && nvalues != 3)
          return fail(line_no,
                      "`sigma_ground` takes 1 value (σX = σY = σZ) or 3 (σX σY σZ) [m; 0: fixed], "
                      "not " +
                          std::to_string(nvalues));
        if (!(err = numbers("`sigma_ground`")).empty()) return fail(line_no, err);
        if (nvalues == 1) v[1] = v[2] = v[0];
        if (v[0] < 0 || v[1] < 0 || v[2] < 0)
          return fail(line_no, "a standard deviation of the ground coordinates must be >= 0 [m]");
        out.problem.ground_sigma << v[0], v[1], v[2];
      } else if (key == "prior" || key == "prior_sigma") {
        const bool is_sigma = key == "prior_sigma";
        const std::string name(key);
        if (shared) return fail(line_no, image_only("`" + name + "`"));
        if (!(err = once(is_sigma ? out.line_prior_sigma : out.line_prior, name.c_str())).empty())
          return fail(line_no, err);
        if (!(err = count(name.c_str(), 6, 6,
                          is_sigma ? "sX0 sY0 sZ0 [m], somega sphi skappa [degrees]; - for none"
                                   : "X0 Y0 Z0 [m], omega phi kappa [degrees]; - for none"))
                 .empty())
          return fail(line_no, err);
        if (!(err = numbers("`" + name + "`", true)).empty()) return fail(line_no, err);
        auto& dst = is_sigma ? prior_sigma : prior;
        for (int k = 0; k < 6; ++k) {
          if (is_sigma && !std::isnan(v[k]) && !(v[k] > 0))
            return fail(line_no, std::string("the prior's standard deviation of ") +
                                     eop_names[std::size_t(k)] +
                                     " must be > 0 (to hold a parameter, use `fix`)");
          dst(k) = k < 3 ? v[k] : deg_to_rad(v[k]);
        }
      } else if (key == "fix" || key == "estimate") {
        const bool fix = key == "fix";
        const std::string name(key);
        if (shared && fix) return fail(line_no, image_only("`fix`"));
        const bool override_shared =
            !fix && out.line_estimate != 0 && out.line_estimate < block_line;
        if (!(err = once(fix ? out.line_fix : out.line_estimate, name.c_str())).empty())
          return fail(line_no, err);
        if (override_shared) out.problem.estimate = {};  // the block's list replaces the shared one
        if (nvalues == 0)
          return fail(line_no, fix ? "`fix` takes the names of parameters: X0 Y0 Z0 omega phi kappa"
                                   : "`estimate` takes the names of parameters: f x0 y0 K1 K2 K3 "
                                     "P1 P2 B1 B2");
        for (std::size_t k = 1; k < tokens.size(); ++k) {
          int found = -1;
          const int count_names = fix ? kNumEop : kNumIop;
          for (int j = 0; j < count_names; ++j)
            if (tokens[k] == (fix ? eop_names[std::size_t(j)] : iop_names[std::size_t(j)]))
              found = j;
          if (found < 0)
            return fail(
                line_no,
                "`" + name + "`: unknown parameter `" + std::string(tokens[k]) + "` (known: " +
                    (fix ? "X0 Y0 Z0 omega phi kappa" : "f x0 y0 K1 K2 K3 P1 P2 B1 B2") + ")");
          auto& flag = fix ? out.problem.fixed[std::size_t(found)]
                           : out.problem.estimate[std::size_t(found)];
          if (flag)
            return fail(line_no, "`" + name + "`: `" + std::string(tokens[k]) + "` is named twice");
          flag = true;
        }
      } else if (key == "columns") {
        if (!(err = once(out.line_columns, "columns")).empty()) return fail(line_no, err);
        if (first_row_line != 0)
          return fail(line_no, "`columns` must come before the point rows (the first is on line " +
                                   std::to_string(first_row_line) + ")");
        columns.clear();
        for (std::size_t k = 1; k < tokens.size(); ++k) {
          const std::string c(tokens[k]);
          bool known = false;
          for (const char* name : kColumnNames) known = known || c == name;
          if (!known)
            return fail(line_no, "`columns`: unknown column `" + c +
                                     "` (known: id x y X Y Z sx sy rxy sX sY sZ use)");
          if (std::find(columns.begin(), columns.end(), c) != columns.end())
            return fail(line_no, "`columns`: `" + c + "` is named twice");
          columns.push_back(c);
        }
        for (const char* required : {"id", "x", "y", "X", "Y", "Z"})
          if (std::find(columns.begin(), columns.end(), required) == columns.end())
            return fail(line_no, std::string("`columns` must name `") + required +
                                     "` (required: id x y X Y Z)");
        auto has = [&](const char* c) {
          return std::find(columns.begin(), columns.end(), c) != columns.end();
        };
        if (has("sy") && !has("sx")) return fail(line_no, "`columns`: `sy` needs `sx`");
        if (has("rxy") && !has("sx")) return fail(line_no, "`columns`: `rxy` needs `sx`");
        if ((has("sY") || has("sZ")) && !has("sX"))
          return fail(line_no, "`columns`: `sY` and `sZ` need `sX`");
      } else if (shared && key == "photo") {
        return fail(line_no, "internal: a `photo` line inside the shared lines");
      } else {
        const std::string id(key);
        if (shared)
          return fail(line_no, image_only("a point row (`" + id + "` …)") +
                                   "; or is it a misspelt keyword?");
        if (tokens.size() != columns.size()) {
          std::string msg = "a point row has " + std::to_string(columns.size()) + " fields (" +
                            [&] {
                              std::string c;
                              for (const auto& name : columns) c += (c.empty() ? "" : " ") + name;
                              return c;
                            }() +
                            "); `" + id + "` is followed by " + std::to_string(nvalues) +
                            (nvalues == 1 ? " value" : " values");
          std::string best;
          std::size_t best_d = 3;
          // A keyword suggestion only for an id that starts like a word (not `2` → `f`).
          const bool wordlike = std::isalpha(static_cast<unsigned char>(id[0])) != 0;
          for (const char* kw : kKeywords) {
            if (!wordlike) break;
            const std::size_t d = detail::edit_distance(id, kw);
            if (d < best_d && d <= std::max<std::size_t>(1, id.size() / 3)) best = kw, best_d = d;
          }
          if (!best.empty())
            msg += ": a misspelt keyword? did you mean `" + best + "`?";
          else if (tokens.size() < columns.size())
            msg += " (a misspelt keyword, or a value missing?)";
          return fail(line_no, msg);
        }
        if (first_row_line == 0) {
          first_row_line = line_no;
          // The column of each field, as an index into kColumnNames (compared once, not per row),
          // and room for the rows: about one per remaining line.
          kinds.clear();
          for (const auto& c : columns)
            for (std::size_t j = 0; j < std::size(kColumnNames); ++j)
              if (c == kColumnNames[j]) kinds.push_back(Column(j));
          const std::size_t rows =
              std::size_t(
                  std::count(text.begin() + long(std::min(pos, text.size())), text.end(), '\n')) +
              1;
          out.problem.points.reserve(rows);
          out.uses.reserve(rows);
          ids.reserve(rows);
        }
        ControlPoint<double> p;
        p.id = id;
        p.line = line_no;
        PointUse use = PointUse::control;
        for (std::size_t k = 1; k < tokens.size(); ++k) {
          const Column kind = kinds[k];
          const std::string& c = columns[k];
          const std::string_view t = tokens[k];
          if (kind == Column::id) continue;
          if (kind == Column::use) {
            if (t == "control")
              use = PointUse::control;
            else if (t == "check")
              use = PointUse::check;
            else if (t == "off")
              use = PointUse::off;
            else
              return fail(line_no, "point " + id + ": `use` is `control`, `check` or `off`, not `" +
                                       std::string(t) + "`");
            continue;
          }
          const bool optional = kind > Column::Z;
          double value = std::numeric_limits<double>::quiet_NaN();
          std::string why;
          if (!(optional && t == "-") && !detail::parse_number(t, value, &why))
            return fail(line_no, "value " + std::to_string(k) + " of point " + id + ", `" +
                                     std::string(t) + "`, " + why + " (column " + c + ")");
          switch (kind) {
            case Column::x:
            case Column::y:  // x y: the photo coordinates, in Column's order
              p.image(int(kind) - int(Column::x)) = value;
              break;
            case Column::X:
            case Column::Y:
            case Column::Z:  // X Y Z: the ground coordinates, in Column's order
              p.ground(int(kind) - int(Column::X)) = value;
              break;
            case Column::sx:
            case Column::sy:
              if (!std::isnan(value) && !(value > 0))
                return fail(line_no,
                            "point " + id + ": " + c + " must be > 0, not " + std::string(t));
              if (kind == Column::sx)
                p.sigma << value, value;  // sy, when a column, overrides
              else
                p.sigma(1) = value;
              break;
            case Column::sX:
            case Column::sY:
            case Column::sZ:
              if (!std::isnan(value) && !(value >= 0))
                return fail(line_no, "point " + id + ": " + c +
                                         " must be >= 0 [m] (0: fixed), not " + std::string(t));
              if (kind == Column::sX)
                p.ground_sigma << value, value, value;
              else
                p.ground_sigma(kind == Column::sY ? 1 : 2) = value;
              break;
            case Column::rxy:
              if (!std::isnan(value) && !(std::abs(value) < 1))
                return fail(line_no,
                            "point " + id + ": rxy must lie in (-1, 1), not " + std::string(t));
              p.rho = std::isnan(value) ? 0.0 : value;
              break;
            default:
              break;
          }
        }
        if (std::isnan(p.sigma(0)) != std::isnan(p.sigma(1)))
          return fail(line_no, "point " + id + ": give both sx and sy, or `-` for both");
        if (p.ground_sigma.array().isNaN().any() && !p.ground_sigma.array().isNaN().all())
          return fail(line_no, "point " + id + ": give all of sX sY sZ, or `-` for all");
        ids.push_back({tokens[0], line_no});
        out.uses.push_back(use);
        if (use == PointUse::control)
          out.problem.points.push_back(std::move(p));
        else if (use == PointUse::check)
          out.problem.check_points.push_back(std::move(p));
        else
          out.off_points.push_back(std::move(p));
      }
    }
  }

  const int last = std::max(line_no, 1);
  const std::string end = blocks ? "end of the image's block" : "end of file";
  if (!have_f)
    return fail(last, end + " without the principal distance: add a line `f VALUE` [mm]");
  if (out.line_prior != 0 && out.line_prior_sigma == 0)
    return fail(out.line_prior, "`prior` needs `prior_sigma` (the std devs of the prior)");
  if (out.line_prior_sigma != 0 && out.line_prior == 0)
    return fail(out.line_prior_sigma, "`prior_sigma` without `prior`");
  for (int k = 0; k < 6; ++k)
    if (std::isnan(prior(k)) != std::isnan(prior_sigma(k)))
      return fail(out.line_prior, std::string("the prior on ") + eop_names[std::size_t(k)] +
                                      " needs both a value and a std dev (or `-` for both)");
  out.problem.prior = prior;
  out.problem.prior_sigma = prior_sigma;
  if (out.line_fix != 0 && !out.approximation)
    return fail(out.line_fix, "`fix` holds parameters at the approximation: add an `approx` line");
  if (out.pixels) {
    // Rows in (column, row) px and σ in px: into photo coordinates [mm].
    const PixelGrid& g = *out.pixels;
    for (auto* list : {&out.problem.points, &out.problem.check_points, &out.off_points})
      for (auto& p : *list) {
        p.image = g.photo(p.image);
        p.sigma *= g.pixel_size;
        p.rho = -p.rho;  // rows grow downwards: y = −row
      }
    out.problem.image_sigma *= g.pixel_size;
  }
  if (out.problem.points.empty())
    return fail(last, out.problem.check_points.empty() && out.off_points.empty()
                          ? end + " without any point rows (id x y X Y Z)"
                          : end + " without any point rows used as control (`use control`)");
  if (out.problem.points.size() < 3)
    return fail(
        last, "only " + std::to_string(out.problem.points.size()) +
                  (out.problem.points.size() == 1 ? " point" : " points") +
                  (out.problem.check_points.empty() && out.off_points.empty()
                       ? ""
                       : " used as control (check and off points do not count)") +
                  ": at least 3 are needed (2n = " + std::to_string(2 * out.problem.points.size()) +
                  " observations < 6 unknowns, underdetermined)");
  return result;
}

}  // namespace detail

namespace detail {
/// parse_rows() over the segments, then the check for duplicate ids.
inline ReadResult parse_segments(const Segment* segments, std::size_t num_segments,
                                 const std::string& source) {
  std::vector<IdLine> ids;
  ReadResult result = parse_rows(segments, num_segments, source, ids);
  // A duplicate id is an error of the line it comes again on: it wins over any later error.
  const int before = result.ok() ? std::numeric_limits<int>::max() : result.error.line + 1;
  int first = 0;
  const detail::IdLine dup = detail::first_duplicate(ids, before, &first);
  if (dup.line != 0) {
    result.data = ObservationFile();
    result.error.kind = ReadError::Kind::parse;
    result.error.file = source;
    result.error.line = dup.line;
    result.error.message = "point id `" + std::string(dup.id) + "` is used twice: first on line " +
                           std::to_string(first) + ", again on line " + std::to_string(dup.line);
  }
  return result;
}
}  // namespace detail

/// Parses the text of an observation file of one image; `source` names it in messages.
inline ReadResult parse_observations(std::string_view text, const std::string& source) {
  const detail::Segment whole{text, 1};
  return detail::parse_segments(&whole, 1, source);
}

/// One image of a file of several images: its name, where its block starts and what was read
/// (or the error of its block).
struct ImageBlock {
  std::string name;  ///< from its `photo NAME` line; the file's name when the file has none
  int line = 0;      ///< the line of its `photo` line (0: a file without `photo` lines)
  ReadResult read;   ///< the image's data, or the first error of its block
};

/// The images of one observation file: `error` is set (and `images` empty) when the file as a
/// whole cannot be used (it cannot be read, an error in the shared lines or in a `photo` line);
/// otherwise each image has its own result, so that one bad block does not stop the others.
struct ImagesResult {
  std::vector<ImageBlock> images;
  ReadError error;
  bool ok() const { return error.kind == ReadError::Kind::none; }
};

/// Parses a file that may hold several images. A line `photo NAME` starts the block of an image
/// (its `approx`, priors, `fix` and point rows; point ids are unique within an image); the lines
/// before the first `photo` line are shared by all images (f, pp, distortion, image, sigma,
/// sigma_ground, columns, estimate), and a block may give any of them again for its image. A
/// file without `photo` lines is one image, named `source`.
inline ImagesResult parse_images(std::string_view text, const std::string& source) {
  ImagesResult out;
  struct Start {
    std::size_t line_begin = 0;  // offset of the photo line
    std::size_t begin = 0;       // offset of the block's first line (after the photo line)
    int line = 0;                // the photo line
    std::string name;
  };
  std::vector<Start> starts;
  std::size_t shared_end = text.size();
  int line_no = 0;
  for (std::size_t pos = 0; pos < text.size();) {
    ++line_no;
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    const std::size_t line_begin = pos;
    pos = end + 1;
    if (line_no == 1 && line.size() >= 3 && line.substr(0, 3) == "\xEF\xBB\xBF")
      line.remove_prefix(3);
    const std::size_t hash = line.find('#');
    std::string_view body = line.substr(0, hash);
    std::size_t i = 0;
    while (i < body.size() && (body[i] == ' ' || body[i] == '\t')) ++i;
    if (body.substr(i, 5) != "photo" ||
        (i + 5 < body.size() && body[i + 5] != ' ' && body[i + 5] != '\t' && body[i + 5] != '\r'))
      continue;
    auto fail = [&](const std::string& message) {
      out.images.clear();
      out.error = {ReadError::Kind::parse, source, line_no, message};
      return out;
    };
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.size() > kMaxLineLength)
      return fail("the line is longer than " + std::to_string(kMaxLineLength) + " bytes");
    const std::string bad = detail::check_line_bytes(line);
    if (!bad.empty()) return fail(bad);
    body = line.substr(0, line.find('#'));
    std::vector<std::string_view> tokens;
    for (std::size_t k = 0; k < body.size();) {
      while (k < body.size() && (body[k] == ' ' || body[k] == '\t')) ++k;
      const std::size_t b = k;
      while (k < body.size() && body[k] != ' ' && body[k] != '\t') ++k;
      if (k > b) tokens.push_back(body.substr(b, k - b));
    }
    if (tokens.size() != 2)
      return fail("`photo` takes 1 value (the image's name, without spaces), not " +
                  std::to_string(tokens.size() - 1));
    for (const auto& st : starts)
      if (st.name == tokens[1])
        return fail("photo `" + std::string(tokens[1]) + "` is given twice (first on line " +
                    std::to_string(st.line) + ")");
    if (starts.empty()) shared_end = line_begin;
    starts.push_back({line_begin, std::min(pos, text.size()), line_no, std::string(tokens[1])});
  }
  if (starts.empty()) {
    out.images.push_back({source, 0, parse_observations(text, source)});
    return out;
  }
  const detail::Segment shared{text.substr(0, shared_end), 1};
  out.images.reserve(starts.size());
  for (std::size_t b = 0; b < starts.size(); ++b) {
    const std::size_t stop = b + 1 < starts.size() ? starts[b + 1].line_begin : text.size();
    const std::size_t begin = std::min(starts[b].begin, stop);
    const detail::Segment parts[2] = {shared,
                                      {text.substr(begin, stop - begin), starts[b].line + 1}};
    ReadResult r = detail::parse_segments(parts, 2, source);
    if (!r.ok() && r.error.line < starts.front().line) {  // in the shared lines: the whole file
      out.error = r.error;
      out.images.clear();
      return out;
    }
    out.images.push_back({starts[b].name, starts[b].line, std::move(r)});
  }
  return out;
}

namespace detail {
/// Reads the whole stream into text; false on an I/O error.
inline bool read_stream(std::istream& in, std::string& text) {
  const std::istream::pos_type start = in.tellg();  // a file: its size, read without regrowth
  if (start != std::istream::pos_type(-1) && in.seekg(0, std::ios::end)) {
    const std::istream::pos_type end = in.tellg();
    if (end != std::istream::pos_type(-1) && end > start) text.reserve(std::size_t(end - start));
    in.seekg(start);
  }
  in.clear();
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0)
    text.append(buffer, std::size_t(in.gcount()));
  return !in.bad();
}

/// The text of the file at `path`, or the I/O error.
inline ReadError read_file(const std::string& path, std::string& text) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    return {ReadError::Kind::io, path, 0, "is a directory, not an observation file"};
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return {ReadError::Kind::io, path, 0,
            std::string("cannot open the file for reading: ") + std::strerror(errno)};
  if (!read_stream(in, text)) return {ReadError::Kind::io, path, 0, "cannot read the input"};
  return {};
}
}  // namespace detail

/// Reads a whole stream and parses it; `source` names it in messages.
inline ReadResult read_observations(std::istream& in, const std::string& source) {
  std::string text;
  if (!detail::read_stream(in, text)) {
    ReadResult r;
    r.error = {ReadError::Kind::io, source, 0, "cannot read the input"};
    return r;
  }
  return parse_observations(text, source);
}

/// Opens and parses the file at `path`.
inline ReadResult read_observation_file(const std::string& path) {
  ReadResult r;
  std::string text;
  r.error = detail::read_file(path, text);
  return r.ok() ? parse_observations(text, path) : r;
}

/// Reads a whole stream and parses it as a file of one or several images (parse_images()).
inline ImagesResult read_images(std::istream& in, const std::string& source) {
  std::string text;
  if (!detail::read_stream(in, text)) {
    ImagesResult r;
    r.error = {ReadError::Kind::io, source, 0, "cannot read the input"};
    return r;
  }
  return parse_images(text, source);
}

/// Opens and parses the file at `path` as a file of one or several images (parse_images()).
inline ImagesResult read_image_file(const std::string& path) {
  ImagesResult r;
  std::string text;
  r.error = detail::read_file(path, text);
  return r.ok() ? parse_images(text, path) : r;
}

}  // namespace resection
