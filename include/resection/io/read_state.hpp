#pragma once
/// \file io/read_state.hpp
/// What the observation-file reader knows while it reads one image: what it has read so far,
/// and where (the lines of the keywords, for the messages). The keyword handlers (keywords.hpp)
/// and the point rows (point_row.hpp) fill it.

#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "../observation_file.hpp"

namespace resection::detail {

/// The columns of kColumnNames, in its order (the ones after Z are optional).
enum class Column { id, x, y, X, Y, Z, sx, sy, rxy, sX, sY, sZ, use };

/// An id of a point row and its line.
struct IdLine {
  std::string id;
  int line = 0;
};

/// The bytes of file per point row assumed by ReadState::rows_hint: a row of six short numbers
/// takes about 40, so that a file of rows is reserved for at once and a file of blank lines
/// reserves (virtual memory) about 5 bytes per byte, not per line.
inline constexpr std::size_t kBytesPerRowHint = 32;

/// The checks `allow` can switch off, in the order of their names (kAllowNames, keywords.hpp).
enum class Allow { upward_view, wide_angle, narrow_angle, any_pixel_size, outside_image };
inline constexpr std::size_t kAllowCount = 5;

/// The number of keywords of the format (the entries of kKeywordTable, keywords.hpp).
inline constexpr std::size_t kKeywordCount = 19;

/// The state of the reader of one image (one segment, or the shared lines and one block).
struct ReadState {
  ObservationFile out;      ///< what was read
  std::vector<IdLine> ids;  ///< the ids of the point rows, for the duplicate check
  /// The line each keyword was given on (0: not yet), in the order of kKeywordTable.
  std::array<int, kKeywordCount> keyword_line{};
  int first_row_line = 0;  ///< the first point row (0: none yet)
  /// Room to reserve for the rows at the first one (0: none): a hint from the size of the
  /// file, never more than one row per kBytesPerRowHint bytes of it.
  std::size_t rows_hint = 0;
  int block_line = 0;   ///< the first line of the image's block (0: the shared lines, or none)
  bool shared = false;  ///< reading the shared lines of a file of several images
  bool have_f = false;
  /// `estimate`: the names given, resolved once the camera is known (finish_image()).
  std::vector<std::string> estimate_names;
  std::array<bool, kAllowCount> allowed{};  ///< `allow`: the checks switched off (kAllowNames)
  std::vector<std::string> columns = {"id", "x", "y", "X", "Y", "Z"};  ///< the fields of a row
  std::vector<Column> kinds;  ///< the columns as indices into kColumnNames (from the first row)
  /// `prior` and `prior_sigma`: X0 Y0 Z0 [m], ω φ κ [rad]; NaN: none.
  Eigen::Matrix<double, 6, 1> prior =
      Eigen::Matrix<double, 6, 1>::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Matrix<double, 6, 1> prior_sigma = prior;
};

/// Records the hemisphere letter `letter` (N S E W; 0: none) of ground coordinate `axis` (0 or
/// 1) on `line`; the message when the same coordinate has had the other kind before.
inline std::string note_hemisphere(GroundCrs& crs, int axis, char letter, int line,
                                   const std::string& what) {
  if (letter == 0 || axis < 0 || axis > 1) return {};
  const char kind = letter == 'N' || letter == 'S' ? 'N' : 'E';
  const auto k = std::size_t(axis);
  if (crs.hemisphere[k] == 0) {
    crs.hemisphere[k] = kind, crs.hemisphere_line[k] = line, crs.hemisphere_what[k] = what;
    return {};
  }
  if (crs.hemisphere[k] == kind) return {};
  return std::string("the ") + (axis == 0 ? "first" : "second") +
         " ground coordinate is a latitude (N, S) on one line and a longitude (E, W) on another "
         "(line " +
         std::to_string(crs.hemisphere_line[k]) + "): are some rows' columns swapped?";
}

/// Whether the image's `allow` switched check `a` off.
inline bool allows(const ReadState& s, Allow a) {
  return s.allowed[std::size_t(a)];
}

/// "… belongs to an image: put it after the image's `photo` line …": the message for what the
/// shared lines of a file of several images may not hold.
inline std::string image_only(const std::string& what) {
  return what +
         " belongs to an image: put it after the image's `photo` line (the lines "
         "before the first `photo` line hold what the images share)";
}

}  // namespace resection::detail
