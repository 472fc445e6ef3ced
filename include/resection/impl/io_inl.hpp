#pragma once
/// \file impl/io_inl.hpp
/// The definitions of the reader (io.hpp): an image's lines, through the lexer, to the keyword
/// table or the point rows, then the checks of the whole image; the images of a file of several;
/// reading from streams and files. Included by io.hpp (header-only) or compiled once into the
/// library (RESECTION_PRECOMPILED).

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <istream>
#include <limits>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "../io.hpp"
#include "../io/blocks.hpp"
#include "../io/keywords.hpp"
#include "../io/lexer.hpp"
#include "../io/point_row.hpp"
#include "../io/read_state.hpp"

namespace resection {
namespace detail {

/// One line of an image: a keyword (kKeywordTable) or a point row. The message of an error, or
/// an empty string.
inline std::string read_line(ReadState& s, const Line& line, const Lexer& lexer) {
  const std::string_view key = line.tokens[0];
  const int k = keyword_index(key);
  if (k >= 0) return handle_keyword(s, std::size_t(k), line);
  if (s.shared && key == "photo") return "internal: a `photo` line inside the shared lines";
  // The room for the rows is reserved at the first one: count the lines left only then.
  return read_point_row(s, line, s.first_row_line == 0 ? lexer.remaining_newlines() : 0);
}

/// The message when the photo coordinates' weights are mixed without a `sigma`: some points
/// with their own σ and some without (those would get σ = 1, mm or px), or unit photo weights
/// beside absolute ones (weighted ground points, priors); else empty. *line: the line concerned.
inline std::string mixed_weights(const Problem<double>& problem, int line_prior, int* line) {
  // Without `sigma`, a point without its own σ would get σ = 1 (mm or px) beside the given σ of
  // the others: a weighting nobody chose.
  if (problem.sigma_given) return {};
  const ControlPoint<double>* with = nullptr;
  const ControlPoint<double>* without = nullptr;
  for (const auto& p : problem.points) {  // the first of each kind
    const ControlPoint<double>*& first = std::isnan(p.sigma(0)) ? without : with;
    if (first == nullptr) first = &p;
  }
  if (with != nullptr && without != nullptr) {
    *line = without->line;
    return "point " + without->id + " has no σ of its own (sx `-`) and the file gives no " +
           "`sigma` for it, while point " + with->id + " (line " + std::to_string(with->line) +
           ") has one: give sx sy for every point, or a `sigma` line";
  }
  // Unit photo weights beside absolute ones (weighted ground points, priors): the answer
  // would depend on the σ = 1 (mm or px) that the missing `sigma` implies.
  if (without != nullptr) {
    std::string what;
    for (const auto& p : problem.points)
      if ((ground_sigma(problem, p).array() > 0).any()) {
        what = "weighted ground points (`sigma_ground` or sX sY sZ; point " + p.id + " first)";
        *line = p.line;
        break;
      }
    if (what.empty() && problem.prior.array().isFinite().any()) {
      what = "a `prior`";
      *line = line_prior;
    }
    if (!what.empty())
      return "the file gives " + what + " with their own σ, but no `sigma` for " +
             "the photo coordinates: their unit weights (σ = 1) would weigh against it; give " +
             "`sigma`";
  }
  return {};
}

/// The checks of an image once its lines are read (`last`: its last line, `end`: how the
/// messages call its end); on an error, *line receives the line it concerns. Also converts
/// pixel rows into photo coordinates.
inline std::string finish_image(ReadState& s, int last, const std::string& end, int* line) {
  auto& out = s.out;
  const int line_prior = keyword_line(s, "prior"),
            line_prior_sigma = keyword_line(s, "prior_sigma");
  *line = last;
  if (!s.have_f) return end + " without the principal distance: add a line `f VALUE` [mm]";
  *line = line_prior;
  if (line_prior != 0 && line_prior_sigma == 0)
    return "`prior` needs `prior_sigma` (the std devs of the prior)";
  *line = line_prior_sigma;
  if (line_prior_sigma != 0 && line_prior == 0) return "`prior_sigma` without `prior`";
  *line = line_prior;
  for (int k = 0; k < 6; ++k)
    if (std::isnan(s.prior(k)) != std::isnan(s.prior_sigma(k)))
      return std::string("the prior on ") + eop_names[std::size_t(k)] +
             " needs both a value and a std dev (or `-` for both)";
  out.problem.prior = s.prior;
  out.problem.prior_sigma = s.prior_sigma;
  *line = keyword_line(s, "fix");
  if (*line != 0 && !out.approximation)
    return "`fix` holds parameters at the approximation: add an `approx` line";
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
  std::string weights = mixed_weights(out.problem, line_prior, line);
  if (!weights.empty()) return weights;
  *line = last;
  const auto n = out.problem.points.size();
  const bool only_control = out.problem.check_points.empty() && out.off_points.empty();
  if (n == 0)
    return only_control ? end + " without any point rows (id x y X Y Z)"
                        : end + " without any point rows used as control (`use control`)";
  if (n < 3)
    return "only " + std::to_string(n) + (n == 1 ? " point" : " points") +
           (only_control ? "" : " used as control (check and off points do not count)") +
           ": at least 3 are needed (2n = " + std::to_string(2 * n) +
           " observations < 6 unknowns, underdetermined)";
  return {};
}

/// One image, from one segment (a file of one image) or two (the shared lines of a file of
/// several images, then the image's block: there the block may give again what the shared lines
/// gave, and `approx`, `prior`, `prior_sigma`, `fix` and point rows belong to the block only).
/// The ids of the point rows go to `ids`, for the check for duplicates (parse_segments()).
inline ReadResult read_image(const Segment* segments, std::size_t num_segments,
                             const std::string& source, std::vector<IdLine>& ids) {
  ReadResult result;
  ReadState s;
  s.ids = &ids;
  auto fail = [&](int line, std::string message) {
    result.data = std::move(s.out);
    result.error = {ReadError::Kind::parse, source, line, std::move(message)};
    return result;
  };
  const bool blocks = num_segments > 1;
  if (!blocks && without_bom(segments[0].text).empty())
    return fail(1, "the file is empty: expected `f`, `approx` and point rows");
  int last = 0;
  for (std::size_t seg = 0; seg < num_segments; ++seg) {
    const std::string_view text = seg == 0 ? without_bom(segments[0].text) : segments[seg].text;
    Lexer lexer(text, segments[seg].first_line);
    s.block_line = blocks && seg > 0 ? segments[seg].first_line : 0;
    s.shared = blocks && seg == 0;
    Line line;
    std::string error;
    while (lexer.next(line, error)) {
      error = read_line(s, line, lexer);
      if (!error.empty()) return fail(line.number, std::move(error));
    }
    if (!error.empty()) return fail(line.number, std::move(error));
    last = lexer.line_number();
  }
  int line = 0;
  std::string error = finish_image(s, std::max(last, 1),
                                   blocks ? "end of the image's block" : "end of file", &line);
  if (!error.empty()) return fail(line, std::move(error));
  result.data = std::move(s.out);
  return result;
}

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

/// read_image() over the segments, then the check for duplicate ids.
inline ReadResult parse_segments(const Segment* segments, std::size_t num_segments,
                                 const std::string& source) {
  std::vector<IdLine> ids;
  ReadResult result = read_image(segments, num_segments, source, ids);
  // A duplicate id is an error of the line it comes again on: it wins over any later error.
  const int before = result.ok() ? std::numeric_limits<int>::max() : result.error.line + 1;
  int first = 0;
  const IdLine dup = first_duplicate(ids, before, &first);
  if (dup.line != 0) {
    result.data = ObservationFile();
    result.error = {ReadError::Kind::parse, source, dup.line,
                    "point id `" + std::string(dup.id) + "` is used twice: first on line " +
                        std::to_string(first) + ", again on line " + std::to_string(dup.line)};
  }
  return result;
}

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

/// parse(text, source) of the whole stream, or the I/O error (Result: ReadResult or
/// ImagesResult).
template <class Result, class Parse>
Result parse_stream(std::istream& in, const std::string& source, Parse parse) {
  std::string text;
  if (read_stream(in, text)) return parse(text, source);
  Result r;
  r.error = {ReadError::Kind::io, source, 0, "cannot read the input"};
  return r;
}

/// parse(text, path) of the file at `path`, or the I/O error.
template <class Result, class Parse>
Result parse_file(const std::string& path, Parse parse) {
  Result r;
  std::string text;
  r.error = read_file(path, text);
  return r.ok() ? parse(text, path) : r;
}

}  // namespace detail

RESECTION_INLINE ReadResult parse_observations(std::string_view text, const std::string& source) {
  const detail::Segment whole{text, 1};
  return detail::parse_segments(&whole, 1, source);
}

RESECTION_INLINE ImagesResult parse_images(std::string_view text, const std::string& source) {
  ImagesResult out;
  int error_line = 0;
  std::string error;
  const std::vector<detail::BlockStart> starts = detail::find_blocks(text, &error_line, &error);
  if (!error.empty()) {
    out.error = {ReadError::Kind::parse, source, error_line, error};
    return out;
  }
  if (starts.empty()) {
    out.images.push_back({source, 0, parse_observations(text, source)});
    return out;
  }
  const detail::Segment shared{text.substr(0, starts.front().line_begin), 1};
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

RESECTION_INLINE ReadResult read_observations(std::istream& in, const std::string& source) {
  return detail::parse_stream<ReadResult>(in, source, parse_observations);
}

RESECTION_INLINE ReadResult read_observation_file(const std::string& path) {
  return detail::parse_file<ReadResult>(path, parse_observations);
}

RESECTION_INLINE ImagesResult read_images(std::istream& in, const std::string& source) {
  return detail::parse_stream<ImagesResult>(in, source, parse_images);
}

RESECTION_INLINE ImagesResult read_image_file(const std::string& path) {
  return detail::parse_file<ImagesResult>(path, parse_images);
}

}  // namespace resection
