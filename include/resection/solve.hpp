#pragma once
/// \file solve.hpp
/// The one entry point: space resection by the parametric method (seed: Ressecção – Método
/// paramétrico), La = F(Xa) with the collinearity equations of collinearity.hpp as F, the photo
/// coordinates as observations and the ground coordinates fixed.
///
/// The ground coordinates are reduced to their centroid g before the adjustment (X − g and
/// X0 − g), so that UTM-sized coordinates (10⁶–10⁷ m) lose no digits; the results are reported
/// in the input frame. solve() never throws on bad data: it returns a Report whose `status` says
/// why it stopped.

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "collinearity.hpp"
#include "gauss_newton.hpp"
#include "observations.hpp"
#include "orientation.hpp"
#include "precision.hpp"

namespace resection {

/// Why solve() stopped. Only `converged` gives a usable result.
enum class Status {
  converged,               ///< all corrections below the tolerances; result usable
  max_iterations,          ///< Options::gauss_newton.max_iterations reached without converging
  diverged,                ///< vᵀPv kept growing: the approximation is too far from the solution
  singular_normal_matrix,  ///< N not positive definite or too ill-conditioned to solve
  collinear_points,        ///< the ground points lie on one line (or coincide)
  numerical_failure,       ///< a non-finite value: a point in the plane Qz = 0, or overflow
  point_behind_camera,     ///< converged, but a point has Qz ≥ 0 at the solution
  invalid_input,           ///< the problem failed validate()
};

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
    case Status::invalid_input:
      return "invalid_input";
  }
  return "unknown";
}

/// Options of solve(); every field has a default.
template <typename Scalar = double>
struct Options {
  /// Converged when max(|dX0|, |dY0|, |dZ0|) ≤ position_tolerance [m] ...
  Scalar position_tolerance = Scalar(1e-5);
  /// ... and max(|dω|, |dφ|, |dκ|) ≤ angle_tolerance [rad] (1e-9 rad ≈ 0.0002″).
  Scalar angle_tolerance = Scalar(1e-9);
  /// Iteration limit, divergence rule and conditioning threshold of the adjuster.
  GaussNewtonOptions<Scalar> gauss_newton;
  /// collinear_points when E2(S)/tr(S)² ≤ collinearity_tolerance, with S = Σ(X − g)(X − g)ᵀ the
  /// scatter matrix of the ground points and E2 the sum of its principal 2×2 minors. That ratio
  /// lies between λ2/(9λ1) and 3λ2/λ1 (eigenvalues λ1 ≥ λ2 ≥ λ3), i.e. it is about the squared
  /// width/length of the point cloud: 1e-10 is a width of about 1 cm over 1 km.
  Scalar collinearity_tolerance = Scalar(1e-10);
  /// Fill Report::residuals (one pass over the points, 2 scalars each); false keeps the memory
  /// of a solve independent of n.
  bool store_residuals = true;
};

/// Everything solve() found. Fields not computed stay NaN (or empty); check usable() first.
template <typename Scalar = double>
struct Report {
  static constexpr Scalar nan() { return std::numeric_limits<Scalar>::quiet_NaN(); }

  Status status = Status::invalid_input;  ///< why the solver stopped
  std::string message = "not solved";     ///< a sentence for a human, naming the point if any
  int iterations = 0;                     ///< corrections applied
  /// Corrections (X0 Y0 Z0 [m], ω φ κ [rad]) and vᵀPv before and after each of them.
  std::vector<GaussNewtonIteration<Scalar, kNumEop>> history;
  /// The adjusted exterior orientation (X0 Y0 Z0 in the input ground frame [m]; angles [rad],
  /// each wrapped into (−π, π]).
  ExteriorOrientation<Scalar> estimate =
      ExteriorOrientation<Scalar>::from_vector(Vector6<Scalar>::Constant(nan()));
  int num_points = 0;            ///< control points used
  int num_observations = 0;      ///< n = 2 × points
  int num_parameters = kNumEop;  ///< u
  /// σ̂0², vᵀPv, redundancy, both covariances (m, rad; order X0 Y0 Z0 ω φ κ), std devs, ρ.
  Precision<Scalar, kNumEop> precision;
  /// Reciprocal 1-norm condition number of the Jacobi-scaled normal matrix D·N·D at the
  /// estimate, D = diag(1/√N_ii) (on singular_normal_matrix: the smallest Cholesky pivot, or 0).
  Scalar rcond = nan();
  /// v = F(Xa) − Lb [mm] per point, in input order (empty unless Options::store_residuals).
  std::vector<Vector2<Scalar>> residuals;
  /// Index of the point a failure concerns (numerical_failure, point_behind_camera,
  /// invalid_input), else −1.
  std::ptrdiff_t point = -1;
  /// True when the weights were unit weights (no σ given): only σ̂0²·N⁻¹ is meaningful.
  bool relative_precision = false;

  /// True only when the adjustment converged with every point in front of the camera.
  bool usable() const { return status == Status::converged; }

  /// The adjusted photo coordinates La = Lb + v [mm] of point i of `problem` (the problem that
  /// was solved; needs Options::store_residuals).
  Vector2<Scalar> adjusted_observation(const Problem<Scalar>& problem, std::size_t i) const {
    return problem.points[i].image + residuals[i];
  }
};

namespace detail {

/// The resection model for gauss_newton(): parameters (X0 − gX, Y0 − gY, Z0 − gZ [m], ω, φ, κ
/// [rad]), one 2-row observation block per point with r = F(x) − (x, y)_observed [mm] and weight
/// P = weight·diag(1/σx², 1/σy²).
template <typename ScalarT>
class ResectionModel {
 public:
  using Scalar = ScalarT;
  static constexpr int kNumParams = kNumEop;
  using Vector = Vector6<Scalar>;

  ResectionModel(const Problem<Scalar>& problem, const Vector3<Scalar>& centroid)
      : problem_(problem),
        centroid_(centroid),
        w_(problem.image_sigma.cwiseAbs2().cwiseInverse()) {}

  int num_params() const { return kNumParams; }

  template <class Acc>
  Eigen::Index linearize(const Vector& x, Acc& acc) const {
    const Collinearity<Scalar> cam(ExteriorOrientation<Scalar>::from_vector(x), problem_.interior);
    Matrix26<Scalar> J;
    for (const auto& p : problem_.points) {
      const Vector2<Scalar> r = cam.project(p.ground - centroid_, J) - p.image;
      acc.add_diagonal(J, r, (w_ * p.weight).eval());
    }
    return -1;
  }

  /// vᵀPv at x. Also, being the adjuster's last pass over the points on convergence, records
  /// at x the residuals v = F(x) − Lb [mm] (into the vector given to record_residuals(), if any)
  /// and the index of the first point with Qz ≥ 0, on or behind the camera (first_behind()).
  Scalar vtpv(const Vector& x) const {
    const Collinearity<Scalar> cam(ExteriorOrientation<Scalar>::from_vector(x), problem_.interior);
    const auto& io = problem_.interior;
    std::vector<Vector2<Scalar>>* out = residuals_;
    if (out != nullptr) out->resize(problem_.points.size());
    first_behind_ = -1;
    Scalar sum(0);
    for (std::size_t i = 0; i < problem_.points.size(); ++i) {
      const auto& p = problem_.points[i];
      const Vector3<Scalar> Q = cam.image_frame(p.ground - centroid_);
      const Scalar s = -io.f / Q(2);
      const Vector2<Scalar> v(io.x0 + s * Q(0) - p.image(0), io.y0 + s * Q(1) - p.image(1));
      sum += p.weight * v.dot(w_.cwiseProduct(v));
      if (!(Q(2) < Scalar(0)) && first_behind_ < 0) first_behind_ = std::ptrdiff_t(i);
      if (out != nullptr) (*out)[i] = v;
    }
    return sum;
  }

  /// Where vtpv() writes the residuals (nullptr: nowhere).
  void record_residuals(std::vector<Vector2<Scalar>>* out) { residuals_ = out; }
  /// The first point with Qz ≥ 0 at the x of the last vtpv() call, or −1.
  std::ptrdiff_t first_behind() const { return first_behind_; }

  /// Index of the first point whose photo coordinates or Jacobian are not finite at x, else −1.
  std::ptrdiff_t first_non_finite(const Vector& x) const {
    const Collinearity<Scalar> cam(ExteriorOrientation<Scalar>::from_vector(x), problem_.interior);
    Matrix26<Scalar> J;
    for (std::size_t i = 0; i < problem_.points.size(); ++i) {
      const auto F = cam.project(problem_.points[i].ground - centroid_, J);
      if (!F.allFinite() || !J.allFinite()) return static_cast<std::ptrdiff_t>(i);
    }
    return -1;
  }

 private:
  const Problem<Scalar>& problem_;
  Vector3<Scalar> centroid_;
  Vector2<Scalar> w_;  // diagonal of P = diag(1/σx², 1/σy²)
  std::vector<Vector2<Scalar>>* residuals_ = nullptr;
  mutable std::ptrdiff_t first_behind_ = -1;
};

/// Centroid g of the ground points, and their spread E2(S)/tr(S)² where S = Σ(X − g)(X − g)ᵀ
/// and E2 is the sum of the principal 2×2 minors of S. With λ1 ≥ λ2 ≥ λ3 the eigenvalues of S,
/// λ2/(9·λ1) ≤ E2/tr² ≤ 3·λ2/λ1: the spread is (width/length)² of the point cloud up to a
/// factor, and 0 for collinear or coincident points. One pass, with the sums taken relative to
/// the first point (so that UTM-sized coordinates lose no digits). Returns false when a sum is
/// not finite (a non-finite coordinate, or an overflow) or a weight factor is not > 0.
template <typename Scalar>
bool ground_centroid_and_spread(const Problem<Scalar>& problem, Vector3<Scalar>& g,
                                Scalar& spread) {
  using std::isfinite;
  const Vector3<Scalar> origin = problem.points.front().ground;
  Vector3<Scalar> sum = Vector3<Scalar>::Zero();
  Matrix3<Scalar> S = Matrix3<Scalar>::Zero();
  Vector2<Scalar> image_sum = Vector2<Scalar>::Zero();  // only to detect non-finite values
  bool weights_positive = true;
  for (const auto& p : problem.points) {
    const Vector3<Scalar> d = p.ground - origin;
    sum += d;
    S.noalias() += d * d.transpose();
    image_sum += p.image;
    weights_positive = weights_positive && p.weight > Scalar(0) && isfinite(p.weight);
  }
  const Scalar n = Scalar(problem.points.size());
  const Vector3<Scalar> m = sum / n;
  g = origin + m;
  S.noalias() -= n * m * m.transpose();
  const Scalar tr = S.trace();
  const Scalar e2 = S(0, 0) * S(1, 1) - S(0, 1) * S(0, 1) + S(0, 0) * S(2, 2) - S(0, 2) * S(0, 2) +
                    S(1, 1) * S(2, 2) - S(1, 2) * S(1, 2);
  spread = tr > Scalar(0) ? e2 / (tr * tr) : Scalar(0);
  return weights_positive && isfinite(image_sum.sum()) && isfinite(S.sum()) && g.allFinite();
}

inline std::string format_number(double v, const char* fmt = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace detail

/// Space resection of one image: adjusts the exterior orientation from `approximation`
/// (X0 Y0 Z0 [m] in the ground frame, ω φ κ [rad]) by Gauss–Newton on the collinearity
/// equations, and computes the precision of the result. Never throws on bad data.
template <typename Scalar>
Report<Scalar> solve(const Problem<Scalar>& problem,
                     const ExteriorOrientation<Scalar>& approximation,
                     const Options<Scalar>& options = {}) {
  Report<Scalar> report;
  report.relative_precision = !problem.sigma_given;
  report.num_points = static_cast<int>(problem.points.size());
  report.num_observations = 2 * report.num_points;
  report.precision.redundancy = report.num_observations - report.num_parameters;

  const Validation valid = validate(problem);
  if (!valid.ok || !approximation.to_vector().allFinite()) {
    report.status = Status::invalid_input;
    report.message =
        valid.ok ? "the approximation has a value that is not a finite number" : valid.message;
    report.point =
        valid.point == static_cast<std::size_t>(-1) ? -1 : static_cast<std::ptrdiff_t>(valid.point);
    return report;
  }

  Vector3<Scalar> g;
  Scalar spread;
  detail::ground_centroid_and_spread(problem, g, spread);
  if (!(spread > options.collinearity_tolerance)) {
    report.status = Status::collinear_points;
    report.message =
        "the ground points are collinear (or coincide): the rotation about their line is not "
        "determined; add a control point off the line";
    return report;
  }

  detail::ResectionModel<Scalar> model(problem, g);
  model.record_residuals(options.store_residuals ? &report.residuals : nullptr);
  Vector6<Scalar> x0 = approximation.to_vector();
  x0.template head<3>() -= g;
  Vector6<Scalar> tol;
  tol << Vector3<Scalar>::Constant(options.position_tolerance),
      Vector3<Scalar>::Constant(options.angle_tolerance);
  auto gn = gauss_newton(model, x0, tol, options.gauss_newton);

  report.iterations = gn.iterations;
  report.history = std::move(gn.history);
  Vector6<Scalar> x = gn.x;
  x.template head<3>() += g;
  for (int i = kOmega; i <= kKappa; ++i) x(i) = wrap_angle(x(i));  // the same M, in (−π, π]
  report.estimate = ExteriorOrientation<Scalar>::from_vector(x);
  report.rcond = gn.rcond;
  report.precision =
      compute_precision<Scalar, kNumEop>(gn.inverse, gn.vtpv, report.precision.redundancy);

  auto last_correction = [&]() {
    if (report.history.empty()) return std::string();
    const auto& dx = report.history.back().correction;
    return "; the last correction was " +
           detail::format_number(double(dx.template head<3>().cwiseAbs().maxCoeff())) + " m and " +
           detail::format_number(double(dx.template tail<3>().cwiseAbs().maxCoeff())) + " rad";
  };
  switch (gn.status) {
    case GaussNewtonStatus::converged: {
      const std::ptrdiff_t behind = model.first_behind();  // from the last vtpv() pass
      if (behind >= 0) {
        report.status = Status::point_behind_camera;
        report.point = behind;
        report.message = describe_point(problem.points[std::size_t(behind)]) +
                         " is behind the camera at the solution (Qz ≥ 0): check the "
                         "approximation, the sign of f and the point's identification";
      } else {
        report.status = Status::converged;
        report.message = "converged after " + std::to_string(gn.iterations) + " iterations";
      }
      break;
    }
    case GaussNewtonStatus::max_iterations:
      report.status = Status::max_iterations;
      report.message = "did not converge in " + std::to_string(gn.iterations) + " iterations" +
                       last_correction();
      break;
    case GaussNewtonStatus::diverged:
      report.status = Status::diverged;
      report.message = "diverged: vᵀPv grew in " +
                       std::to_string(options.gauss_newton.divergence_increases) +
                       " consecutive iterations (to " + detail::format_number(double(gn.vtpv)) +
                       "); the approximation is probably too far from the solution";
      break;
    case GaussNewtonStatus::singular:
      report.status = Status::singular_normal_matrix;
      report.message =
          "the normal matrix is singular or ill-conditioned (reciprocal condition number " +
          detail::format_number(double(gn.rcond)) + ", limit " +
          detail::format_number(double(options.gauss_newton.min_rcond)) +
          "): the control points do not determine all six parameters (for example, the "
          "camera is on the danger cylinder through the points)";
      break;
    case GaussNewtonStatus::non_finite: {
      report.status = Status::numerical_failure;
      const auto b = gn.failed_block >= 0 ? gn.failed_block : model.first_non_finite(gn.x);
      if (b >= 0 && std::size_t(b) < problem.points.size()) {
        report.point = b;
        report.message = describe_point(problem.points[std::size_t(b)]) +
                         " gives a non-finite photo coordinate after " +
                         std::to_string(gn.iterations) +
                         " iterations: it lies in the plane of the projection centre parallel "
                         "to the image (Qz = 0), or the values overflow";
      } else {
        report.message = "a non-finite value appeared after " + std::to_string(gn.iterations) +
                         " iterations (overflow)";
      }
      break;
    }
  }
  return report;
}

}  // namespace resection
