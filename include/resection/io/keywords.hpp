#pragma once
/// \file io/keywords.hpp
/// The keywords of the observation file, in one table: each keyword's name, how many values it
/// takes, whether it belongs to an image (not to the shared lines of a file of several images),
/// how its values are read, and the handler that stores them. The table drives the parsing of a
/// keyword line (handle_keyword()) and the "did you mean" suggestion for a misspelt one
/// (closest_keyword()).

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

#include "lexer.hpp"
#include "read_state.hpp"

namespace resection::detail {

/// A keyword line as its handler sees it: the tokens (the keyword first), the values read as
/// numbers (when the keyword takes numbers; `-` is NaN where allowed) and the line the keyword
/// was given on before (0: never; in an image block, perhaps in the shared lines).
struct KeywordLine {
  const std::vector<std::string_view>& tokens;
  double v[6] = {0, 0, 0, 0, 0, 0};
  std::size_t nvalues = 0;
  int previous = 0;
  int line = 0;  ///< the keyword's line
  std::string value(std::size_t k) const { return std::string(tokens[k + 1]); }
  /// The values as one text, single spaces between them (a PROJ string of several words).
  std::string rest() const {
    std::string text;
    for (std::size_t t = 1; t < tokens.size(); ++t) text += (t > 1 ? " " : "") + value(t - 1);
    return text;
  }
};

/// How the values of a keyword are read.
enum class KeywordValues {
  names,            ///< as words (parameter or column names), as many as given
  numbers,          ///< as numbers
  numbers_or_dash,  ///< as numbers, `-` for "not given"
};

/// One keyword of the format.
struct KeywordSpec {
  const char* name;
  /// The accepted numbers of values: bit k set when k values are; kOneOrMore, kAnyCount.
  unsigned counts;
  /// What the keyword takes, for the message "`name` takes …, not N" (kOneOrMore: "`name` takes
  /// …", kAnyCount: unused).
  const char* takes;
  bool image_only;  ///< in a file of several images, only in an image's block
  KeywordValues values;
  /// Stores the values into the state; returns the message of an error, or an empty string.
  std::string (*handle)(ReadState&, const KeywordLine&);
};

inline constexpr unsigned kOneOrMore = 0xFFFFFFFEu;  ///< every count but 0
inline constexpr unsigned kAnyCount = 0xFFFFFFFFu;   ///< no check of the count

/// The counts k (bits).
constexpr unsigned counts(std::initializer_list<unsigned> ks) {
  unsigned bits = 0;
  for (const unsigned k : ks) bits |= 1u << k;
  return bits;
}

// ---- The handlers: what each keyword stores (the values have been counted and read).

inline std::string handle_f(ReadState& s, const KeywordLine& k) {
  if (!(k.v[0] > 0)) return "the principal distance f must be > 0 [mm], not " + k.value(0);
  s.out.problem.interior.f = k.v[0];
  s.have_f = true;
  return {};
}

inline std::string handle_pp(ReadState& s, const KeywordLine& k) {
  s.out.problem.interior.x0 = k.v[0];
  s.out.problem.interior.y0 = k.v[1];
  return {};
}

inline std::string handle_sigma(ReadState& s, const KeywordLine& k) {
  const double sx = k.v[0], sy = k.nvalues == 1 ? k.v[0] : k.v[1];
  if (!(sx > 0) || !(sy > 0)) return "a standard deviation must be > 0 [mm]";
  s.out.problem.image_sigma << sx, sy;
  s.out.problem.sigma_given = true;
  return {};
}

inline std::string handle_approx(ReadState& s, const KeywordLine& k) {
  s.out.approximation =
      ExteriorOrientation<double>::from_degrees(k.v[0], k.v[1], k.v[2], k.v[3], k.v[4], k.v[5]);
  return {};
}

inline std::string handle_radial(ReadState& s, const KeywordLine& k) {
  auto& io = s.out.problem.interior;
  io.K1 = k.v[0], io.K2 = k.nvalues > 1 ? k.v[1] : 0.0, io.K3 = k.nvalues > 2 ? k.v[2] : 0.0;
  return {};
}

inline std::string handle_decentering(ReadState& s, const KeywordLine& k) {
  s.out.problem.interior.P1 = k.v[0], s.out.problem.interior.P2 = k.v[1];
  return {};
}

inline std::string handle_affinity(ReadState& s, const KeywordLine& k) {
  s.out.problem.interior.B1 = k.v[0], s.out.problem.interior.B2 = k.v[1];
  return {};
}

inline std::string handle_image(ReadState& s, const KeywordLine& k) {
  if (!(k.v[0] > 0) || !(k.v[1] > 0) || !(k.v[2] > 0))
    return "the image size [px] and the pixel size [mm] must be > 0";
  s.out.pixels = PixelGrid{k.v[0], k.v[1], k.v[2]};
  return {};
}

/// `camera MODEL P1 P2 …`: a camera model of computer vision (camera_models.hpp) and its
/// parameters in its order, pixels of its convention.
inline std::string handle_camera(ReadState& s, const KeywordLine& k) {
  std::vector<double> params;
  for (std::size_t t = 2; t < k.tokens.size(); ++t) {
    double v = 0;
    std::string why;
    if (!parse_number(k.tokens[t], v, &why))
      return "`camera`: the parameter `" + std::string(k.tokens[t]) + "` " + why;
    params.push_back(v);
  }
  CameraModel cam;
  const std::string error = make_camera_model(k.tokens[1], params, cam);
  if (!error.empty()) return "`camera`: " + error;
  s.out.camera = cam;
  return {};
}

inline std::string handle_sigma_ground(ReadState& s, const KeywordLine& k) {
  const double sX = k.v[0], sY = k.nvalues == 1 ? sX : k.v[1], sZ = k.nvalues == 1 ? sX : k.v[2];
  if (sX < 0 || sY < 0 || sZ < 0)
    return "a standard deviation of the ground coordinates must be >= 0 [m]";
  s.out.problem.ground_sigma << sX, sY, sZ;
  return {};
}

/// `prior` and `prior_sigma`: X0 Y0 Z0 [m] and ω φ κ [degrees, stored in rad]; `-` for none.
inline std::string store_prior(Eigen::Matrix<double, 6, 1>& dst, const KeywordLine& k,
                               bool is_sigma) {
  for (int j = 0; j < 6; ++j) {
    if (is_sigma && !std::isnan(k.v[j]) && !(k.v[j] > 0))
      return std::string("the prior's standard deviation of ") + eop_names[std::size_t(j)] +
             " must be > 0 (to hold a parameter, use `fix`)";
    dst(j) = j < 3 ? k.v[j] : deg_to_rad(k.v[j]);
  }
  return {};
}

inline std::string handle_prior(ReadState& s, const KeywordLine& k) {
  return store_prior(s.prior, k, false);
}

inline std::string handle_prior_sigma(ReadState& s, const KeywordLine& k) {
  return store_prior(s.prior_sigma, k, true);
}

/// `fix`, `estimate` and `allow`: each name sets its flag in `flags` (names: the names of the
/// parameters or checks; noun: "parameter" or "check", for the message of an unknown one).
template <std::size_t N>
std::string set_named_flags(std::array<bool, N>& flags, const std::array<const char*, N>& names,
                            const char* keyword, const char* noun, const KeywordLine& k) {
  for (std::size_t t = 1; t < k.tokens.size(); ++t) {
    const auto found =
        std::find_if(names.begin(), names.end(), [&](const char* n) { return k.tokens[t] == n; });
    const std::string name(k.tokens[t]);
    if (found == names.end()) {
      std::string known;
      for (const char* n : names) known += (known.empty() ? "" : " ") + std::string(n);
      return std::string("`") + keyword + "`: unknown " + noun + " `" + name +
             "` (known: " + known + ")";
    }
    bool& flag = flags[std::size_t(found - names.begin())];
    if (flag) return std::string("`") + keyword + "`: `" + name + "` is named twice";
    flag = true;
  }
  return {};
}

inline std::string handle_fix(ReadState& s, const KeywordLine& k) {
  return set_named_flags(s.out.problem.fixed, eop_names, "fix", "parameter", k);
}

/// `estimate NAMES`: kept as names until the image's camera is known (resolve_estimate()).
inline std::string handle_estimate(ReadState& s, const KeywordLine& k) {
  // An image block's `estimate` replaces the list of the shared lines.
  if (k.previous != 0 && k.previous < s.block_line) s.estimate_names.clear();
  for (std::size_t t = 1; t < k.tokens.size(); ++t) {
    const std::string name(k.tokens[t]);
    if (std::find(s.estimate_names.begin(), s.estimate_names.end(), name) != s.estimate_names.end())
      return "`estimate`: `" + name + "` is named twice";
    s.estimate_names.push_back(name);
  }
  return {};
}

/// The interior parameters `estimate` names, in problem.estimate: the photogrammetric camera's
/// f x0 y0 K1 K2 K3 P1 P2 B1 B2, or a camera model's own (CameraModel::estimate()).
inline std::string resolve_estimate(ReadState& s) {
  auto& out = s.out;
  out.problem.estimate = {};
  if (out.camera) return out.camera->estimate(s.estimate_names, out.problem.estimate);
  for (const std::string& name : s.estimate_names) {
    const auto* end = iop_names.begin() + kNumPhotogrammetricIop;
    const auto* found =
        std::find_if(iop_names.begin(), end, [&](const char* n) { return name == n; });
    if (found == end) {
      std::string known;
      for (const auto* n = iop_names.begin(); n != end; ++n)
        known += (known.empty() ? "" : " ") + std::string(*n);
      return "`estimate`: unknown parameter `" + name + "` (known: " + known +
             "; a camera model's own with `camera`)";
    }
    out.problem.estimate[std::size_t(found - iop_names.begin())] = true;
  }
  return {};
}

/// The plausibility checks that `allow` switches off: upward_view (Options::allow_upward_view,
/// after the adjustment), and the reader's (io/plausibility.hpp): wide_angle (a half field of
/// view over 75°), narrow_angle (under 0.5°), any_pixel_size (outside 0.5–100 µm), outside_image
/// (the principal point or a point outside the image of `image`).
inline constexpr std::array<const char*, kAllowCount> kAllowNames = {
    "upward_view", "wide_angle", "narrow_angle", "any_pixel_size",
    "outside_image"};  // in Allow's order

inline std::string handle_allow(ReadState& s, const KeywordLine& k) {
  s.allowed = {};
  std::string err = set_named_flags(s.allowed, kAllowNames, "allow", "check", k);
  s.out.allow_upward_view = allows(s, Allow::upward_view);
  return err;
}

inline std::string handle_columns(ReadState& s, const KeywordLine& k) {
  if (s.first_row_line != 0)
    return "`columns` must come before the point rows (the first is on line " +
           std::to_string(s.first_row_line) + ")";
  auto& columns = s.columns;
  columns.clear();
  for (std::size_t t = 1; t < k.tokens.size(); ++t) {
    const std::string c(k.tokens[t]);
    if (std::find(std::begin(kColumnNames), std::end(kColumnNames), c) == std::end(kColumnNames))
      return "`columns`: unknown column `" + c + "` (known: id x y X Y Z sx sy rxy sX sY sZ use)";
    if (std::find(columns.begin(), columns.end(), c) != columns.end())
      return "`columns`: `" + c + "` is named twice";
    columns.push_back(c);
  }
  auto has = [&](const char* c) {
    return std::find(columns.begin(), columns.end(), c) != columns.end();
  };
  for (const char* required : {"id", "X", "Y", "Z"})
    if (!has(required))
      return std::string("`columns` must name `") + required + "` (required: id x y X Y Z)";
  if (has("x") != has("y")) return "`columns`: give both `x` and `y`, or neither (a plan)";
  // Without photo coordinates the file plans an image (ObservationFile::planned).
  s.out.planned = !has("x");
  if (s.out.planned && (has("sx") || has("rxy")))
    return "`columns`: a plan (no `x y`) has no measured photo coordinates, so no `sx sy rxy`";
  if (has("sy") && !has("sx")) return "`columns`: `sy` needs `sx`";
  if (has("rxy") && !has("sx")) return "`columns`: `rxy` needs `sx`";
  if ((has("sY") || has("sZ")) && !has("sX")) return "`columns`: `sY` and `sZ` need `sX`";
  return {};
}

/// `crs DEFINITION`: the coordinate reference system of the ground coordinates, the rest of
/// the line as PROJ takes it (an EPSG code, a PROJ string of several words, a WKT).
inline std::string handle_crs(ReadState& s, const KeywordLine& k) {
  s.out.crs.definition = k.rest();
  s.out.crs.line = k.line;
  return {};
}

/// `heights ellipsoidal` or `heights VERTICAL_CRS`: how the heights of a CRS without a height
/// axis are given.
inline std::string handle_heights(ReadState& s, const KeywordLine& k) {
  s.out.crs.heights = k.rest();
  s.out.crs.heights_line = k.line;
  return {};
}

/// `refraction standard`: correct the photo coordinates for atmospheric refraction
/// (refraction.hpp).
inline std::string handle_refraction(ReadState& s, const KeywordLine& k) {
  if (k.tokens[1] != "standard")
    return "`refraction` takes `standard` (the standard atmosphere), not `" + k.value(0) + "`";
  s.out.refraction_line = k.line;
  return {};
}

/// The keywords, in the order the documentation gives them (which is also the order in which
/// closest_keyword() prefers one of two equally close).
inline constexpr KeywordSpec kKeywordTable[] = {
    {"f", counts({1}), "1 value (the principal distance [mm])", false, KeywordValues::numbers,
     handle_f},
    {"pp", counts({2}), "2 values (x0 y0 [mm])", false, KeywordValues::numbers, handle_pp},
    {"sigma", counts({1, 2}), "1 value (σx = σy) or 2 (σx σy) [mm, or px with `image`]", false,
     KeywordValues::numbers, handle_sigma},
    {"approx", counts({6}), "6 values (X0 Y0 Z0 [m], omega phi kappa [degrees])", true,
     KeywordValues::numbers, handle_approx},
    {"radial", counts({1, 2, 3}), "1 to 3 values (K1 [K2 [K3]], mm^-2 mm^-4 mm^-6)", false,
     KeywordValues::numbers, handle_radial},
    {"decentering", counts({2}), "2 values (P1 P2 [mm^-1])", false, KeywordValues::numbers,
     handle_decentering},
    {"affinity", counts({2}), "2 values (B1 B2 [unitless])", false, KeywordValues::numbers,
     handle_affinity},
    {"image", counts({3}), "3 values (WIDTH HEIGHT [px] PIXEL_SIZE [mm])", false,
     KeywordValues::numbers, handle_image},
    {"camera", kOneOrMore,
     "a camera model and its parameters (`camera OPENCV fx fy cx cy k1 k2 p1 p2`)", false,
     KeywordValues::names, handle_camera},
    {"sigma_ground", counts({1, 3}), "1 value (σX = σY = σZ) or 3 (σX σY σZ) [m; 0: fixed]", false,
     KeywordValues::numbers, handle_sigma_ground},
    {"prior", counts({6}), "6 values (X0 Y0 Z0 [m], omega phi kappa [degrees]; - for none)", true,
     KeywordValues::numbers_or_dash, handle_prior},
    {"prior_sigma", counts({6}),
     "6 values (sX0 sY0 sZ0 [m], somega sphi skappa [degrees]; - for none)", true,
     KeywordValues::numbers_or_dash, handle_prior_sigma},
    {"fix", kOneOrMore, "the names of parameters: X0 Y0 Z0 omega phi kappa", true,
     KeywordValues::names, handle_fix},
    {"estimate", kOneOrMore,
     "the names of parameters: f x0 y0 K1 K2 K3 P1 P2 B1 B2 (with `camera`: the model's own)",
     false, KeywordValues::names, handle_estimate},
    {"allow", kOneOrMore,
     "the names of checks to switch off: upward_view, wide_angle, any_pixel_size, "
     "outside_image",
     false, KeywordValues::names, handle_allow},
    {"columns", kAnyCount, "", false, KeywordValues::names, handle_columns},
    {"crs", kOneOrMore,
     "the coordinate reference system of the ground coordinates (`crs EPSG:31983`, a PROJ "
     "string)",
     false, KeywordValues::names, handle_crs},
    {"heights", kOneOrMore, "`ellipsoidal`, or a vertical CRS (`heights EPSG:5773`)", false,
     KeywordValues::names, handle_heights},
    {"refraction", counts({1}), "1 value (`standard`)", false, KeywordValues::names,
     handle_refraction},
};
static_assert(std::size(kKeywordTable) == kKeywordCount, "kKeywordCount is the table's size");

/// The index of keyword `name` in kKeywordTable, or −1.
inline int keyword_index(std::string_view name) {
  // every keyword begins with a lower-case letter: a point row's id (every line of a large
  // file) is rejected at its first character
  if (name.empty() || name[0] < 'a' || name[0] > 'z') return -1;
  for (std::size_t k = 0; k < std::size(kKeywordTable); ++k)
    if (name == kKeywordTable[k].name) return int(k);
  return -1;
}

/// The line keyword `name` was given on in this image (0: not given).
inline int keyword_line(const ReadState& s, std::string_view name) {
  return s.keyword_line[std::size_t(keyword_index(name))];
}

/// The Levenshtein (edit) distance between a and b.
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

/// The keyword a misspelt token most likely is, or an empty string: the nearest by edit
/// distance, at most max(1, length/3) edits away, for a token that starts like a word (not `2`
/// → `f`).
inline std::string closest_keyword(std::string_view token) {
  if (token.empty() || std::isalpha(static_cast<unsigned char>(token[0])) == 0) return {};
  std::string best;
  std::size_t best_d = 3;
  for (const KeywordSpec& k : kKeywordTable) {
    const std::size_t d = edit_distance(token, k.name);
    if (d < best_d && d <= std::max<std::size_t>(1, token.size() / 3)) best = k.name, best_d = d;
  }
  return best;
}

/// A camera-parameter name of other calibration formats (OpenCV, COLMAP, calibration reports)
/// and what this format says instead.
struct ForeignName {
  const char* name;
  const char* instead;
  bool prefix = false;  ///< also any id that begins with the name (distortion_coefficients)
};

inline constexpr const char* kByDistortion =
    "`radial K1 K2 K3` and `decentering P1 P2` (photogrammetric convention, mm)";
inline constexpr const char* kByRadial =
    "`radial K1 K2 K3` (photogrammetric convention, mm^-2 mm^-4 mm^-6)";
inline constexpr const char* kByF = "`f` [mm] (and `image W H PIXEL_SIZE` for pixels)";
inline constexpr const char* kByCamera =
    "`f` and `pp` [mm], or `camera MODEL PARAMETERS` (a camera model of computer vision, px)";
inline constexpr const char* kByApprox = "`approx X0 Y0 Z0 omega phi kappa`";

/// The names a point id is not allowed to be by accident (compared without case), with the
/// keyword of this format that gives the same thing. Letter-digit ids common in surveys (P1,
/// P2, B1, S1, …) are not in the list: only the k1–k6 of the radial distortion are.
inline constexpr ForeignName kForeignNames[] = {
    {"distortion", kByDistortion, true},
    {"dist_coeffs", kByDistortion},
    {"distcoeffs", kByDistortion},
    {"dist", kByDistortion},
    {"kc", kByDistortion},
    {"k1", kByRadial},
    {"k2", kByRadial},
    {"k3", kByRadial},
    {"k4", kByRadial},
    {"k5", kByRadial},
    {"k6", kByRadial},
    {"fx", kByF},
    {"fy", kByF},
    {"focal", "`f` [mm]"},
    {"focal_length", "`f` [mm]"},
    {"cx", "`pp x0 y0` [mm]"},
    {"cy", "`pp x0 y0` [mm]"},
    {"principal_point", "`pp x0 y0` [mm]"},
    {"camera_matrix", kByCamera},
    {"cameramatrix", kByCamera},
    {"intrinsics", kByCamera},
    {"pixel_size", "`image W H PIXEL_SIZE`"},
    {"skew", "`affinity B1 B2`"},
    {"omega", kByApprox},
    {"phi", kByApprox},
    {"kappa", kByApprox},
};

/// Why the point id `id` looks like a keyword rather than a point, or an empty string: it is a
/// keyword or a name of kForeignNames (without case for names of 3 or more characters, as
/// written for the short ones: `k1` and `cx`, not the survey names `K1` and `CX`; a `:` or `=`
/// after it ignored), begins with `distortion`, or, being a word of 5 or more letters without a
/// digit, is one edit away from a keyword (a misspelt keyword with as many values as a row).
inline std::string keyword_like_id(std::string_view id) {
  if (id.size() < 2 || std::isalpha(static_cast<unsigned char>(id[0])) == 0) return {};
  std::string_view as_written = id;
  while (as_written.size() > 1 && (as_written.back() == ':' || as_written.back() == '='))
    as_written.remove_suffix(1);
  std::string lower(as_written);
  bool digits = false;
  for (char& c : lower) {
    digits = digits || std::isdigit(static_cast<unsigned char>(c)) != 0;
    c = char(std::tolower(static_cast<unsigned char>(c)));
  }
  auto same = [&](std::string_view name) {
    return name.size() >= 3 ? lower == name : as_written == name;
  };
  const std::size_t near = as_written.size() >= 5 && !digits ? 1 : 0;
  for (const KeywordSpec& k : kKeywordTable)
    if (same(k.name) || (near > 0 && edit_distance(lower, k.name) <= near))
      return "it looks like the keyword `" + std::string(k.name) + "`";
  for (const ForeignName& n : kForeignNames)
    if (same(n.name) || (n.prefix && lower.rfind(n.name, 0) == 0)) {
      // a camera model's own parameter (k1, fx, cx, ...): a value of `camera`, not a line
      const bool model = n.instead != kByCamera && n.instead != kByApprox;
      return "`" + std::string(n.name) +
             "` names a camera parameter in other calibration formats; this format gives it "
             "by " +
             n.instead +
             (model ? ", or, with a camera model of computer vision, as a value of `camera "
                      "MODEL PARAMETERS` (adjusted by `estimate`)"
                    : "");
    }
  return {};
}

/// Reads the keyword line `line` of keyword kKeywordTable[index] into the state: where it may
/// appear, whether it was given before, its number of values, the values, then its handler.
/// Returns the message of an error, or an empty string.
inline std::string handle_keyword(ReadState& s, std::size_t index, const Line& line) {
  const KeywordSpec& spec = kKeywordTable[index];
  const std::string name = spec.name;
  if (spec.image_only && s.shared) return image_only("`" + name + "`");
  // Given once; in an image block, what the shared lines gave may be given again (override).
  int& where = s.keyword_line[index];
  KeywordLine k{line.tokens};
  k.previous = where;
  k.line = line.number;
  if (where != 0 && !(s.block_line > 0 && where < s.block_line))
    return "the keyword `" + name + "` is given twice (first on line " + std::to_string(where) +
           ")";
  where = line.number;
  k.nvalues = line.tokens.size() - 1;
  const bool count_ok =
      spec.counts == kAnyCount ||
      (spec.counts == kOneOrMore ? k.nvalues >= 1
                                 : k.nvalues < 32 && (spec.counts >> k.nvalues) & 1u);
  if (!count_ok)
    return "`" + name + "` takes " + spec.takes +
           (spec.counts == kOneOrMore ? std::string() : ", not " + std::to_string(k.nvalues));
  if (spec.values != KeywordValues::names)
    for (std::size_t j = 0; j < k.nvalues && j < 6; ++j) {
      std::string why;
      if (spec.values == KeywordValues::numbers_or_dash && line.tokens[j + 1] == "-") {
        k.v[j] = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      if (parse_number(line.tokens[j + 1], k.v[j], &why)) continue;
      // the latitude and longitude of a geographic `crs` may be d:m:s (parse_dms())
      const bool position = (name == "approx" || name == "prior") && j < 2;
      std::string dms_why;
      char letter = 0;
      if (position && parse_dms(line.tokens[j + 1], k.v[j], &dms_why, &letter)) {
        if (s.out.crs.dms_line == 0)
          s.out.crs.dms_line = line.number, s.out.crs.dms_what = "`" + name + "`";
        why = note_hemisphere(s.out.crs, int(j), letter, line.number, "`" + name + "`");
        if (!why.empty()) return "`" + name + "`: " + why;
        continue;
      }
      return "value " + std::to_string(j + 1) + " of `" + name + "`, `" + k.value(j) + "`, " +
             (dms_why.empty() ? why : dms_why);
    }
  return spec.handle(s, k);
}

}  // namespace resection::detail
