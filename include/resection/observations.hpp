#pragma once
/// \file observations.hpp
/// The problem a resection solves: the camera's interior orientation, the weights of the photo
/// coordinates, and one vector of control-point records (never parallel vectors).

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "collinearity.hpp"
#include "orientation.hpp"

namespace resection {

/// One control point: its observed photo coordinates and its fixed, error-free ground
/// coordinates (the seed's model: (x, y) observed, (X, Y, Z) fixed).
template <typename Scalar = double>
struct ControlPoint {
  std::string id;                                    ///< the point's name, unique in a problem
  Vector2<Scalar> image = Vector2<Scalar>::Zero();   ///< observed x, y [mm], image frame
  Vector3<Scalar> ground = Vector3<Scalar>::Zero();  ///< X, Y, Z [m], ground frame
  int line = 0;  ///< line of the observation file it came from; 0 when not read from a file
  /// Factor on the point's weight matrix, P_i = weight·σ0²·Σ⁻¹ (> 0; 1: the a-priori weight;
  /// robust estimation lowers it).
  Scalar weight = Scalar(1);
};

/// A space-resection problem.
template <typename Scalar = double>
struct Problem {
  InteriorOrientation<Scalar> interior;      ///< f, x0, y0 [mm]
  std::vector<ControlPoint<Scalar>> points;  ///< in input order
  /// A-priori standard deviations (σx, σy) [mm] of every photo coordinate; the weight matrix of
  /// a point is P = σ0²·diag(σx², σy²)⁻¹ with σ0 = 1.
  Vector2<Scalar> image_sigma = Vector2<Scalar>::Ones();
  /// False when no σ was given: unit weights (σx = σy = 1 mm), and the precision is relative
  /// (only σ̂0²·N⁻¹ is meaningful).
  bool sigma_given = false;
};

/// The result of validate(): ok, or the first problem found and the point it concerns.
struct Validation {
  bool ok = true;
  std::string message;                               ///< empty when ok
  std::size_t point = static_cast<std::size_t>(-1);  ///< index of the offending point, if any
};

/// "point ID (line L)" or "point ID": how messages name a point.
template <typename Scalar>
std::string describe_point(const ControlPoint<Scalar>& p) {
  std::string s = "point " + p.id;
  if (p.line > 0) s += " (line " + std::to_string(p.line) + ")";
  return s;
}

namespace detail {
/// The checks of validate() that do not look at the points: f, the principal point, σ and
/// the number of points.
template <typename Scalar>
Validation validate_settings(const Problem<Scalar>& problem) {
  using std::isfinite;
  Validation v;
  auto fail = [&v](std::string message) {
    v.ok = false;
    v.message = std::move(message);
    return v;
  };
  const auto& io = problem.interior;
  if (!isfinite(io.f) || !(io.f > Scalar(0)))
    return fail("the principal distance f must be a finite number > 0 [mm]");
  if (!isfinite(io.x0) || !isfinite(io.y0))
    return fail("the principal point x0, y0 must be finite [mm]");
  if (!problem.image_sigma.allFinite() || !(problem.image_sigma.minCoeff() > Scalar(0)))
    return fail("the standard deviations of the photo coordinates must be finite and > 0 [mm]");
  if (problem.points.size() < 3)
    return fail(
        "at least 3 control points are needed (2n = " + std::to_string(2 * problem.points.size()) +
        " observations < 6 unknowns): the problem is underdetermined");
  return v;
}
}  // namespace detail

/// Checks what the solver needs: f > 0 and finite, a finite principal point, σ > 0 and finite,
/// at least 3 points (2n ≥ 6 = u), finite coordinates and a weight factor > 0 for every point.
/// O(n); does not look for duplicate ids (the file reader does).
template <typename Scalar>
Validation validate(const Problem<Scalar>& problem) {
  Validation v = detail::validate_settings(problem);
  if (!v.ok) return v;
  for (std::size_t i = 0; i < problem.points.size(); ++i) {
    const auto& p = problem.points[i];
    if (!p.image.allFinite() || !p.ground.allFinite() || !std::isfinite(p.weight) ||
        !(p.weight > Scalar(0))) {
      v.ok = false;
      v.message = describe_point(p) + (p.image.allFinite() && p.ground.allFinite()
                                           ? " has a weight factor that is not finite and > 0"
                                           : " has a coordinate that is not a finite number");
      v.point = i;
      return v;
    }
  }
  return v;
}

}  // namespace resection
