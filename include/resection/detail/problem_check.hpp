#pragma once
/// \file detail/problem_check.hpp
/// What is checked before any adjustment, in one pass over the points (scan_points()): the
/// centroid g of the ground points (the adjustment's origin), their spread, the extent of the
/// photo points, that every coordinate and weight is usable, and which model the problem needs
/// (ModelKind, decided here and carried in the result). Then the degeneracies that stop a
/// resection before it starts: too few points, collinear ground points, coincident photo points.

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

#include "../observations.hpp"
#include "../solve.hpp"
#include "format.hpp"

namespace resection::detail {

/// What one pass over the points finds before the adjustment.
template <typename Scalar>
struct PointScan {
  Vector3<Scalar> centroid = Vector3<Scalar>::Zero();  ///< g [m]
  Scalar spread = Scalar(0);  ///< E2(S)/tr(S)², see Options::collinearity_tolerance
  Matrix3<Scalar> scatter = Matrix3<Scalar>::Zero();  ///< S = Σ(X − g)(X − g)ᵀ [m²]
  Scalar image_extent = Scalar(0);                    ///< max |(x, y)_i − (x, y)_0| [mm]
  bool finite = true;                  ///< every coordinate finite, every weight factor > 0
  ModelKind model = ModelKind::plain;  ///< the model the problem needs (model_kind())
  int weighted_ground = 0;             ///< ground coordinates with σ > 0 (pseudo-observations)
  bool all_own_sigma = true;           ///< every point has its own σx σy (sx sy columns)
};

/// Centroid g of the ground points, their spread E2(S)/tr(S)² where S = Σ(X − g)(X − g)ᵀ and
/// E2 is the sum of the principal 2×2 minors of S (with λ1 ≥ λ2 ≥ λ3 the eigenvalues of S,
/// λ2/(9·λ1) ≤ E2/tr² ≤ 3·λ2/λ1: about the squared width/length of the cloud, 0 when collinear),
/// the extent of the photo points, whether everything is finite, and the model. One pass, the
/// sums taken relative to the first point (so that UTM-sized coordinates lose no digits).
template <typename Scalar>
PointScan<Scalar> scan_points(const Problem<Scalar>& problem) {
  using std::isfinite;
  using std::sqrt;
  PointScan<Scalar> out;
  const PointArrays<Scalar> pts = points_of(problem);
  const Vector3<Scalar> origin = pts.ground[0];
  const Vector2<Scalar> image0 = pts.image[0];
  bool weights_positive = true;
  bool plain_points = true;
  auto visit = [&](std::size_t i) {
    // isfinite and > 0 (NaN fails the first test, ∞ the second)
    const Scalar w = pts.weight(i);
    weights_positive = weights_positive && w > Scalar(0) && w <= std::numeric_limits<Scalar>::max();
    using std::isnan;
    out.all_own_sigma = out.all_own_sigma && !(isnan(pts.sigma(i, 0)) && isnan(pts.sigma(i, 1)));
    const bool plain = plain_point(problem, pts, i);
    plain_points = plain_points && plain;
    if (!plain && !ground_fixed(problem, pts, i))
      out.weighted_ground += int((ground_sigma(problem, pts, i).array() > Scalar(0)).count());
  };
  // Σd and Σd·dᵀ (d = X − origin) and the largest |(x, y) − image0|² (a NaN kept: the
  // problem is then validated point by point, which names the point).
  Vector3<Scalar> sum_d = Vector3<Scalar>::Zero();
  Matrix3<Scalar> sum_dd = Matrix3<Scalar>::Zero();
  Scalar extent2(0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vector3<Scalar> d = pts.ground[i] - origin;
    const Vector2<Scalar> e = pts.image[i] - image0;
    for (int j = 0; j < 3; ++j) {
      sum_d(j) += d(j);
      for (int i = 0; i < 3; ++i) sum_dd(i, j) += d(i) * d(j);
    }
    const Scalar e2 = e(0) * e(0) + e(1) * e(1);
    using std::isnan;
    extent2 = extent2 < e2 || isnan(e2) ? e2 : extent2;
    visit(i);
  }
  out.model = plain_points && plain_settings(problem) ? ModelKind::plain : ModelKind::general;
  // S = Σd·dᵀ − n·m·mᵀ with m = Σd/n the centroid relative to the origin
  const Scalar nn = Scalar(pts.size());
  Vector3<Scalar> m;
  for (int i = 0; i < 3; ++i) m(i) = sum_d(i) / nn;
  out.centroid = origin + m;
  Matrix3<Scalar> S;
  Scalar sum_S(0);  // finite when the sums did not overflow
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      S(i, j) = sum_dd(i, j) - (nn * m(i)) * m(j);
      sum_S += S(i, j);
    }
  const Scalar tr = S(0, 0) + S(1, 1) + S(2, 2);
  const Scalar e2 = S(0, 0) * S(1, 1) - S(0, 1) * S(0, 1) + S(0, 0) * S(2, 2) - S(0, 2) * S(0, 2) +
                    S(1, 1) * S(2, 2) - S(1, 2) * S(1, 2);
  out.spread = tr > Scalar(0) ? e2 / (tr * tr) : Scalar(0);
  out.scatter = S;
  out.image_extent = sqrt(extent2);
  out.finite = weights_positive && isfinite(extent2) && isfinite(sum_S) &&
               isfinite(out.centroid(0)) && isfinite(out.centroid(1)) &&
               isfinite(out.centroid(2)) && isfinite(image0(0)) && isfinite(image0(1));
  return out;
}

/// The fields that follow from the problem alone: counts, redundancy, unit weights (the
/// weighted ground coordinates, one parameter and one pseudo-observation each, from the scan),
/// the model.
template <typename Scalar>
void describe_problem(const Problem<Scalar>& problem, const PointScan<Scalar>& scan,
                      Solution<Scalar>& out) {
  out.model = scan.model;
  // Relative: some photo coordinates have unit weights (neither `sigma` nor their own σ).
  out.relative_precision = !problem.sigma_given && !scan.all_own_sigma;
  out.num_points = static_cast<int>(num_points(problem));
  out.num_observations = 2 * out.num_points + num_priors(problem) + scan.weighted_ground;
  out.num_parameters = num_unknowns(problem) + scan.weighted_ground;
  out.precision.redundancy = out.num_observations - out.num_parameters;
}

/// describe_problem() for a Report: also the interior orientation and the redundancy of all
/// parameters.
template <typename Scalar>
void describe_problem(const Problem<Scalar>& problem, const PointScan<Scalar>& scan,
                      Report<Scalar>& report) {
  describe_problem(problem, scan, static_cast<Solution<Scalar>&>(report));
  report.parameters.redundancy = report.precision.redundancy;
  report.interior = problem.interior;
}

/// The outcome of check_problem(): ok (status converged), or the status and what is wrong.
struct ProblemCheck {
  Status status = Status::converged;
  Validation validation;  ///< the message and the point when not ok
  bool ok() const { return status == Status::converged; }
};

/// A failed ProblemCheck of `status` with `message`.
inline ProblemCheck failed_check(Status status, std::string message) {
  ProblemCheck c;
  c.status = status;
  c.validation.ok = false;
  c.validation.message = std::move(message);
  return c;
}

/// The checks of the coordinates and weights once the scan has been made (the general model's
/// points are validated one by one; so are anybody's when the sums are not finite).
template <typename Scalar>
ProblemCheck check_points(const Problem<Scalar>& problem, const PointScan<Scalar>& scan) {
  ProblemCheck c;
  if (scan.model == ModelKind::general || !scan.finite) {
    Validation v = validate(problem);  // names the point
    if (!v.ok) {
      c.status = Status::invalid_input;
      c.validation = std::move(v);
      return c;
    }
  }
  if (!scan.finite)
    return failed_check(Status::numerical_failure,
                        "the coordinates are too large: their sums overflow");
  return c;
}

/// The checks before any adjustment; fills *scan. Makes no heap allocation when it passes.
template <typename Scalar>
ProblemCheck check_problem(const Problem<Scalar>& problem, const Options<Scalar>& options,
                           PointScan<Scalar>* scan) {
  ProblemCheck c;
  const std::string shape = arrays_shape_error(problem);
  if (!shape.empty()) return failed_check(Status::invalid_input, shape);
  Validation settings = validate_settings(problem);
  if (!settings.ok) {
    c.status = settings.too_few_points ? Status::too_few_points : Status::invalid_input;
    c.validation = std::move(settings);
    return c;
  }
  *scan = scan_points(problem);
  c = check_points(problem, *scan);
  if (!c.ok()) return c;
  if (!(scan->spread > options.collinearity_tolerance))
    return failed_check(
        Status::collinear_points,
        "the ground points are collinear (or coincide): the rotation about their line is not "
        "determined; add a control point off the line");
  if (!(scan->image_extent > options.coincidence_tolerance * problem.interior.f))
    return failed_check(Status::coincident_image_points,
                        "all photo points are at one place (within " +
                            format_number(double(scan->image_extent)) +
                            " mm): they determine no orientation; check the photo coordinates");
  return c;
}

/// check_problem() for a Report: returns false, with the report's status and message set, when
/// the problem cannot be solved; otherwise fills *scan.
template <typename Scalar>
bool precheck(const Problem<Scalar>& problem, const Options<Scalar>& options,
              Report<Scalar>& report, PointScan<Scalar>* scan) {
  ProblemCheck c = check_problem(problem, options, scan);
  describe_problem(problem, *scan, report);
  if (c.ok()) return true;
  report.status = c.status;
  report.message = std::move(c.validation.message);
  report.point =
      c.validation.point == static_cast<std::size_t>(-1) ? -1 : std::ptrdiff_t(c.validation.point);
  return false;
}

}  // namespace resection::detail
