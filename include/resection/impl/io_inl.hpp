#pragma once
/// \file impl/io_inl.hpp
/// The definitions of the reader (io.hpp): each line, through the lexer, to the keyword table
/// or the point rows, then the checks of the whole image; the blocks of a file of several
/// images; texts and streams read line by line (line_source.hpp), never whole. Included by
/// io.hpp (header-only) or compiled once into the library (RESECTION_PRECOMPILED).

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

#include "../collinearity.hpp"
#include "../io.hpp"
#include "../io/blocks.hpp"
#include "../io/keywords.hpp"
#include "../io/lexer.hpp"
#include "../io/line_source.hpp"
#include "../io/plausibility.hpp"
#include "../io/point_row.hpp"
#include "../io/read_state.hpp"

namespace resection {
namespace detail {

/// One line of an image: a keyword (kKeywordTable) or a point row. The message of an error, or
/// an empty string.
inline std::string read_line(ReadState& s, const Line& line) {
  const std::string_view key = line.tokens[0];
  const int k = keyword_index(key);
  if (k >= 0) return handle_keyword(s, std::size_t(k), line);
  return read_point_row(s, line);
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
    for (std::size_t i = 0; i < problem.points.size(); ++i)
      if ((ground_sigma(problem, i).array() > 0).any()) {
        const auto& p = problem.points[i];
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

/// A plan (ObservationFile::planned): every control and check point's photo coordinates [mm]
/// become its projection at the planned pose `approx`, which must exist; a point behind the
/// camera, or with `image` off the photo, is an error naming it.
inline std::string project_plan(ReadState& s, int* line) {
  auto& out = s.out;
  *line = s.first_row_line;
  if (!out.approximation)
    return "a plan (`columns` without `x y`) needs the planned pose: add an `approx` line "
           "(X0 Y0 Z0 [m], omega phi kappa [degrees])";
  const Collinearity<double> cam(*out.approximation, out.problem.interior);
  for (auto* list : {&out.problem.points, &out.problem.check_points, &out.off_points})
    for (auto& p : *list) {
      *line = p.line;
      if (!(cam.image_frame(p.ground)(2) < 0))
        return "point " + p.id + " is behind the camera at the planned pose (`approx`)";
      p.image = cam(p.ground);
      if (!out.pixels) continue;
      const Eigen::Vector2d px = out.pixels->pixel(p.image);
      if (px(0) < 0 || px(0) > out.pixels->width || px(1) < 0 || px(1) > out.pixels->height)
        return "point " + p.id + " projects at (column " + format_number(px(0)) + ", row " +
               format_number(px(1)) + "), off the image of `image` at the planned pose";
    }
  return {};
}

/// With `camera`: the camera model becomes the interior orientation, on the grid of `image`
/// (which it needs), and its pixel convention that of the grid (the rows gain grid_offset());
/// the keywords of the photogrammetric camera may not be given beside it.
inline std::string apply_camera(ReadState& s, int* line) {
  auto& out = s.out;
  *line = keyword_line(s, "camera");
  if (!out.pixels)
    return "`camera` needs `image W H PIXEL_SIZE`: its rows are pixels (the pixel size [mm] "
           "only scales the mm of the report; the pose does not depend on it)";
  for (const char* k : {"f", "pp", "radial", "decentering", "affinity"})
    if (keyword_line(s, k) != 0) {
      *line = keyword_line(s, k);
      return std::string("`") + k +
             "` beside `camera`: the camera model gives the principal distance, the principal "
             "point and the distortion (in pixels); give one or the other";
    }
  out.problem.interior = out.camera->interior(*out.pixels);
  s.have_f = true;
  const double o = grid_offset(out.camera->info->convention);
  for (auto* list : {&out.problem.points, &out.problem.check_points, &out.off_points})
    for (auto& p : *list) {
      // A point the model cannot have imaged (beyond a fold of its distortion, or a fisheye's
      // 90°) would end the adjustment singular, far from the truth: named here instead; unless
      // the model is a self-calibration's start (the adjusted one is checked after the solve).
      if (!out.planned && s.estimate_names.empty() &&
          !undistort(out.problem.interior, out.camera->photo(*out.pixels, p.image)).allFinite()) {
        *line = p.line;
        return "point " + p.id + " at (" + format_number(p.image(0)) + ", " +
               format_number(p.image(1)) + ") px lies " + kBeyondCameraField;
      }
      p.image += Eigen::Vector2d(o, o);
    }
  return {};
}

/// What `crs`, `heights` and `refraction` cannot go with (on *line); empty when nothing.
inline std::string crs_conflict(ReadState& s, int* line) {
  const GroundCrs& crs = s.out.crs;
  *line = crs.heights_line;
  if (crs.heights_line != 0 && crs.line == 0)
    return "`heights` says how the heights of a `crs` are given: there is no `crs` line";
  *line = crs.dms_line;
  if (crs.dms_line != 0 && crs.line == 0)
    return crs.dms_what +
           ": a latitude or longitude in d:m:s needs a geographic `crs` (crs EPSG:4979, say)";
  *line = keyword_line(s, "fix");
  if (crs.line != 0 && *line != 0)
    return "`fix` with `crs`: the parameters it would hold are those of the local frame the "
           "adjustment runs in, not the CRS's; give a `prior` with small standard deviations "
           "instead";
  *line = s.out.refraction_line;
  if (*line != 0 && s.out.camera)
    return "`refraction` with `camera`: the correction is for the photogrammetric camera (`f`, "
           "mm); a camera model of computer vision is not supported";
  if (*line != 0 && s.out.planned) return "`refraction` in a plan: there is nothing to correct";
  *line = crs.line;
  if (crs.line != 0 && s.out.planned)
    return "a plan with `crs`: not supported yet (the plan's photo coordinates would be "
           "projected from the CRS's coordinates as if they were Cartesian); plan in a Cartesian "
           "frame, or simulate a file with photo coordinates";
  s.out.crs.approx_line = keyword_line(s, "approx");
  s.out.crs.prior_line = keyword_line(s, "prior");
  return {};
}

/// The checks of an image once its lines are read (`last`: its last line, `end`: how the
/// messages call its end); on an error, *line receives the line it concerns. Also converts
/// pixel rows into photo coordinates.
inline std::string finish_image(ReadState& s, int last, const std::string& end, int* line) {
  auto& out = s.out;
  const int line_prior = keyword_line(s, "prior"),
            line_prior_sigma = keyword_line(s, "prior_sigma");
  if (out.camera) {
    std::string odd = apply_camera(s, line);
    if (!odd.empty()) return odd;
  }
  *line = keyword_line(s, "estimate");
  std::string unknown = resolve_estimate(s);
  if (!unknown.empty()) return unknown;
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
  std::string crs = crs_conflict(s, line);
  if (!crs.empty()) return crs;
  // Pixels, principal point and rows against the image, before the rows become mm.
  std::string odd = out.pixels ? implausible(s, true, line) : std::string();
  if (!odd.empty()) return odd;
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
  odd = out.planned ? project_plan(s, line) : std::string();
  if (!odd.empty()) return odd;
  odd = implausible(s, false, line);  // the field of view, in mm
  if (!odd.empty()) return odd;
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
  // What the solver would refuse (every parameter fixed, a coordinate that overflowed in the
  // pixel conversion, ...): an error of the file, at the line it concerns, as --check says.
  const Validation v = validate(out.problem);
  if (v.ok) {
    out.problem.crs = out.crs.definition;  // the solver refuses it until it is converted
    return {};
  }
  const int given = v.keyword != nullptr ? keyword_line(s, v.keyword) : 0;
  *line = v.point < n ? out.problem.points[v.point].line : given > 0 ? given : last;
  return v.message;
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

/// An image being read: what its lines gave so far, and its first error (line and message),
/// after which the rest of its lines are skipped.
struct ImageDraft {
  ReadState state;
  int error_line = 0;
  std::string error;
};

/// The lexed `line` of the draft's image (skipped after its first error).
inline void parse_into(ImageDraft& d, const Line& line) {
  if (!d.error.empty()) return;
  std::string error = read_line(d.state, line);
  if (!error.empty()) {
    d.error_line = line.number;
    d.error = std::move(error);
  }
}

/// The draft's result, its last line being `last` (`end`: how the messages call its end): its
/// error, or that of the checks of the whole image (finish_image()); a duplicate id wins over
/// any error of a later line.
inline ReadResult finish_draft(ImageDraft& d, int last, const std::string& end,
                               const std::string& source) {
  ReadResult result;
  int line = d.error_line;
  std::string error = std::move(d.error);
  if (error.empty()) error = finish_image(d.state, std::max(last, 1), end, &line);
  int first = 0;
  const IdLine dup = first_duplicate(
      d.state.ids, error.empty() ? std::numeric_limits<int>::max() : line + 1, &first);
  if (dup.line != 0) {
    result.error = {ReadError::Kind::parse, source, dup.line,
                    "point id `" + dup.id + "` is used twice: first on line " +
                        std::to_string(first) + ", again on line " + std::to_string(dup.line)};
    return result;
  }
  result.data = std::move(d.state.out);
  if (!error.empty()) result.error = {ReadError::Kind::parse, source, line, std::move(error)};
  return result;
}

/// The reader of an observation file, fed one line at a time (TextLines, StreamLines): the
/// lines of one image, or, when `blocks` and from the first `photo` line on, the blocks of
/// several images. It keeps the images read, the one being read and the lines before the first
/// `photo` line up to the first point row (the shared lines of the blocks), never the file.
/// The first error before any `photo` line is the file's: reading stops there.
class FileReader {
 public:
  /// `bytes`: the size of the file when known (0: not), for the room of its rows.
  FileReader(std::string source, bool blocks, std::size_t bytes)
      : source_(std::move(source)), blocks_(blocks) {
    draft_.state.rows_hint = bytes / kBytesPerRowHint;  // not for blocks: they start afresh
  }

  /// Line `number` (`raw`, without its LF); false when the rest of the file cannot change the
  /// result.
  bool read(std::string_view raw, int number) {
    if (number == 1) raw = without_bom(raw);
    if (blocks_ && is_photo_line(raw.substr(0, raw.find('#')))) return photo(raw, number);
    std::string bad;
    if (!lex_line(raw, number, line_, bad)) {
      if (bad.empty()) return true;  // blank, or a comment
      // Not text (binary data, a control character): the rest of the file is not read, in
      // a block as before the first `photo` line.
      file_error_ = std::move(bad);
      file_error_line_ = number;
      return false;
    }
    parse_into(draft_, line_);
    if (in_blocks_) return true;
    if (!draft_.error.empty()) return false;
    // What the blocks would share: kept up to the first point row, which the shared lines may
    // not hold (replayed at the first `photo` line, that row is the file's error).
    if (blocks_ && keep_shared_ && !line_.tokens.empty())
      shared_lines_.push_back({number, std::string(raw)});
    keep_shared_ = keep_shared_ && draft_.state.first_row_line == 0;
    return true;
  }

  /// The result, the lines having ended as `end` says.
  ImagesResult finish(const LinesEnd& end) {
    ImagesResult out;
    if (end.failed) {
      out.error = {ReadError::Kind::io, source_, 0, "cannot read the input"};
    } else if (!file_error_.empty()) {
      out.error = {ReadError::Kind::parse, source_, file_error_line_, file_error_};
    } else if (!end.too_long.empty()) {  // reading stopped there: the rest is unknown
      out.error = {ReadError::Kind::parse, source_, end.last, end.too_long};
    } else if (!in_blocks_) {
      if (end.empty && draft_.error.empty()) {
        draft_.error_line = 1;
        draft_.error = "the file is empty: expected `f`, `approx` and point rows";
      }
      const bool stopped = !draft_.error.empty();  // at a line: the file's error (see above)
      ImageBlock only{source_, 0, finish_draft(draft_, end.last, "end of file", source_)};
      if (stopped && blocks_)
        out.error = std::move(only.read.error);
      else
        out.images.push_back(std::move(only));
    } else {
      finish_block(end.last);
      out.images = std::move(images_);
    }
    return out;
  }

 private:
  /// A `photo` line: the end of the block before it (at the first, the shared lines read
  /// again as such), the start of its own.
  bool photo(std::string_view raw, int number) {
    std::string name;
    file_error_ = read_photo_line(raw, number, names_, &name);
    file_error_line_ = number;
    if (file_error_.empty() && !in_blocks_) start_blocks();
    if (!file_error_.empty()) return false;
    if (in_blocks_) finish_block(number - 1);
    in_blocks_ = true;
    draft_ = ImageDraft();
    draft_.state = shared_;
    draft_.state.shared = false;
    draft_.state.block_line = number + 1;
    photo_name_ = std::move(name);
    photo_line_ = number;
    return true;
  }

  /// The shared lines read again as such: their state (each block starts from it), or the
  /// file's error.
  void start_blocks() {
    ImageDraft shared;
    shared.state.shared = true;
    for (const auto& [number, text] : shared_lines_) {
      std::string bad;  // they were lexed once already
      if (lex_line(text, number, line_, bad)) parse_into(shared, line_);
    }
    shared_lines_.clear();
    if (!shared.error.empty()) {
      file_error_line_ = shared.error_line;
      file_error_ = std::move(shared.error);
    }
    shared_ = std::move(shared.state);
  }

  void finish_block(int last) {
    images_.push_back({std::move(photo_name_), photo_line_,
                       finish_draft(draft_, last, "end of the image's block", source_)});
  }

  std::string source_;
  bool blocks_;
  bool in_blocks_ = false;   ///< a `photo` line was read
  bool keep_shared_ = true;  ///< no point row yet: the lines still go to shared_lines_
  std::vector<std::pair<int, std::string>> shared_lines_;  ///< number, text (lines with tokens)
  ReadState shared_;                                       ///< the state after the shared lines
  ImageDraft draft_;  ///< the image being read (the only one of a file without blocks)
  std::string photo_name_;
  int photo_line_ = 0;
  PhotoNames names_;
  std::vector<ImageBlock> images_;
  std::string file_error_;  ///< an error of the whole file (a `photo` line, the shared lines)
  int file_error_line_ = 0;
  Line line_;  ///< scratch space of the lexer
};

/// The images of `lines` (TextLines, StreamLines) read as a file named `source`. Never
/// throws: running out of memory is an I/O error naming the line.
template <class Lines>
ImagesResult read_lines(Lines& lines, const std::string& source, bool blocks) {
  try {
    FileReader reader(source, blocks, lines.size_hint());
    std::string_view raw;
    while (lines.next(raw))
      if (!reader.read(raw, lines.number())) break;
    return reader.finish(lines.end());
  } catch (const std::exception&) {  // std::bad_alloc, std::length_error
    ImagesResult out;
    out.error = {ReadError::Kind::io, source, lines.number(),
                 "out of memory while reading the file"};
    return out;
  }
}

/// The one image of a file read without `photo` blocks.
inline ReadResult only_image(ImagesResult&& r) {
  if (!r.ok() || r.images.empty()) {
    ReadResult out;
    out.error = std::move(r.error);
    return out;
  }
  return std::move(r.images.front().read);
}

/// The images of the file at `path` (read as a stream: never whole), or the I/O error.
inline ImagesResult read_path(const std::string& path, bool blocks) {
  ImagesResult r;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    r.error = {ReadError::Kind::io, path, 0, "is a directory, not an observation file"};
    return r;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    r.error = {ReadError::Kind::io, path, 0,
               std::string("cannot open the file for reading: ") + std::strerror(errno)};
    return r;
  }
  StreamLines lines(in);
  return read_lines(lines, path, blocks);
}

}  // namespace detail

RESECTION_INLINE ReadResult parse_observations(std::string_view text, const std::string& source) {
  detail::TextLines lines(text);
  return detail::only_image(detail::read_lines(lines, source, false));
}

RESECTION_INLINE ImagesResult parse_images(std::string_view text, const std::string& source) {
  detail::TextLines lines(text);
  return detail::read_lines(lines, source, true);
}

RESECTION_INLINE ReadResult read_observations(std::istream& in, const std::string& source) {
  detail::StreamLines lines(in);
  return detail::only_image(detail::read_lines(lines, source, false));
}

RESECTION_INLINE ReadResult read_observation_file(const std::string& path) {
  return detail::only_image(detail::read_path(path, false));
}

RESECTION_INLINE ImagesResult read_images(std::istream& in, const std::string& source) {
  detail::StreamLines lines(in);
  return detail::read_lines(lines, source, true);
}

RESECTION_INLINE ImagesResult read_image_file(const std::string& path) {
  return detail::read_path(path, true);
}

}  // namespace resection
