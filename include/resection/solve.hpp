#pragma once
/// \file solve.hpp
/// The one entry point: space resection by the parametric method, La = F(Xa) with the
/// collinearity equations (collinearity.hpp) as F, the photo coordinates as observations and
/// the ground coordinates fixed (or weighted: models/general_model.hpp). This header holds the
/// API: why the solver stopped (Status), its Options, its results (Solution, Report) and
/// solve(); impl/solve_inl.hpp holds the definitions.
///
/// The ground coordinates are reduced to their centroid g before the adjustment (X − g and
/// X0 − g), so that UTM-sized coordinates (10⁶–10⁷ m) lose no digits; the results are reported
/// in the input frame. Without an approximation (or when the given one fails) the start comes
/// from closed_form.hpp. solve() never throws on bad data: it returns a Report whose `status`
/// says why it stopped.

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "closed_form.hpp"
#include "config.hpp"
#include "detail/not_computed.hpp"
#include "gauss_newton.hpp"
#include "observations.hpp"
#include "orientation.hpp"
#include "precision.hpp"

namespace resection {

/// Why solve() stopped. Only `converged` gives a usable result.
enum class Status {
  converged,                ///< all corrections below the tolerances; result usable
  max_iterations,           ///< Options::gauss_newton.max_iterations reached without converging
  diverged,                 ///< vᵀPv kept growing: the approximation is too far from the solution
  singular_normal_matrix,   ///< N not positive definite or too ill-conditioned to solve
  collinear_points,         ///< the ground points lie on one line (or coincide)
  numerical_failure,        ///< a non-finite value: a point in the plane Qz = 0, or overflow
  point_behind_camera,      ///< converged, but a point has Qz ≥ 0 at the solution
  ill_conditioned,          ///< converged, but N is nearly singular (weak_geometry.hpp: why)
  coincident_image_points,  ///< all photo points at one place
  too_few_points,           ///< fewer than 3 points (2n < 6 unknowns)
  no_solution,              ///< no closed-form start found (no approximation given)
  invalid_input,            ///< the problem failed validate()
  /// self-calibration: the geometry does not determine an estimated interior parameter (it is
  /// singular with, or correlates beyond Options::max_iop_correlation with, another parameter)
  undetermined_parameters,
  /// the adjustment ended singular or ill-conditioned with φ within
  /// Options::gimbal_lock_tolerance of ±90°, where ω and κ turn about the same axis: the ω-φ-κ
  /// angles are singular there (the attitude is not, but these angles cannot express it)
  gimbal_lock,
  /// converged with the projection centre below every control point (Z0 < min Z) and the
  /// optical axis more than 45° above the horizon (cos ω·cos φ < −sin 45°) at anything but a
  /// wall, or above it towards the underside of a nearly horizontal field of points: with Z the
  /// height, as
  /// in an aerial or terrestrial survey, that is the mirror image of the true pose, which
  /// swapped E and N (or x and y) columns produce; see Options::allow_upward_view
  camera_below_control,
  /// data snooping or robust estimation stopped: most points disagree with the closed-form
  /// consensus, they would have removed more than QualityOptions::max_removed_share of the
  /// points, or robust estimation left a flagged point — a systematic error or the wrong
  /// minimum, not blunders
  screening_failed,
  /// converged, but the plain adjustment fits far worse than σ says (vᵀPv above
  /// Options::fallback_vtpv_factor times χ²(r; 0.999)) or, without an a-priori σ, was dragged
  /// away by points the closed-form consensus rejects or fits worse than any photo is measured
  /// (Options::max_relative_sigma0): gross blunders or a systematic error (reject_spoilt_fit(),
  /// outliers.hpp)
  poor_fit,
};

/// The number of Status values (for tables indexed by a status).
inline constexpr std::size_t kNumStatus = std::size_t(Status::poor_fit) + 1;

/// A stable lower-case name for a status ("converged", "max_iterations", ...).
inline const char* to_string(Status s) {
  switch (s) {
    case Status::converged:
      return "converged";
    case Status::max_iterations:
      return "max_iterations";
    case Status::diverged:
      return "diverged";
    case Status::singular_normal_matrix:
      return "singular_normal_matrix";
    case Status::collinear_points:
      return "collinear_points";
    case Status::numerical_failure:
      return "numerical_failure";
    case Status::point_behind_camera:
      return "point_behind_camera";
    case Status::ill_conditioned:
      return "ill_conditioned";
    case Status::coincident_image_points:
      return "coincident_image_points";
    case Status::too_few_points:
      return "too_few_points";
    case Status::no_solution:
      return "no_solution";
    case Status::invalid_input:
      return "invalid_input";
    case Status::undetermined_parameters:
      return "undetermined_parameters";
    case Status::gimbal_lock:
      return "gimbal_lock";
    case Status::camera_below_control:
      return "camera_below_control";
    case Status::screening_failed:
      return "screening_failed";
    case Status::poor_fit:
      return "poor_fit";
  }
  return "unknown";
}

/// Options of solve(); every field has a default.
template <typename Scalar = double>
struct Options {
  /// Converged when max(|dX0|, |dY0|, |dZ0|) ≤ position_tolerance [m] ...
  Scalar position_tolerance = Scalar(1e-5);
  /// ... and max(|dω|, |dφ|, |dκ|) ≤ angle_tolerance [rad] (1e-9 rad ≈ 0.0002″) ...
  Scalar angle_tolerance = Scalar(1e-9);
  /// ... and (self-calibration) no estimated interior parameter's correction moves a photo point
  /// by more than interior_tolerance [mm]: |df|, |dx0|, |dy0|, |dK1|·r³, |dK2|·r⁵, |dK3|·r⁷,
  /// |dP1|·3r², |dP2|·3r², |dB1|·r, |dB2|·r ≤ it, r the largest distance of a photo point from
  /// the principal point [mm] (a camera model's coefficients: the same on the normalised radius
  /// r/f, adjustment.hpp: general_tolerances()); weighted ground points converge with
  /// position_tolerance.
  Scalar interior_tolerance = Scalar(1e-7);
  /// Self-calibration is refused (undetermined_parameters) when an estimated interior parameter
  /// correlates with another parameter beyond this |ρ|.
  Scalar max_iop_correlation = Scalar(0.999);
  /// Iteration limit, divergence rule and conditioning threshold of the adjuster.
  GaussNewtonOptions<Scalar> gauss_newton;
  /// collinear_points when E2(S)/tr(S)² ≤ collinearity_tolerance, with S = Σ(X − g)(X − g)ᵀ the
  /// scatter matrix of the ground points and E2 the sum of its principal 2×2 minors. That ratio
  /// lies between λ2/(9λ1) and 3λ2/λ1 (eigenvalues λ1 ≥ λ2 ≥ λ3), i.e. it is about the squared
  /// width/length of the point cloud: 1e-10 is a width of about 1 cm over 1 km.
  Scalar collinearity_tolerance = Scalar(1e-10);
  /// coincident_image_points when every photo point is within coincidence_tolerance·f of the
  /// first one.
  Scalar coincidence_tolerance = Scalar(1e-9);
  /// ill_conditioned when the reciprocal condition number of the Jacobi-scaled N at the
  /// solution is below this (the singular limit is gauss_newton.min_rcond).
  Scalar ill_conditioned_rcond = Scalar(1e-8);
  /// gimbal_lock instead of singular_normal_matrix or ill_conditioned when |cos φ| ≤ this at
  /// the end of the adjustment (0.01: φ within 0.57° of ±90°). There ∂F/∂ω and ∂F/∂κ become
  /// parallel (at φ = ±90°, R(κ)·R(φ)·R(ω) depends on ω ∓ κ only), so N loses rank: the status
  /// names the cause instead of blaming the control points.
  Scalar gimbal_lock_tolerance = Scalar(0.01);
  /// false: a converged camera below every control point looking up more than 45° above the
  /// horizon at anything but a wall, or up at the underside of a nearly horizontal field of
  /// points, is camera_below_control (not usable). true for upward-looking work (a ceiling, the
  /// underside of a bridge) or a ground frame whose Z axis is not the height (e.g. a
  /// computer-vision reconstruction).
  bool allow_upward_view = false;
  /// Fill Report::residuals (one pass over the points, 2 scalars each); false keeps the memory
  /// of a solve independent of n.
  bool store_residuals = true;
  /// Fill Report::history (one small allocation per solve); false: a solve of the plain model
  /// makes no heap allocation at all (with store_residuals = false too).
  bool store_history = true;
  /// With at least subsample_min_points points (0: never), the first iterations run on a
  /// subsample of about subsample_size points (every k-th, k = n / subsample_size) until they
  /// converge; the adjustment then continues on all points from there. The answer is the same
  /// (it converges on all points, to the same tolerances); only the first corrections are
  /// cheaper, so that a solve of many points costs about two passes over them.
  int subsample_min_points = 20000;
  int subsample_size = 2000;
  /// With an approximation: try the closed-form start too when the adjustment from the
  /// approximation fails, or ends with vᵀPv > fallback_vtpv_factor·χ²(r; 0.999).
  bool closed_form_fallback = true;
  Scalar fallback_vtpv_factor = Scalar(4);
  /// Without an a-priori σ (unit weights: relative precision) no test can call a fit poor, but
  /// no photo is measured so badly that the scale of its residuals (σ̂0 times the σ of the unit
  /// weights, Problem::image_sigma: 1 mm, or 1 px of a pixel file) [mm] is more than this share
  /// of the photo's extent (the largest distance of a control point from
  /// the principal point): careful measurements are 0.01–0.1 % of it, coarse textbook data
  /// 0.3 %. Such a fit is a systematic error (f or the coordinates in the wrong unit, swapped
  /// columns), and reject_spoilt_fit() makes it poor_fit; a file that means it gives its σ.
  Scalar max_relative_sigma0 = Scalar(0.005);
  /// RANSAC and P3P settings of the closed-form start.
  ClosedFormOptions closed_form;
  /// Without an approximation and with at most this many points, adjust from every distinct
  /// closed-form hypothesis and list the other minima within alternative_vtpv_ratio of the best
  /// vᵀPv as alternatives (the planar ambiguity of few points).
  int alternatives_max_points = 8;
  Scalar alternative_vtpv_ratio = Scalar(4);
  /// With a nearly flat field of control points (√(λ3/λ1) below this, λ1 ≥ λ2 ≥ λ3 the
  /// eigenvalues of their scatter matrix: relief over extent), the other pose of the planar
  /// two-fold ambiguity is adjusted too and the better one is the answer (see
  /// detail/planar_ambiguity.hpp) when it is seen obliquely, the line of sight to the points'
  /// centroid at least mirror_min_tilt [rad] from the field's normal (square-on, the two poses
  /// are one), through a bundle narrower than mirror_max_bundle [rad] (the largest angle of a
  /// ray to a photo point from their mean direction; wider, the perspective tells the two
  /// apart). mirror_relief = 0 switches that off.
  Scalar mirror_relief = Scalar(0.05);
  Scalar mirror_min_tilt = Scalar(0.087266462599716479);   // 5°
  Scalar mirror_max_bundle = Scalar(0.43633231299858238);  // 25°
};

/// Where the approximation of an adjustment came from.
enum class ApproximationSource {
  given,                           ///< the caller's approximation
  closed_form,                     ///< the closed-form start (no approximation given)
  closed_form_after_given_failed,  ///< the given one failed or fitted poorly; closed form used
  prior,                           ///< no approximation given: the prior (Problem::prior)
};

/// "given", "closed_form", "closed_form_after_given_failed".
inline const char* to_string(ApproximationSource s) {
  switch (s) {
    case ApproximationSource::given:
      return "given";
    case ApproximationSource::closed_form:
      return "closed_form";
    case ApproximationSource::closed_form_after_given_failed:
      return "closed_form_after_given_failed";
    case ApproximationSource::prior:
      return "prior";
  }
  return "unknown";
}

/// Another minimum of vᵀPv (an ambiguity), or another exact solution of three points.
template <typename Scalar = double>
struct Alternative {
  ExteriorOrientation<Scalar> eop;  ///< X0 Y0 Z0 [m], ω φ κ [rad]
  Scalar vtpv = detail::not_computed<Scalar>();
};

/// A weighted ground point after the adjustment (Problem::ground_sigma, ControlPoint).
template <typename Scalar = double>
struct GroundResult {
  std::size_t index = 0;  ///< the point's index in Problem::points
  /// Adjusted X, Y, Z [m] (input frame), residuals v = adjusted − observed [m], std devs [m]
  /// (a posteriori σ̂0²·Q_GG and a priori σ0²·Q_GG; 0 for a fixed coordinate).
  Vector3<Scalar> adjusted = detail::not_computed<Vector3<Scalar>>();
  Vector3<Scalar> residual = detail::not_computed<Vector3<Scalar>>();
  Vector3<Scalar> std_dev = detail::not_computed<Vector3<Scalar>>();
  Vector3<Scalar> std_dev_apriori = detail::not_computed<Vector3<Scalar>>();
};

/// A check point: its projection from the adjusted orientation minus its measured photo
/// coordinates, d = F(Xa) − Lb [mm] (the sign of a residual).
template <typename Scalar = double>
struct CheckResult {
  std::size_t index = 0;  ///< the point's index in Problem::check_points
  Vector2<Scalar> difference = detail::not_computed<Vector2<Scalar>>();  ///< dx, dy [mm]
};

/// The fixed-size part of a resection's result: status, estimate and precision of the exterior
/// orientation. It holds no heap memory, so that many of them (solve_batch()) cost no
/// allocation; Report extends it. Fields not computed stay NaN; check usable() first.
template <typename Scalar = double>
struct Solution {
  static constexpr Scalar nan() { return std::numeric_limits<Scalar>::quiet_NaN(); }

  Status status = Status::invalid_input;  ///< why the solver stopped
  int iterations = 0;                     ///< corrections applied
  /// The adjusted exterior orientation (X0 Y0 Z0 in the input ground frame [m]; angles [rad],
  /// each wrapped into (−π, π]).
  ExteriorOrientation<Scalar> estimate =
      ExteriorOrientation<Scalar>::from_vector(Vector6<Scalar>::Constant(nan()));
  int num_points = 0;            ///< control points used
  int num_observations = 0;      ///< n = 2 × points (+ pseudo-observations)
  int num_parameters = kNumEop;  ///< u
  /// σ̂0², vᵀPv, redundancy, both covariances (m, rad; order X0 Y0 Z0 ω φ κ), std devs, ρ.
  Precision<Scalar, kNumEop> precision;
  /// The model the problem needed (decided once, by the scan of the points before the
  /// adjustment; ModelKind).
  ModelKind model = ModelKind::plain;
  /// Reciprocal 1-norm condition number of the Jacobi-scaled normal matrix D·N·D at the
  /// estimate, D = diag(1/√N_ii) (on singular_normal_matrix: the smallest Cholesky pivot, or 0).
  Scalar rcond = nan();
  /// Index of the point a failure concerns (numerical_failure, point_behind_camera,
  /// invalid_input), else −1.
  std::ptrdiff_t point = -1;
  /// True when photo coordinates had unit weights (no `sigma`, and not every point with its own
  /// σ): only σ̂0²·N⁻¹ is meaningful; assess() then makes no global test and tests the
  /// observations by Pope's τ.
  bool relative_precision = false;
  /// Where the start of the adjustment came from, and the start itself.
  ApproximationSource approximation_source = ApproximationSource::given;
  ExteriorOrientation<Scalar> approximation =
      ExteriorOrientation<Scalar>::from_vector(Vector6<Scalar>::Constant(nan()));

  /// True only when the adjustment converged, well-conditioned, with every point in front of the
  /// camera.
  bool usable() const { return status == Status::converged; }

  /// True when the adjustment converged and its estimate and precision are computed, usable or
  /// not: converged, and the statuses a converged adjustment is given when something is wrong
  /// with its answer (point_behind_camera, ill_conditioned, camera_below_control, poor_fit).
  /// Reports show
  /// the numbers of such an answer beside the status that says why not to trust them.
  bool has_estimate() const {
    return status == Status::converged || status == Status::point_behind_camera ||
           status == Status::ill_conditioned || status == Status::camera_below_control ||
           status == Status::poor_fit;
  }
};

/// Everything solve() found: the Solution, the message, residuals, history and all that the
/// general model adds. Fields not computed stay NaN (or empty); check usable() first.
template <typename Scalar = double>
struct Report : Solution<Scalar> {
  using Solution<Scalar>::nan;

  std::string message = "not solved";  ///< a sentence for a human, naming the point if any
  /// Corrections (X0 Y0 Z0 [m], ω φ κ [rad]) and vᵀPv before and after each of them (empty
  /// with Options::store_history = false).
  std::vector<GaussNewtonIteration<Scalar, kNumEop>> history;
  /// v = F(Xa) − Lb [mm] per point, in input order (empty unless Options::store_residuals).
  std::vector<Vector2<Scalar>> residuals;
  /// Other minima within Options::alternative_vtpv_ratio (or the other exact solutions of 3
  /// points), best first.
  std::vector<Alternative<Scalar>> alternatives;
  /// Warnings and what was done besides the plain adjustment (fallback, ambiguity), in sentences.
  std::vector<std::string> notes;
  /// The interior orientation: the problem's, with the estimated parameters adjusted.
  InteriorOrientation<Scalar> interior;
  /// The adjusted parameters as θ indices (theta_name()): the exterior ones not fixed, then the
  /// estimated interior ones; the order of the matrices of `parameters`.
  std::vector<int> parameter_index;
  /// σ̂0², covariances, std devs and correlations of all adjusted parameters (units: m, rad, mm,
  /// mm⁻², ...). `precision` is its exterior part (a fixed parameter: variance 0, ρ NaN).
  Precision<Scalar, Eigen::Dynamic, kNumTheta> parameters;
  /// Std devs of the interior orientation in IopIndex order, a posteriori and a priori; NaN for
  /// the parameters not estimated.
  Eigen::Matrix<Scalar, kNumIop, 1> iop_std_dev =
      Eigen::Matrix<Scalar, kNumIop, 1>::Constant(nan());
  Eigen::Matrix<Scalar, kNumIop, 1> iop_std_dev_apriori =
      Eigen::Matrix<Scalar, kNumIop, 1>::Constant(nan());
  /// The weighted ground points, adjusted (in the order of Problem::points).
  std::vector<GroundResult<Scalar>> ground;
  /// The check points (Problem::check_points) and the RMS of their differences [mm].
  std::vector<CheckResult<Scalar>> check_points;
  Vector2<Scalar> check_rms = Vector2<Scalar>::Constant(nan());
  /// Residuals of the priors, adjusted − prior (X0 Y0 Z0 [m], ω φ κ [rad]); NaN without one.
  Vector6<Scalar> prior_residuals = Vector6<Scalar>::Constant(nan());

  /// The adjusted photo coordinates La = Lb + v [mm] of point i of `problem` (the problem that
  /// was solved; needs Options::store_residuals); NaN when the report has no residual i or the
  /// problem no point i.
  Vector2<Scalar> adjusted_observation(const Problem<Scalar>& problem, std::size_t i) const {
    // (records read directly: report writers call this for every point)
    if (i >= residuals.size() || i >= detail::num_points(problem))
      return Vector2<Scalar>::Constant(nan());
    const Vector2<Scalar> observed =
        problem.points.empty() ? Vector2<Scalar>(problem.arrays.image[i]) : problem.points[i].image;
    return observed + residuals[i];
  }
};

/// Space resection of one image from an approximation (X0 Y0 Z0 [m] in the ground frame, ω φ κ
/// [rad]): Gauss–Newton on the collinearity equations, and the precision of the result. When the
/// adjustment from the approximation fails (diverges, does not converge, ends with points behind
/// the camera or fails numerically) or ends far from fitting (vᵀPv/σ0² above the χ²(r; 0.999)
/// bound times Options::fallback_vtpv_factor), the closed-form start is tried as well and the
/// better minimum kept (approximation_source = closed_form_after_given_failed). With a nearly
/// flat field (Options::mirror_relief) the other pose of the planar two-fold ambiguity is
/// adjusted too and the better one kept (detail/planar_ambiguity.hpp). Never throws on bad data.
template <typename Scalar>
Report<Scalar> solve(const Problem<Scalar>& problem,
                     const ExteriorOrientation<Scalar>& approximation,
                     const Options<Scalar>& options = {});

/// Space resection without an approximation: the closed-form start (closed_form.hpp), then
/// Gauss–Newton; with few points (Options::alternatives_max_points) every distinct closed-form
/// hypothesis is adjusted too, and the other minima within Options::alternative_vtpv_ratio of the
/// best are listed as `alternatives` (for exactly 3 points: the other exact solutions), and
/// with a nearly flat field the planar ambiguity's other pose is compared as above. A
/// complete prior (Problem::prior) is the approximation instead. Scalar: a floating-point type
/// (the closed-form start is computed in double).
template <typename Scalar>
Report<Scalar> solve(const Problem<Scalar>& problem, const Options<Scalar>& options = {});

#ifdef RESECTION_PRECOMPILED
extern template Report<double> solve<double>(const Problem<double>&,
                                             const ExteriorOrientation<double>&,
                                             const Options<double>&);
extern template Report<double> solve<double>(const Problem<double>&, const Options<double>&);
#endif

}  // namespace resection

#ifndef RESECTION_PRECOMPILED
#include "impl/solve_inl.hpp"
#endif
