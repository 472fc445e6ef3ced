#pragma once
/// \file detail/diagnosis.hpp
/// Why an adjustment stopped, in the vocabulary of the report: the Status and the sentence of
/// Report::message from the adjuster's summary (gauss_newton.hpp), naming the point where
/// there is one; and the gimbal lock of the ω-φ-κ angles at φ = ±90°.

#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

#include "../gauss_newton.hpp"
#include "../observations.hpp"
#include "../solve.hpp"
#include "../statistics.hpp"
#include "format.hpp"
#include "weak_geometry.hpp"

namespace resection::detail {

/// The status of a converged adjustment: point_behind_camera (*point set), ill_conditioned or
/// converged.
template <typename Scalar, class Model, class Summary>
Status converged_status(const Options<Scalar>& options, const Model& model, const Summary& gn,
                        std::ptrdiff_t* point) {
  *point = model.first_behind();  // from the last vtpv() pass
  if (*point >= 0) return Status::point_behind_camera;
  if (gn.rcond < options.ill_conditioned_rcond) return Status::ill_conditioned;
  return Status::converged;
}

/// What makes the normal matrix of `report`'s adjustment (nearly) singular: the causes that
/// weak_geometry_cause() finds at its estimate, or, when none applies, `otherwise`.
template <typename Scalar>
std::string geometry_cause(const Problem<Scalar>& problem, const Report<Scalar>& report,
                           const char* otherwise) {
  std::string cause =
      weak_geometry_cause(problem, report.estimate, report.interior, report.precision.redundancy);
  return cause.empty() ? std::string(otherwise) : cause;
}

/// The status and message of a converged adjustment.
template <typename Scalar, class Model, class Summary>
void conclude_converged(const Problem<Scalar>& problem, const Options<Scalar>& options,
                        const Model& model, const Summary& gn, Report<Scalar>& report) {
  std::ptrdiff_t behind = -1;
  report.status = converged_status(options, model, gn, &behind);
  if (report.status == Status::point_behind_camera) {
    report.point = behind;
    report.message = describe_point(points_of(problem), std::size_t(behind)) +
                     " is behind the camera at the solution (Qz ≥ 0): check the "
                     "approximation, the sign of f and the point's identification";
  } else if (report.status == Status::ill_conditioned) {
    report.message =
        "converged, but the normal matrix is ill-conditioned (condition number " +
        format_number(1.0 / double(gn.rcond), "%.3g") + "): " +
        geometry_cause(problem, report,
                       "the control points determine the pose only weakly, though none of the "
                       "usual causes applies (points nearly on a line, the danger cylinder of "
                       "three points, a flat field seen square-on, a narrow bundle): check the "
                       "points' identification, or add control points");
  } else {
    report.message = "converged after " + count_of(gn.iterations, "iteration");
  }
}

/// "; the last correction was … m and … rad", or nothing without a history.
template <typename Scalar>
std::string last_correction(const Report<Scalar>& report) {
  if (report.history.empty()) return std::string();
  const auto& dx = report.history.back().correction;
  return "; the last correction was " +
         format_number(double(dx.template head<3>().cwiseAbs().maxCoeff())) + " m and " +
         format_number(double(dx.template tail<3>().cwiseAbs().maxCoeff())) + " rad";
}

/// The status and message of a numerical failure: the point whose projection is not finite.
template <typename Scalar, class Model, class Summary>
void conclude_non_finite(const Problem<Scalar>& problem, const Model& model, const Summary& gn,
                         Report<Scalar>& report) {
  report.status = Status::numerical_failure;
  const auto b = gn.failed_block >= 0 ? gn.failed_block : model.first_non_finite(gn.x);
  if (b >= 0 && std::size_t(b) < num_points(problem)) {
    report.point = b;
    report.message = describe_point(points_of(problem), std::size_t(b)) +
                     " gives a non-finite photo coordinate after " +
                     count_of(gn.iterations, "iteration") +
                     ": it lies in the plane of the projection centre parallel "
                     "to the image (Qz = 0), or the values overflow";
  } else {
    report.message =
        "a non-finite value appeared after " + count_of(gn.iterations, "iteration") + " (overflow)";
  }
}

/// The status and message of an adjustment from its Gauss–Newton summary.
template <typename Scalar, class Model, class Summary>
void conclude(const Problem<Scalar>& problem, const Options<Scalar>& options, const Model& model,
              const Summary& gn, Report<Scalar>& report) {
  report.point = -1;
  report.iterations = gn.iterations;
  switch (gn.status) {
    case GaussNewtonStatus::converged:
      conclude_converged(problem, options, model, gn, report);
      break;
    case GaussNewtonStatus::max_iterations:
      report.status = Status::max_iterations;
      report.message =
          "did not converge in " + count_of(gn.iterations, "iteration") + last_correction(report);
      if (const std::string cause = geometry_cause(problem, report, ""); !cause.empty())
        report.message += "; the geometry is weak: " + cause;
      break;
    case GaussNewtonStatus::diverged:
      report.status = Status::diverged;
      report.message =
          "vᵀPv grew in " +
          count_of(options.gauss_newton.divergence_increases, "consecutive iteration") + " (to " +
          format_number(double(gn.vtpv)) +
          "); the approximation is probably too far from the solution";
      break;
    case GaussNewtonStatus::singular:
      // vᵀPv grew tenfold on the way: the start was too far, whatever the geometry
      if (gn.history.size() > 1 &&
          gn.history.back().vtpv_after > Scalar(10) * gn.history.front().vtpv_before) {
        report.status = Status::diverged;
        report.message =
            "vᵀPv grew from " + format_number(double(gn.history.front().vtpv_before)) + " to " +
            format_number(double(gn.history.back().vtpv_after)) +
            " before the normal matrix became singular: the start (approx, and the interior "
            "orientation given) is probably too far from the solution";
        break;
      }
      report.status = Status::singular_normal_matrix;
      report.message =
          "the normal matrix is singular (reciprocal condition number " +
          format_number(double(gn.rcond)) + ", limit " +
          format_number(double(options.gauss_newton.min_rcond)) + "): " +
          geometry_cause(problem, report,
                         "the control points do not determine all six parameters, though none "
                         "of the usual causes applies (points nearly on a line, the danger "
                         "cylinder of three points, a flat field seen square-on, a narrow "
                         "bundle): check for duplicated or misidentified points");
      break;
    case GaussNewtonStatus::non_finite:
      conclude_non_finite(problem, model, gn, report);
      break;
  }
}

/// True when a usable adjustment fits so poorly that solve() tries the closed-form start too:
/// vᵀPv > Options::fallback_vtpv_factor·χ²(r; 0.999) (the quantile is computed only when vᵀPv
/// exceeds factor·r at all, as χ²(r; 0.999) > r).
template <typename Scalar>
bool poor_fit(const Options<Scalar>& options, const Solution<Scalar>& s) {
  const int r = s.precision.redundancy;
  return s.usable() && r > 0 && s.precision.vtpv > options.fallback_vtpv_factor * r &&
         s.precision.vtpv > options.fallback_vtpv_factor * stats::chi2_quantile(0.999, r);
}

/// A singular or ill-conditioned end of an adjustment with φ within gimbal_lock_tolerance of
/// ±90° becomes gimbal_lock (see Status), with a message saying why and what to do.
template <typename Scalar>
void mark_gimbal_lock(const Options<Scalar>& options, Report<Scalar>& report) {
  using std::abs;
  using std::cos;
  if (report.status != Status::singular_normal_matrix && report.status != Status::ill_conditioned)
    return;
  const Scalar phi = report.estimate.phi;
  if (!(abs(cos(phi)) <= options.gimbal_lock_tolerance)) return;
  report.status = Status::gimbal_lock;
  report.message =
      "phi = " + format_number(double(rad_to_deg(phi)), "%.6f") + "° is within " +
      format_number(double(rad_to_deg(abs(abs(phi) - pi<Scalar>() / 2))), "%.3g") +
      "° of ±90°, where omega and kappa turn about the same axis: the omega-phi-kappa angles "
      "are singular there (gimbal lock), so the normal matrix is " +
      (report.iterations == 0 ? std::string("singular at the approximation")
                              : std::string("(nearly) singular")) +
      ". The image's attitude itself is determined; only these angles cannot express it. "
      "Rotate the ground coordinates (e.g. by 90° about Z: X' = Y, Y' = −X) so that phi is "
      "far from ±90°";
}

/// The shape of the control field that decides whether a camera below it may be the mirror
/// pose of swapped columns: its relief √(λ3/λ1) under kUndersideRelief makes it a plane, whose
/// normal (the eigenvector of λ3, weak_geometry.hpp) within 45° of the vertical makes it a
/// nearly horizontal field, else (within 45° of the horizontal) a wall.
inline constexpr double kUndersideRelief = 0.2;
/// The least angle between the line of sight to a horizontal field's centroid and its plane for
/// a camera beneath it to be refused: the mirror pose of an aerial photo looks up at its field
/// as steeply as the photo looked down (20° for an oblique of 40 km of ground, seen in the
/// property test of tests/test_io.cpp); a camera at the foot of a hillside, a few metres below
/// the plane of its raised points (roofs, trees), looks along it (2° at 200 m).
inline constexpr double kUndersideSight = 0.17364817766693033;  // sin 10°

/// What a camera at C below every control point sees of their field.
enum class FieldView { other, wall, from_beneath };

template <typename Scalar>
FieldView view_of_field(const Problem<Scalar>& problem, const Vector3<Scalar>& C) {
  GeometryFigures<Scalar> g;
  measure_spread(problem, g);
  if (!(g.relief < Scalar(kUndersideRelief))) return FieldView::other;
  const Vector3<Scalar> up = g.normal.z() < Scalar(0) ? Vector3<Scalar>(-g.normal) : g.normal;
  if (!(up.z() > Scalar(0.70710678118654752))) return FieldView::wall;
  const Vector3<Scalar> d = C - g.centroid;  // from the centroid to the camera
  // beneath the plane, the line of sight at least asin(kUndersideSight) from it
  return -d.dot(up) > Scalar(kUndersideSight) * d.norm() ? FieldView::from_beneath
                                                         : FieldView::other;
}

/// Whether a converged adjustment at `e` is the mirror pose of swapped columns: its
/// projection centre below every control point (Z0 < min Z), looking up steeply (more than 45°
/// above the horizon) at anything but a wall, or looking up at all at the underside of a nearly
/// horizontal field (view_of_field()); never with Options::allow_upward_view. The optical axis,
/// the ground direction that images at the principal point in front of the camera, is −m₃ (the
/// third row of M = R(κ)R(φ)R(ω)); its Z component is −m₃₃ = −cos ω·cos φ, the sine of its
/// elevation. A facade photographed from below, however steeply (the mirror of a wall lies
/// behind it, not below), or a hillside from its foot, is not refused. *steep: whether it looks
/// up more than 45°.
template <typename Scalar>
bool below_control(const Problem<Scalar>& problem, const Options<Scalar>& options,
                   const ExteriorOrientation<Scalar>& e, bool* steep) {
  using std::cos;
  const Scalar elevation_sine = -cos(e.omega) * cos(e.phi);
  if (options.allow_upward_view || !(elevation_sine > Scalar(0))) return false;
  const PointArrays<Scalar> pts = points_of(problem);
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (!(e.position.z() < pts.ground(i, 2))) return false;
  *steep = elevation_sine > Scalar(0.70710678118654752);  // sin 45°
  const FieldView view = view_of_field(problem, e.position);
  return *steep ? view != FieldView::wall : view == FieldView::from_beneath;
}

/// A converged report at the mirror pose of swapped columns (below_control()) becomes
/// camera_below_control, with a message saying why and what to do.
template <typename Scalar>
void mark_camera_below_control(const Problem<Scalar>& problem, const Options<Scalar>& options,
                               Report<Scalar>& report) {
  const ExteriorOrientation<Scalar>& e = report.estimate;
  bool steep = false;
  if (report.status != Status::converged || !below_control(problem, options, e, &steep)) return;
  Scalar lowest = std::numeric_limits<Scalar>::infinity();
  const PointArrays<Scalar> pts = points_of(problem);
  for (std::size_t i = 0; i < pts.size(); ++i)
    lowest = pts.ground(i, 2) < lowest ? pts.ground(i, 2) : lowest;
  report.status = Status::camera_below_control;
  report.message =
      "the adjustment converged to a camera " + format_number(double(lowest - e.position.z())) +
      " m below the lowest control point, looking up " +
      (steep ? "more than 45°" : "at the underside of their nearly horizontal field") +
      " (omega = " + format_number(double(rad_to_deg(e.omega)), "%.3f") +
      "°, phi = " + format_number(double(rad_to_deg(e.phi)), "%.3f") +
      "°): with Z the height that is the mirror image of the true pose, which swapped columns "
      "give — check the order of X Y Z (E and N swapped?) and of x y (column and row "
      "swapped?), and the sign of the photo coordinates. For upward-looking work, or a ground "
      "frame whose Z is not the height, write `allow upward_view` (library: "
      "Options::allow_upward_view)";
}

}  // namespace resection::detail
