#pragma once
/// \file detail/adjustment.hpp
/// One adjustment from one start, after the checks of problem_check.hpp: Gauss–Newton on the
/// model the problem needs (the plain collinearity model, or the general one), then the
/// estimate in the input frame, its precision, the status and message (diagnosis.hpp), and what
/// the general model adds to the report (the interior orientation, the weighted ground points,
/// the priors' residuals, the refusal of a self-calibration the geometry cannot determine).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "../collinearity.hpp"
#include "../gauss_newton.hpp"
#include "../models/general_model.hpp"
#include "../models/plain_model.hpp"
#include "../precision.hpp"
#include "../solve.hpp"
#include "diagnosis.hpp"
#include "format.hpp"
#include "kernels/avx2.hpp"
#include "problem_check.hpp"
#include "small_products.hpp"

namespace resection::detail {

/// The exterior orientation in the input frame from the adjusted x (position reduced to g):
/// the centroid added back, the angles wrapped into (−π, π] (the same M).
template <typename Scalar>
ExteriorOrientation<Scalar> in_input_frame(Vector6<Scalar> x, const Vector3<Scalar>& g) {
  x.template head<3>() += g;
  for (int i = kOmega; i <= kKappa; ++i) x(i) = wrap_angle(x(i));
  return ExteriorOrientation<Scalar>::from_vector(x);
}

/// The plain model (ModelKind::plain): fixed-size Gauss–Newton, no heap allocation. Fills the
/// estimate, precision, iterations and rcond of `out` and returns the adjuster's summary (the
/// caller concludes the status); the model records the residuals where it was asked to
/// (PlainModel::record_residuals()), and the corrections go into *history (when not null and
/// Options::store_history). With many points (Options::subsample_min_points) the first
/// iterations run on a subsample.
template <typename Scalar>
GaussNewtonSummary<Scalar, kNumEop> adjust_plain(
    const Problem<Scalar>& problem, const PointScan<Scalar>& scan,
    const ExteriorOrientation<Scalar>& approximation, const Options<Scalar>& options,
    Solution<Scalar>& out, PlainModel<Scalar>& model,
    std::vector<GaussNewtonIteration<Scalar, kNumEop>>* history) {
  const Vector3<Scalar> g = scan.centroid;
  Vector6<Scalar> x0 = approximation.to_vector();
  x0.template head<3>() -= g;
  Vector6<Scalar> tol;
  tol << Vector3<Scalar>::Constant(options.position_tolerance),
      Vector3<Scalar>::Constant(options.angle_tolerance);
  GaussNewtonOptions<Scalar> gno = options.gauss_newton;
  gno.record_history = options.store_history && history != nullptr;
  const std::size_t n = num_points(problem);
  if (options.subsample_min_points > 0 && options.subsample_size > 0 &&
      n >= std::size_t(options.subsample_min_points)) {
    // The subsample's start: only a converged, well-conditioned subsample answer replaces x0
    // (anything else, and the full adjustment starts from the approximation as given).
    const PlainModel<Scalar> sub(problem, g, n / std::size_t(options.subsample_size));
    GaussNewtonOptions<Scalar> so = gno;
    so.record_history = false;
    const auto gs = kernels::gauss_newton_plain(sub, x0, tol, so);
    std::ptrdiff_t behind = -1;
    if (gs.status == GaussNewtonStatus::converged &&
        converged_status(options, sub, gs, &behind) == Status::converged)
      x0 = gs.x;
  }
  auto gn = kernels::gauss_newton_plain(model, x0, tol, gno);
  if (history != nullptr) *history = std::move(gn.history);
  out.estimate = in_input_frame(Vector6<Scalar>(gn.x), g);
  out.rcond = gn.rcond;
  out.iterations = gn.iterations;
  compute_precision<Scalar, kNumEop>(out.precision, gn.inverse, gn.vtpv, out.precision.redundancy);
  return gn;
}

/// adjust_plain() for a Report: residuals, history, status and message.
template <typename Scalar>
void adjust_plain(const Problem<Scalar>& problem, const PointScan<Scalar>& scan,
                  const ExteriorOrientation<Scalar>& approximation, const Options<Scalar>& options,
                  Report<Scalar>& report) {
  PlainModel<Scalar> model(problem, scan.centroid);
  model.record_residuals(options.store_residuals ? &report.residuals : nullptr);
  const auto gn = adjust_plain(problem, scan, approximation, options, report, model,
                               options.store_history ? &report.history : nullptr);
  conclude(problem, options, model, gn, report);
  report.parameter_index = {kX0, kY0, kZ0, kOmega, kPhi, kKappa};
  report.parameters = report.precision;
}

/// Largest distance of a photo point from the principal point [mm].
template <typename Scalar>
Scalar image_radius(const Problem<Scalar>& problem) {
  Scalar r(0);
  const PointArrays<Scalar> pts = points_of(problem);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Scalar d =
        (pts.image[i] - Vector2<Scalar>(problem.interior.x0, problem.interior.y0)).norm();
    r = d > r ? d : r;
  }
  return r;
}

/// The tolerances of the general model's parameters: m, rad, and for the interior ones the
/// correction that moves a photo point by Options::interior_tolerance (see there).
template <typename Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, 1> general_tolerances(const Problem<Scalar>& problem,
                                                            const ParameterLayout& layout,
                                                            const Options<Scalar>& options) {
  const Scalar r = image_radius(problem) + Scalar(1e-3);
  // A forward distortion's coefficients act on the normalised radius ρ = r/f: a unit change
  // of k_j or d_j moves a point by f·ρ^(2j+1), of p1 p2 by 3f·ρ², of s1 s3 by f·ρ², of s2 s4 by
  // f·ρ⁴, of fy/fx by f·ρ, of FOV's ω by about f·ρ³.
  const Scalar f = problem.interior.f, rho = r / f, rho2 = rho * rho;
  const Scalar effect[kNumIop] = {Scalar(1),
                                  Scalar(1),
                                  Scalar(1),
                                  r * r * r,
                                  r * r * r * r * r,
                                  r * r * r * r * r * r * r,
                                  Scalar(3) * r * r,
                                  Scalar(3) * r * r,
                                  r,
                                  r,
                                  r,
                                  r * rho2,
                                  r * rho2 * rho2,
                                  r * rho2 * rho2 * rho2,
                                  r * rho2 * rho2 * rho2 * rho2,
                                  r * rho2,
                                  r * rho2 * rho2,
                                  r * rho2 * rho2 * rho2,
                                  Scalar(3) * f * rho2,
                                  Scalar(3) * f * rho2,
                                  f * rho2,
                                  f * rho2 * rho2,
                                  f * rho2,
                                  f * rho2 * rho2,
                                  r * rho2};
  const int u = layout.size();
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> tol(u);
  for (int j = 0; j < u; ++j) {
    const int k = layout.theta[std::size_t(j)];
    tol(j) = k < 3         ? options.position_tolerance
             : k < kNumEop ? options.angle_tolerance
                           : options.interior_tolerance / effect[k - kNumEop];
  }
  return tol;
}

/// The general model's history as corrections of X0 … κ (held and interior ones left out).
template <typename Scalar, class History>
void exterior_history(const History& history, const ParameterLayout& layout,
                      Report<Scalar>& report) {
  report.history.clear();
  for (const auto& it : history) {
    GaussNewtonIteration<Scalar, kNumEop> h;
    h.number = it.number;
    h.correction.setZero();
    for (int j = 0; j < layout.size(); ++j)
      if (layout.theta[std::size_t(j)] < kNumEop)
        h.correction(layout.theta[std::size_t(j)]) = it.correction(j);
    h.vtpv_before = it.vtpv_before;
    h.vtpv_after = it.vtpv_after;
    report.history.push_back(h);
  }
}

/// The exterior block of the precision of all parameters (fixed ones: variance 0, ρ NaN).
template <typename Scalar>
void exterior_precision(Report<Scalar>& report) {
  const auto& P = report.parameters;
  auto& E = report.precision;
  const Scalar nan = Report<Scalar>::nan();
  E.redundancy = P.redundancy;
  E.vtpv = P.vtpv;
  E.sigma0_squared = P.sigma0_squared;
  E.covariance.setZero();
  E.covariance_apriori.setZero();
  E.correlation.setConstant(nan);
  const auto& idx = report.parameter_index;
  for (std::size_t a = 0; a < idx.size(); ++a) {
    if (idx[a] >= kNumEop) continue;
    for (std::size_t b = 0; b < idx.size(); ++b) {
      if (idx[b] >= kNumEop) continue;
      E.covariance(idx[a], idx[b]) = P.covariance(Eigen::Index(a), Eigen::Index(b));
      E.covariance_apriori(idx[a], idx[b]) = P.covariance_apriori(Eigen::Index(a), Eigen::Index(b));
      E.correlation(idx[a], idx[b]) = P.correlation(Eigen::Index(a), Eigen::Index(b));
    }
  }
  if (!P.covariance_apriori.allFinite()) E.covariance_apriori.setConstant(nan);
  if (!P.covariance.allFinite()) E.covariance.setConstant(nan);
  E.std_dev = E.covariance.diagonal().cwiseSqrt();
  E.std_dev_apriori = E.covariance_apriori.diagonal().cwiseSqrt();
  for (std::size_t a = 0; a < idx.size(); ++a)
    if (idx[a] >= kNumEop) {
      report.iop_std_dev(idx[a] - kNumEop) = P.std_dev(Eigen::Index(a));
      report.iop_std_dev_apriori(idx[a] - kNumEop) = P.std_dev_apriori(Eigen::Index(a));
    }
}

/// The cause to give for two adjusted parameters (θ indices a < b) the geometry cannot
/// separate: a rational model's k_j and d_j (numerator and denominator of r^2j) have opposite
/// design columns wherever R ≈ 1, whatever the geometry; else geometry_cause().
template <typename Scalar>
std::string inseparable_cause(const Problem<Scalar>& problem, const Report<Scalar>& report, int a,
                              int b) {
  if (b - a == kFd1 - kFk1 && a >= kNumEop + kFk1 && a < kNumEop + kFk4)
    return std::string(
               "the numerator's and the denominator's coefficient of the same power of r "
               "(") +
           problem.interior.name(a - kNumEop) + ", " + problem.interior.name(b - kNumEop) +
           ") have opposite design columns where the distortion is small (at a start without "
           "distortion, always): start from a calibration's values, or hold one of them";
  return geometry_cause(problem, report,
                        "fix one of them, or add control points at other depths or an oblique "
                        "view");
}

/// Self-calibration singular: the parameter whose pivot failed and its closest partner (by
/// the correlation of their columns of N) are refused as undetermined_parameters.
template <typename Scalar, class Summary>
void refuse_singular_self_calibration(const Problem<Scalar>& problem, const Summary& gn,
                                      const ParameterLayout& layout, Report<Scalar>& report) {
  using std::abs;
  using std::sqrt;
  const int u = layout.size();
  const Eigen::Index j = gn.failed_parameter;
  const auto& N = gn.normal_matrix;
  if (!(j >= 0 && j < u && N.allFinite())) return;
  Eigen::Index partner = -1;
  Scalar best(-1);
  for (Eigen::Index k = 0; k < u; ++k) {
    if (k == j) continue;
    const Scalar c = abs(N(j, k)) / sqrt(N(j, j) * N(k, k));
    if (c > best) best = c, partner = k;
  }
  if (partner < 0) return;
  const int a = layout.theta[std::size_t(std::min(j, partner))],
            b = layout.theta[std::size_t(std::max(j, partner))];
  report.status = Status::undetermined_parameters;
  report.message = std::string("self-calibration refused: ") + theta_name(a, problem.interior) +
                   " and " + theta_name(b, problem.interior) +
                   " cannot be separated by this geometry (the normal matrix is singular; their "
                   "design columns correlate at " +
                   format_number(double(best), "%.6f") +
                   "): " + inseparable_cause(problem, report, a, b);
}

/// A self-calibrated camera model that cannot be inverted at some of the measured points (its
/// distortion folds over among them, or a fisheye's 90° is passed): a note naming the first.
template <typename Scalar>
void note_points_beyond_fold(const Problem<Scalar>& problem, Report<Scalar>& report) {
  std::size_t count = 0, first = 0;
  const PointArrays<Scalar> pts = points_of(problem);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (undistort(report.interior, pts.image[i]).allFinite()) continue;
    if (count++ == 0) first = i;
  }
  if (count == 0) return;
  report.notes.push_back(
      "WARNING: the adjusted camera model cannot be inverted at " + std::to_string(count) +
      " of the " + std::to_string(pts.size()) + " points (first: point " + pts.point_id(first) +
      "): its distortion folds over among the measured points, which no lens does; hold some "
      "coefficients, or start from a calibration's values");
}

/// Self-calibration converged: refused as undetermined_parameters when an interior parameter
/// correlates with another beyond Options::max_iop_correlation.
template <typename Scalar>
void refuse_correlated_self_calibration(const Problem<Scalar>& problem,
                                        const ParameterLayout& layout,
                                        const Options<Scalar>& options, Report<Scalar>& report) {
  using std::abs;
  const int u = layout.size();
  Scalar worst(0);
  int wa = -1, wb = -1;
  for (int a = 0; a < u; ++a)
    for (int b = a + 1; b < u; ++b) {
      if (layout.theta[std::size_t(b)] < kNumEop) continue;  // an interior parameter in it
      const Scalar c = abs(report.parameters.correlation(a, b));
      if (c > worst) worst = c, wa = a, wb = b;
    }
  if (wa < 0 || !(worst > options.max_iop_correlation)) return;
  report.status = Status::undetermined_parameters;
  report.message =
      std::string("self-calibration refused: ") +
      theta_name(layout.theta[std::size_t(wa)], problem.interior) + " and " +
      theta_name(layout.theta[std::size_t(wb)], problem.interior) +
      " correlate at ρ = " + format_number(double(report.parameters.correlation(wa, wb)), "%.6f") +
      " (limit " + format_number(double(options.max_iop_correlation), "%g") +
      "): the geometry cannot tell them apart; " +
      inseparable_cause(problem, report, layout.theta[std::size_t(wa)],
                        layout.theta[std::size_t(wb)]);
}

/// The weighted ground points of the general model: adjusted coordinates, residuals and std
/// devs (Q_GG = N_GG⁻¹ + K·Q_xx·Kᵀ from the last linearisation).
template <typename Scalar>
void ground_results(const Problem<Scalar>& problem, const GeneralModel<Scalar>& model,
                    const Vector3<Scalar>& g, Report<Scalar>& report) {
  report.ground.clear();
  const PointArrays<Scalar> pts = points_of(problem);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!model.weighted_ground(i)) continue;
    GroundResult<Scalar> gr;
    gr.index = i;
    gr.adjusted = model.ground(i) + g;
    gr.residual = gr.adjusted - pts.ground[i];
    if (report.parameters.covariance_apriori.allFinite()) {
      const auto& K = model.K(i);
      typename GeneralModel<Scalar>::Row3 KQ;
      multiply(K, report.parameters.covariance_apriori, KQ);
      Matrix3<Scalar> KQKt;
      multiply(KQ, K.transpose(), KQKt);
      const Matrix3<Scalar> Qgg = model.Ngg_inv(i) + KQKt;
      const Vector3<Scalar> s = ground_sigma(problem, pts, i);
      Vector3<Scalar> q = Qgg.diagonal();
      for (int c = 0; c < 3; ++c) q(c) = s(c) > Scalar(0) ? q(c) : Scalar(0);
      gr.std_dev_apriori = q.cwiseSqrt();
      gr.std_dev = (q * report.parameters.sigma0_squared).cwiseSqrt();
    }
    report.ground.push_back(gr);
  }
}

/// The general model (ModelKind::general): dynamic-size Gauss–Newton with the ground points
/// eliminated, then the interior orientation, the ground points and the priors of the report.
template <typename Scalar>
void adjust_general(const Problem<Scalar>& problem, const PointScan<Scalar>& scan,
                    const ExteriorOrientation<Scalar>& approximation,
                    const Options<Scalar>& options, Report<Scalar>& report) {
  const Vector3<Scalar> g = scan.centroid;
  VectorTheta<Scalar> theta0;
  theta0 << approximation.to_vector(), problem.interior.to_vector();
  theta0.template head<3>() -= g;
  GeneralModel<Scalar> model(problem, g, theta0, options.position_tolerance);
  model.record_residuals(options.store_residuals ? &report.residuals : nullptr);
  const ParameterLayout& layout = model.layout();
  auto gn = gauss_newton(model, model.initial(), general_tolerances(problem, layout, options),
                         options.gauss_newton);
  exterior_history(gn.history, layout, report);
  const VectorTheta<Scalar> t = model.theta(gn.x);
  report.estimate = in_input_frame(Vector6<Scalar>(t.template head<kNumEop>()), g);
  report.interior = problem.interior.with_vector(t.template tail<kNumIop>());
  report.rcond = gn.rcond;
  report.parameter_index = layout.theta;
  report.parameters =
      compute_precision<Scalar, Eigen::Dynamic>(gn.inverse, gn.vtpv, report.precision.redundancy);
  exterior_precision(report);
  conclude(problem, options, model, gn, report);
  const bool self_calibration = layout.size() > 0 && layout.theta.back() >= kNumEop;
  if (self_calibration && gn.status == GaussNewtonStatus::singular &&
      report.status != Status::diverged)  // conclude(): a start too far, not the geometry
    refuse_singular_self_calibration(problem, gn, layout, report);
  else if (self_calibration && report.usable())
    refuse_correlated_self_calibration(problem, layout, options, report);
  if (self_calibration && report.usable() && problem.interior.forward_distortion.enabled)
    note_points_beyond_fold(problem, report);
  ground_results(problem, model, g, report);
  for (int j = 0; j < kNumEop; ++j)
    if (has_prior(problem, j)) report.prior_residuals(j) = model.prior_residual(t, j);
}

/// The check points' differences d = F(Xa) − Lb [mm] and their RMS, from the estimate.
template <typename Scalar>
void evaluate_check_points(const Problem<Scalar>& problem, const Vector3<Scalar>& g,
                           Report<Scalar>& report) {
  report.check_points.clear();
  report.check_rms.setConstant(Report<Scalar>::nan());
  if (problem.check_points.empty() || !report.estimate.to_vector().allFinite()) return;
  ExteriorOrientation<Scalar> eo = report.estimate;
  eo.position -= g;
  const Collinearity<Scalar> cam(eo, report.interior);
  Vector2<Scalar> sum = Vector2<Scalar>::Zero();
  for (std::size_t i = 0; i < problem.check_points.size(); ++i) {
    const auto& p = problem.check_points[i];
    CheckResult<Scalar> c;
    c.index = i;
    c.difference = cam(p.ground - g) - p.image;
    sum += c.difference.cwiseAbs2();
    report.check_points.push_back(c);
  }
  using std::sqrt;
  report.check_rms = (sum / Scalar(problem.check_points.size())).cwiseSqrt();
}

/// The adjustment from one start, after precheck(): Gauss–Newton on the model the scan chose,
/// the precision, the status (gimbal lock named), the check points.
template <typename Scalar>
void adjust_from(const Problem<Scalar>& problem, const PointScan<Scalar>& scan,
                 const ExteriorOrientation<Scalar>& approximation, const Options<Scalar>& options,
                 Report<Scalar>& report) {
  describe_problem(problem, scan, report);
  report.approximation = approximation;
  if (scan.model == ModelKind::plain)
    adjust_plain(problem, scan, approximation, options, report);
  else
    adjust_general(problem, scan, approximation, options, report);
  mark_gimbal_lock(options, report);
  mark_camera_below_control(problem, options, report);
  evaluate_check_points(problem, scan.centroid, report);
}

}  // namespace resection::detail
