#pragma once
/// \file io/point_row.hpp
/// The point rows of the observation file: a row's fields in the order `columns` gave (id x y
/// X Y Z by default; sx sy rxy sX sY sZ use optional, `-` for "not given"), each checked and
/// stored into a ControlPoint, which goes to the control, check or off points by its `use`.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <limits>
#include <new>
#include <string>
#include <string_view>

#include "keywords.hpp"
#include "lexer.hpp"
#include "read_state.hpp"

namespace resection::detail {

/// The message for a row whose number of fields is not that of the columns, with a guess at
/// what it is (a misspelt keyword, or a value missing).
inline std::string row_length_error(const ReadState& s, const Line& line) {
  const std::string first(line.tokens[0]);
  const std::size_t nvalues = line.tokens.size() - 1;
  std::string names;
  for (const auto& name : s.columns) names += (names.empty() ? "" : " ") + name;
  std::string msg = "a point row has " + std::to_string(s.columns.size()) + " fields (" + names +
                    "); `" + first + "` is followed by " + std::to_string(nvalues) +
                    (nvalues == 1 ? " value" : " values");
  const std::string best = closest_keyword(first);
  if (!best.empty()) return msg + ": a misspelt keyword? did you mean `" + best + "`?";
  if (line.tokens.size() < s.columns.size()) msg += " (a misspelt keyword, or a value missing?)";
  return msg;
}

/// At the first point row: the kind of every column (compared once, not per row), and the room
/// s.rows_hint asks for (a hint: when the memory is not there, the rows grow as they come).
inline void start_rows(ReadState& s, int line) {
  s.first_row_line = line;
  s.kinds.clear();
  for (const auto& c : s.columns)
    for (std::size_t j = 0; j < std::size(kColumnNames); ++j)
      if (c == kColumnNames[j]) s.kinds.push_back(Column(j));
  try {
    s.out.problem.points.reserve(s.rows_hint);
    s.out.uses.reserve(s.rows_hint);
    s.ids.reserve(s.rows_hint);
  } catch (const std::bad_alloc&) {
  }
}

/// The largest ground coordinate read [m]: a double resolves 1.2·10⁻⁴ m at 10¹² m (UTM and
/// geocentric coordinates stay below 10⁸ m).
inline constexpr double kMaxGroundCoordinate = 1e12;

/// Field `t` of column `kind` (named `c`), the k-th value of point p's row (the id not counted),
/// into p; the message of an error. A latitude or longitude in d:m:s (X and Y, parse_dms())
/// sets *dms and records its hemisphere letter (note_hemisphere()).
inline std::string read_field(ControlPoint<double>& p, Column kind, const std::string& c,
                              std::string_view t, std::size_t k, bool* dms, GroundCrs& crs) {
  const bool optional = kind > Column::Z;
  double value = std::numeric_limits<double>::quiet_NaN();
  std::string why;
  const std::string& id = p.id;
  if (!(optional && t == "-") && !parse_number(t, value, &why) &&
      (kind == Column::X || kind == Column::Y)) {
    // not a number: perhaps a latitude or longitude in d:m:s (tried only now: no cost to a
    // number)
    std::string dms_why;
    char letter = 0;
    if (parse_dms(t, value, &dms_why, &letter)) {
      *dms = true;
      why = note_hemisphere(crs, int(kind) - int(Column::X), letter, p.line, "point " + id);
      if (!why.empty()) return "point " + id + ": " + why;
    } else if (!dms_why.empty()) {
      why = dms_why;
    }
  }
  if (!why.empty())
    return "value " + std::to_string(k) + " of point " + id + ", `" + std::string(t) + "`, " + why +
           " (column " + c + ")";
  switch (kind) {
    case Column::x:
    case Column::y:  // x y: the photo coordinates, in Column's order
      p.image(int(kind) - int(Column::x)) = value;
      break;
    case Column::X:
    case Column::Y:
    case Column::Z:  // X Y Z: the ground coordinates, in Column's order
      // Beyond 10¹² m a double keeps less than 0.1 mm of a coordinate: read as it stands, the
      // digits of an offset of 10¹⁵ m would be lost without a word.
      if (std::abs(value) > kMaxGroundCoordinate)
        return "value " + std::to_string(k) + " of point " + id + ", `" + std::string(t) +
               "`, is beyond ±1e12 m, where a double keeps less than 0.1 mm of it: subtract "
               "an offset from the ground coordinates (column " +
               c + ")";
      p.ground(int(kind) - int(Column::X)) = value;
      break;
    case Column::sx:
    case Column::sy:
      if (!std::isnan(value) && !(value > 0))
        return "point " + id + ": " + c + " must be > 0, not " + std::string(t);
      if (kind == Column::sx)
        p.sigma << value, value;  // sy, when a column, overrides
      else
        p.sigma(1) = value;
      break;
    case Column::sX:
    case Column::sY:
    case Column::sZ:
      if (!std::isnan(value) && !(value >= 0))
        return "point " + id + ": " + c + " must be >= 0 [m] (0: fixed), not " + std::string(t);
      if (kind == Column::sX)
        p.ground_sigma << value, value, value;
      else
        p.ground_sigma(kind == Column::sY ? 1 : 2) = value;
      break;
    case Column::rxy:
      if (!std::isnan(value) && !(std::abs(value) < 1))
        return "point " + id + ": rxy must lie in (-1, 1), not " + std::string(t);
      p.rho = std::isnan(value) ? 0.0 : value;
      break;
    default:
      break;
  }
  return {};
}

/// The `use` field: control, check or off.
inline std::string read_use(const std::string& id, std::string_view t, PointUse& use) {
  if (t == "control")
    use = PointUse::control;
  else if (t == "check")
    use = PointUse::check;
  else if (t == "off")
    use = PointUse::off;
  else
    return "point " + id + ": `use` is `control`, `check` or `off`, not `" + std::string(t) + "`";
  return {};
}

/// Reads the point row `line` into the state; returns the message of an error, or an empty
/// string.
inline std::string read_point_row(ReadState& s, const Line& line) {
  if (s.shared)
    return image_only("a point row (`" + std::string(line.tokens[0]) + "` …)") +
           "; or is it a misspelt keyword?";
  if (line.tokens.size() != s.columns.size()) return row_length_error(s, line);
  if (s.first_row_line == 0) start_rows(s, line.number);
  // The id is the field of the `id` column, wherever `columns` put it.
  const std::size_t id_field =
      std::size_t(std::find(s.kinds.begin(), s.kinds.end(), Column::id) - s.kinds.begin());
  std::string_view id_token = line.tokens[id_field];
  if (id_token.size() >= 3 && id_token.front() == '"' && id_token.back() == '"') {
    id_token = id_token.substr(1, id_token.size() - 2);  // "k1": a point, whatever its name
  } else if (const std::string why = keyword_like_id(id_token); !why.empty()) {
    return "a point row with the id `" + std::string(id_token) + "`, but " + why +
           ": is it meant as a point? (a point may have any id written in double quotes, \"" +
           std::string(id_token) + "\")";
  }
  const std::string id(id_token);
  ControlPoint<double> p;
  p.id = id;
  p.line = line.number;
  PointUse use = PointUse::control;
  bool dms = false;
  for (std::size_t k = 0; k < line.tokens.size(); ++k) {
    const Column kind = s.kinds[k];
    std::string err;
    if (kind == Column::id) continue;
    const std::size_t value_number = k + (k < id_field ? 1 : 0);  // the fields after the id
    err = kind == Column::use
              ? read_use(id, line.tokens[k], use)
              : read_field(p, kind, s.columns[k], line.tokens[k], value_number, &dms, s.out.crs);
    if (!err.empty()) return err;
  }
  if (dms && s.out.crs.dms_line == 0)
    s.out.crs.dms_line = line.number, s.out.crs.dms_what = "point " + id;
  if (std::isnan(p.sigma(0)) != std::isnan(p.sigma(1)))
    return "point " + id + ": give both sx and sy, or `-` for both";
  if (p.ground_sigma.array().isNaN().any() && !p.ground_sigma.array().isNaN().all())
    return "point " + id + ": give all of sX sY sZ, or `-` for all";
  s.ids.push_back({std::string(id_token), line.number});
  s.out.uses.push_back(use);
  auto& list = use == PointUse::control ? s.out.problem.points
               : use == PointUse::check ? s.out.problem.check_points
                                        : s.out.off_points;
  list.push_back(std::move(p));
  return {};
}

}  // namespace resection::detail
