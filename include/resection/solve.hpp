#pragma once
/// \file solve.hpp
/// The one entry point: space resection by the parametric method (seed: Ressecção – Método
/// paramétrico), La = F(Xa) with the collinearity equations of collinearity.hpp as F, the photo
/// coordinates as observations and the ground coordinates fixed.
///
/// The ground coordinates are reduced to their centroid g before the adjustment (X − g and
/// X0 − g), so that UTM-sized coordinates (10⁶–10⁷ m) lose no digits; the results are reported
/// in the input frame. Without an approximation (or when the given one fails) the start comes
/// from closed_form.hpp. solve() never throws on bad data: it returns a Report whose `status`
/// says why it stopped.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "closed_form.hpp"
#include "collinearity.hpp"
#include "detail/image_frame_sums.hpp"
#include "gauss_newton.hpp"
#include "general_model.hpp"
#include "observations.hpp"
#include "orientation.hpp"
#include "precision.hpp"
#include "statistics.hpp"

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
  ill_conditioned,          ///< converged, but N is nearly singular (near the danger cylinder)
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
  /// the principal point [mm]; weighted ground points converge with position_tolerance.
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
  /// Fill Report::residuals (one pass over the points, 2 scalars each); false keeps the memory
  /// of a solve independent of n.
  bool store_residuals = true;
  /// Fill Report::history (one small allocation per solve); false: a solve of the seed's model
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
  /// RANSAC and P3P settings of the closed-form start.
  ClosedFormOptions closed_form;
  /// Without an approximation and with at most this many points, adjust from every distinct
  /// closed-form hypothesis and list the other minima within alternative_vtpv_ratio of the best
  /// vᵀPv as alternatives (the planar ambiguity of few points).
  int alternatives_max_points = 8;
  Scalar alternative_vtpv_ratio = Scalar(4);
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
  /// Reciprocal 1-norm condition number of the Jacobi-scaled normal matrix D·N·D at the
  /// estimate, D = diag(1/√N_ii) (on singular_normal_matrix: the smallest Cholesky pivot, or 0).
  Scalar rcond = nan();
  /// Index of the point a failure concerns (numerical_failure, point_behind_camera,
  /// invalid_input), else −1.
  std::ptrdiff_t point = -1;
  /// True when the weights were unit weights (no σ given): only σ̂0²·N⁻¹ is meaningful.
  bool relative_precision = false;
  /// Where the start of the adjustment came from, and the start itself.
  ApproximationSource approximation_source = ApproximationSource::given;
  ExteriorOrientation<Scalar> approximation =
      ExteriorOrientation<Scalar>::from_vector(Vector6<Scalar>::Constant(nan()));

  /// True only when the adjustment converged, well-conditioned, with every point in front of the
  /// camera.
  bool usable() const { return status == Status::converged; }
};

/// Everything solve() found: the Solution, the message, residuals, history and all that the
/// models beyond the seed's add. Fields not computed stay NaN (or empty); check usable() first.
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
  /// gauss_newton() of this model in double: the AVX2 copy where the CPU runs it (dispatch.hpp).
  static constexpr bool kDispatchAvx2 = std::is_same<Scalar, double>::value;
  using Vector = Vector6<Scalar>;

  /// step > 1: the model of the subsample of every step-th point (0, step, 2·step, ...).
  ResectionModel(const Problem<Scalar>& problem, const Vector3<Scalar>& centroid,
                 std::size_t step = 1)
      : problem_(problem),
        centroid_(centroid),
        w_(problem.image_sigma.cwiseAbs2().cwiseInverse()),
        step_(step > 0 ? step : 1) {}

  int num_params() const { return kNumParams; }

  /// N, g and vᵀPv at x, accumulated in the image frame. With Q = M·d, d = X − X0, and
  /// G = s·[1 0 −u; 0 1 −w] = ∂(x, y)/∂Q (s = −f/Qz, u = Qx/Qz, w = Qy/Qz), the collinearity
  /// Jacobian (collinearity.hpp) factors as J = H·B with
  ///
  ///   H = [G, −G·[Q]×] (2×6, per point),   B = diag(−M, T) (6×6, per iteration),
  ///
  /// because ∂Q/∂X0 = −M and ∂Q/∂θ = (∂M/∂θ)·Mᵀ·Q = s_θ × Q = −[Q]×·s_θ for θ = ω, φ, κ, where
  /// s_θ = vee((∂M/∂θ)·Mᵀ) (a skew-symmetric matrix) and T = [s_ω s_φ s_κ]. So
  /// N = Bᵀ·(Σ HᵀPH)·B and g = Bᵀ·Σ HᵀPr: the per-point work is the few flops of H (two of
  /// its twelve entries are 0) and the upper triangle of HᵀPH; the rotation of the sums to the
  /// parameters is done once. Exact (the same J, up to rounding), tested against the
  /// Jacobian of collinearity.hpp.
  template <class Acc>
  Eigen::Index linearize(const Vector& x, Acc& acc) const {
    const std::size_t step = step_;
    const Trig& t = trig(x);  // the sines and cosines once
    const Scalar sk = t.s[2], ck = t.c[2];
    const Matrix3<Scalar> M = detail::rotation_from_sincos(t.s[0], t.c[0], t.s[1], t.c[1], sk, ck);
    PointPass<Scalar, ControlPoint<Scalar>> pass;
    pass.points = problem_.points.data();
    pass.n = problem_.points.size();
    pass.step = step;
    pass.M = M;
    pass.f = problem_.interior.f;
    pass.x0 = problem_.interior.x0;
    pass.y0 = problem_.interior.y0;
    pass.g0 = centroid_;  // d = (X − g) − (X0 − g)
    pass.c = x.template head<3>();
    pass.wx = w_(0);
    pass.wy = w_(1);
    PointSums<Scalar> S;  // Σ HᵀPH = [A B; Bᵀ C], Σ HᵀPr, vᵀPv
    point_sums(pass, S);
    // T = [s_ω s_φ s_κ], s_θ = vee((∂M/∂θ)·Mᵀ). With M = R(κ)R(φ)R(ω) and R'(θ)R(θ)ᵀ = [−e]×
    // for each elementary rotation about the axis e: s_ω = −R(κ)R(φ)·e_x = −(first column of
    // M), s_φ = −R(κ)·e_y = −(sκ, cκ, 0), s_κ = −e_z.
    Matrix6<Scalar> N;
    Vector6<Scalar> g;
    to_parameters(M, sk, ck, S.A, S.B, S.C, S.gH, N, g);
    acc.add_normal(N, g, S.vtpv);
    return -1;
  }

  /// vᵀPv at x. Also, being the adjuster's last pass over the points on convergence, records
  /// at x the residuals v = F(x) − Lb [mm] (into the vector given to record_residuals(), if any)
  /// and the index of the first point with Qz ≥ 0, on or behind the camera (first_behind()).
  Scalar vtpv(const Vector& x) const {
    const Trig& t = trig(x);
    const Matrix3<Scalar> M =
        detail::rotation_from_sincos(t.s[0], t.c[0], t.s[1], t.c[1], t.s[2], t.c[2]);
    const Vector3<Scalar> centre = x.template head<3>();
    const auto& io = problem_.interior;
    std::vector<Vector2<Scalar>>* out = residuals_;
    const auto& points = problem_.points;
    const std::size_t n = points.size(), step = step_;
    if (out != nullptr) out->resize(n);
    first_behind_ = -1;
    // Q = M·((X − g) − c), s = −f/Qz, v = (x0 + s·Qx − x, y0 + s·Qy − y), weight·(wx·vx² +
    // wy·vy²): two points at a time (Lanes), the last one of an odd count alone.
    using L = Lanes<Scalar>;
    L sum = L::Zero();
    Scalar last(0);
    std::size_t i = 0;
    if (step < n) {
      const L gX = L::Constant(centroid_(0)), gY = L::Constant(centroid_(1)),
              gZ = L::Constant(centroid_(2));
      const L cX = L::Constant(centre(0)), cY = L::Constant(centre(1)), cZ = L::Constant(centre(2));
      const L mf = L::Constant(-io.f), px = L::Constant(io.x0), py = L::Constant(io.y0);
      const L wx = L::Constant(w_(0)), wy = L::Constant(w_(1));
      for (; i + step < n; i += 2 * step) {
        const auto& p = points[i];
        const auto& q = points[i + step];
        const L dX = (L(p.ground(0), q.ground(0)) - gX) - cX;
        const L dY = (L(p.ground(1), q.ground(1)) - gY) - cY;
        const L dZ = (L(p.ground(2), q.ground(2)) - gZ) - cZ;
        const L Qx = M(0, 0) * dX + M(0, 1) * dY + M(0, 2) * dZ;
        const L Qy = M(1, 0) * dX + M(1, 1) * dY + M(1, 2) * dZ;
        const L Qz = M(2, 0) * dX + M(2, 1) * dY + M(2, 2) * dZ;
        const L s = mf / Qz;
        const L vx = (px + s * Qx) - L(p.image(0), q.image(0));
        const L vy = (py + s * Qy) - L(p.image(1), q.image(1));
        sum += L(p.weight, q.weight) * (wx * vx * vx + wy * vy * vy);
        if (first_behind_ < 0 && !(Qz < Scalar(0)).all())  // Qz ≥ 0 or NaN
          first_behind_ = std::ptrdiff_t(!(Qz(0) < Scalar(0)) ? i : i + step);
        if (out != nullptr) {
          (*out)[i] = Vector2<Scalar>(vx(0), vy(0));
          (*out)[i + step] = Vector2<Scalar>(vx(1), vy(1));
        }
      }
    }
    if (i < n) {
      const auto& p = points[i];
      const Vector3<Scalar> Q = M * (p.ground - centroid_ - centre);
      const Scalar s = -io.f / Q(2);
      const Vector2<Scalar> v(io.x0 + s * Q(0) - p.image(0), io.y0 + s * Q(1) - p.image(1));
      last = p.weight * (w_(0) * v(0) * v(0) + w_(1) * v(1) * v(1));
      if (first_behind_ < 0 && !(Q(2) < Scalar(0))) first_behind_ = std::ptrdiff_t(i);
      if (out != nullptr) (*out)[i] = v;
    }
    return (sum(0) + sum(1)) + last;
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
  /// sin and cos of ω, φ, κ [rad], valid after the first call of trig().
  struct Trig {
    Scalar angle[3] = {Scalar(0), Scalar(0), Scalar(0)};
    Scalar s[3] = {Scalar(0), Scalar(0), Scalar(0)};
    Scalar c[3] = {Scalar(1), Scalar(1), Scalar(1)};
    bool valid = false;
  };

  /// sin and cos of the angles of x. An angle within 2⁻⁷ rad of that of the previous call (the
  /// adjuster's corrections) by the angle-addition formulas, sin(a + δ) = sin a·cos δ + cos a·sin δ
  /// and cos(a + δ) = cos a·cos δ − sin a·sin δ, with sin δ and cos δ from their Taylor series to
  /// δ⁷ and δ⁸ (truncation below 10⁻²⁴·|δ|): a few ulp from std::sin/cos at a fifth of the cost;
  /// any other angle by std::sin/cos. So the model is for one thread at a time.
  const Trig& trig(const Vector& x) const {
    using std::abs;
    using std::cos;
    using std::sin;
    Trig& t = trig_;
    for (int k = 0; k < 3; ++k) {
      const Scalar a = x(3 + k);
      const Scalar d = a - t.angle[k];
      if (t.valid && abs(d) <= Scalar(0.0625)) {
        if (d == Scalar(0)) continue;
        const Scalar d2 = d * d;
        // 1/k! for the odd and the even terms
        const Scalar s3 = Scalar(1) / 6, s5 = Scalar(1) / 120, s7 = Scalar(1) / 5040,
                     s9 = Scalar(1) / 362880;
        const Scalar c2 = Scalar(0.5), c4 = Scalar(1) / 24, c6 = Scalar(1) / 720,
                     c8 = Scalar(1) / 40320, c10 = Scalar(1) / 3628800;
        const Scalar sd = d * (Scalar(1) - d2 * (s3 - d2 * (s5 - d2 * (s7 - d2 * s9))));
        const Scalar cd_minus_1 = -d2 * (c2 - d2 * (c4 - d2 * (c6 - d2 * (c8 - d2 * c10))));
        const Scalar s0 = t.s[k], c0 = t.c[k];
        t.s[k] = s0 + (s0 * cd_minus_1 + c0 * sd);
        t.c[k] = c0 + (c0 * cd_minus_1 - s0 * sd);
      } else {
        t.s[k] = sin(a);
        t.c[k] = cos(a);
      }
      t.angle[k] = a;
    }
    t.valid = true;
    return t;
  }

  const Problem<Scalar>& problem_;
  Vector3<Scalar> centroid_;
  Vector2<Scalar> w_;     // diagonal of P = diag(1/σx², 1/σy²)
  std::size_t step_ = 1;  // every step_-th point (a subsample when > 1)
  std::vector<Vector2<Scalar>>* residuals_ = nullptr;  // not with step_ > 1
  mutable std::ptrdiff_t first_behind_ = -1;
  mutable Trig trig_;  // of the last linearize() or vtpv()
};

/// What one pass over the points finds before the adjustment.
template <typename Scalar>
struct PointScan {
  Vector3<Scalar> centroid = Vector3<Scalar>::Zero();  ///< g [m]
  Scalar spread = Scalar(0);        ///< E2(S)/tr(S)², see Options::collinearity_tolerance
  Scalar image_extent = Scalar(0);  ///< max |(x, y)_i − (x, y)_0| [mm]
  bool finite = true;               ///< every coordinate finite, every weight factor > 0
  /// is_plain(problem): the seed's model (its conditions on the points found in the same pass)
  bool plain = true;
  int weighted_ground = 0;  ///< ground coordinates with σ > 0 (pseudo-observations)
};

/// Centroid g of the ground points, their spread E2(S)/tr(S)² where S = Σ(X − g)(X − g)ᵀ and
/// E2 is the sum of the principal 2×2 minors of S (with λ1 ≥ λ2 ≥ λ3 the eigenvalues of S,
/// λ2/(9·λ1) ≤ E2/tr² ≤ 3·λ2/λ1: about the squared width/length of the cloud, 0 when collinear),
/// the extent of the photo points, and whether everything is finite. One pass, the sums taken
/// relative to the first point (so that UTM-sized coordinates lose no digits).
template <typename Scalar>
PointScan<Scalar> scan_points(const Problem<Scalar>& problem) {
  using std::isfinite;
  using std::isnan;
  using std::sqrt;
  using L = Lanes<Scalar>;
  PointScan<Scalar> out;
  const Vector3<Scalar> origin = problem.points.front().ground;
  const Vector2<Scalar> image0 = problem.points.front().image;
  // The sums two points at a time (sum of d, the upper triangle of S, the largest squared
  // image distance), the per-point conditions one by one.
  L s0 = L::Zero(), s1 = L::Zero(), s2 = L::Zero();
  L S00 = L::Zero(), S01 = L::Zero(), S02 = L::Zero(), S11 = L::Zero(), S12 = L::Zero(),
    S22 = L::Zero(), extent2 = L::Zero();
  bool weights_positive = true;
  bool plain_points = true;
  const bool default_ground_fixed = !(problem.ground_sigma.maxCoeff() > Scalar(0));
  auto conditions = [&](const ControlPoint<Scalar>& p) {
    // isfinite and > 0 (NaN fails the first test, ∞ the second)
    weights_positive =
        weights_positive && p.weight > Scalar(0) && p.weight <= std::numeric_limits<Scalar>::max();
    const bool fixed_ground =
        isnan(p.ground_sigma(0)) ? default_ground_fixed : !(p.ground_sigma.maxCoeff() > Scalar(0));
    plain_points = plain_points && fixed_ground && isnan(p.sigma(0)) && p.rho == Scalar(0);
    if (!fixed_ground)
      out.weighted_ground += int((ground_sigma(problem, p).array() > Scalar(0)).count());
  };
  const auto& points = problem.points;
  const std::size_t n = points.size();
  std::size_t i = 0;
  auto add = [&](const L& dX, const L& dY, const L& dZ, const L& ex, const L& ey) {
    s0 += dX;
    s1 += dY;
    s2 += dZ;
    S00 += dX * dX;
    S01 += dX * dY;
    S02 += dX * dZ;
    S11 += dY * dY;
    S12 += dY * dZ;
    S22 += dZ * dZ;
    extent2 = extent2.max(ex * ex + ey * ey);
  };
  for (; i + 1 < n; i += 2) {
    const auto& p = points[i];
    const auto& q = points[i + 1];
    add(L(p.ground(0), q.ground(0)) - origin(0), L(p.ground(1), q.ground(1)) - origin(1),
        L(p.ground(2), q.ground(2)) - origin(2), L(p.image(0), q.image(0)) - image0(0),
        L(p.image(1), q.image(1)) - image0(1));
    conditions(p);
    conditions(q);
  }
  if (i < n) {  // the last point of an odd count, beside a zero (the first point, d = 0)
    const auto& p = points[i];
    const Vector3<Scalar> d = p.ground - origin;
    const Vector2<Scalar> e = p.image - image0;
    add(L(d(0), Scalar(0)), L(d(1), Scalar(0)), L(d(2), Scalar(0)), L(e(0), Scalar(0)),
        L(e(1), Scalar(0)));
    conditions(p);
  }
  out.plain = plain_points && !problem.interior.distorted() && num_unknowns(problem) == kNumEop &&
              num_priors(problem) == 0;
  const Scalar nn = Scalar(n);
  const Vector3<Scalar> m = Vector3<Scalar>(s0.sum(), s1.sum(), s2.sum()) / nn;
  out.centroid = origin + m;
  Matrix3<Scalar> S;
  S(0, 0) = S00.sum();
  S(0, 1) = S(1, 0) = S01.sum();
  S(0, 2) = S(2, 0) = S02.sum();
  S(1, 1) = S11.sum();
  S(1, 2) = S(2, 1) = S12.sum();
  S(2, 2) = S22.sum();
  S.noalias() -= nn * m * m.transpose();
  const Scalar tr = S.trace();
  const Scalar e2 = S(0, 0) * S(1, 1) - S(0, 1) * S(0, 1) + S(0, 0) * S(2, 2) - S(0, 2) * S(0, 2) +
                    S(1, 1) * S(2, 2) - S(1, 2) * S(1, 2);
  out.spread = tr > Scalar(0) ? e2 / (tr * tr) : Scalar(0);
  // max of NaN is unspecified for Eigen arrays: a NaN anywhere makes the sum of squares NaN
  const Scalar ext2 = isfinite(extent2.sum()) ? extent2.maxCoeff() : extent2.sum();
  out.image_extent = sqrt(ext2);
  out.finite = weights_positive && isfinite(ext2) && isfinite(S.sum()) &&
               out.centroid.allFinite() && image0.allFinite();
  return out;
}

inline std::string format_number(double v, const char* fmt = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

/// The fields that follow from the problem alone: counts, redundancy, unit weights (the
/// weighted ground coordinates, one parameter and one pseudo-observation each, from the scan).
template <typename Scalar>
void describe_problem(const Problem<Scalar>& problem, const PointScan<Scalar>& scan,
                      Solution<Scalar>& out) {
  out.relative_precision = !problem.sigma_given;
  out.num_points = static_cast<int>(problem.points.size());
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

/// The checks before any adjustment; fills *scan. Makes no heap allocation when it passes.
template <typename Scalar>
ProblemCheck check_problem(const Problem<Scalar>& problem, const Options<Scalar>& options,
                           PointScan<Scalar>* scan) {
  ProblemCheck c;
  auto fail = [&c](Status status, Validation v) {
    c.status = status;
    c.validation = std::move(v);
    return c;
  };
  Validation settings = validate_settings(problem);
  if (!settings.ok)
    return fail(
        problem.points.size() < 3 || 2 * problem.points.size() + std::size_t(num_priors(problem)) <
                                         std::size_t(num_unknowns(problem))
            ? Status::too_few_points
            : Status::invalid_input,
        std::move(settings));
  *scan = scan_points(problem);
  if (!scan->plain) {
    Validation v = validate(problem);
    if (!v.ok) return fail(Status::invalid_input, std::move(v));
  }
  if (!scan->finite) {
    Validation v = validate(problem);  // name the point
    if (!v.ok) return fail(Status::invalid_input, std::move(v));
    Validation overflow;
    overflow.message = "the coordinates are too large: their sums overflow";
    return fail(Status::numerical_failure, std::move(overflow));
  }
  if (!(scan->spread > options.collinearity_tolerance)) {
    Validation v;
    v.message =
        "the ground points are collinear (or coincide): the rotation about their line is not "
        "determined; add a control point off the line";
    return fail(Status::collinear_points, std::move(v));
  }
  if (!(scan->image_extent > options.coincidence_tolerance * problem.interior.f)) {
    Validation v;
    v.message = "all photo points are at one place (within " +
                format_number(double(scan->image_extent)) +
                " mm): they determine no orientation; check the photo coordinates";
    return fail(Status::coincident_image_points, std::move(v));
  }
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

/// True when a usable adjustment fits so poorly that solve() tries the closed-form start too:
/// vᵀPv > Options::fallback_vtpv_factor·χ²(r; 0.999) (the quantile is computed only when vᵀPv
/// exceeds factor·r at all, as χ²(r; 0.999) > r).
template <typename Scalar>
bool poor_fit(const Options<Scalar>& options, const Solution<Scalar>& s) {
  const int r = s.precision.redundancy;
  return s.usable() && r > 0 && s.precision.vtpv > options.fallback_vtpv_factor * r &&
         s.precision.vtpv > options.fallback_vtpv_factor * stats::chi2_quantile(0.999, r);
}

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

/// The status and message of an adjustment from its Gauss–Newton summary.
template <typename Scalar, class Model, class Summary>
void conclude(const Problem<Scalar>& problem, const Options<Scalar>& options, const Model& model,
              const Summary& gn, Report<Scalar>& report) {
  report.point = -1;
  report.iterations = gn.iterations;
  auto last_correction = [&]() {
    if (report.history.empty()) return std::string();
    const auto& dx = report.history.back().correction;
    return "; the last correction was " +
           detail::format_number(double(dx.template head<3>().cwiseAbs().maxCoeff())) + " m and " +
           detail::format_number(double(dx.template tail<3>().cwiseAbs().maxCoeff())) + " rad";
  };
  switch (gn.status) {
    case GaussNewtonStatus::converged: {
      std::ptrdiff_t behind = -1;
      report.status = converged_status(options, model, gn, &behind);
      if (report.status == Status::point_behind_camera) {
        report.point = behind;
        report.message = describe_point(problem.points[std::size_t(behind)]) +
                         " is behind the camera at the solution (Qz ≥ 0): check the "
                         "approximation, the sign of f and the point's identification";
      } else if (report.status == Status::ill_conditioned) {
        report.message =
            "converged, but the normal matrix is ill-conditioned (condition number " +
            detail::format_number(1.0 / double(gn.rcond), "%.3g") +
            "): the camera is on or near the danger cylinder (the circular cylinder through "
            "the control points with its axis perpendicular to their plane), where the "
            "resection is indeterminate; use other or more control points";
      } else {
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
          "the normal matrix is singular (reciprocal condition number " +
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

/// The seed's model (is_plain()): fixed-size Gauss–Newton, no heap allocation. Fills the
/// estimate, precision, iterations and rcond of `out` and returns the adjuster's summary (the
/// caller concludes the status); the model records the residuals where it was asked to
/// (ResectionModel::record_residuals()), and the corrections go into *history (when not null
/// and Options::store_history). With many points (Options::subsample_min_points) the first
/// iterations run on a subsample.
template <typename Scalar>
GaussNewtonSummary<Scalar, kNumEop> adjust_plain(
    const Problem<Scalar>& problem, const PointScan<Scalar>& scan,
    const ExteriorOrientation<Scalar>& approximation, const Options<Scalar>& options,
    Solution<Scalar>& out, ResectionModel<Scalar>& model,
    std::vector<GaussNewtonIteration<Scalar, kNumEop>>* history) {
  const Vector3<Scalar> g = scan.centroid;
  Vector6<Scalar> x0 = approximation.to_vector();
  x0.template head<3>() -= g;
  Vector6<Scalar> tol;
  tol << Vector3<Scalar>::Constant(options.position_tolerance),
      Vector3<Scalar>::Constant(options.angle_tolerance);
  GaussNewtonOptions<Scalar> gno = options.gauss_newton;
  gno.record_history = options.store_history && history != nullptr;
  const std::size_t n = problem.points.size();
  if (options.subsample_min_points > 0 && options.subsample_size > 0 &&
      n >= std::size_t(options.subsample_min_points)) {
    // The subsample's start: only a converged, well-conditioned subsample answer replaces x0
    // (anything else, and the full adjustment starts from the approximation as given).
    const std::size_t step = n / std::size_t(options.subsample_size);
    ResectionModel<Scalar> sub(problem, g, step);
    GaussNewtonOptions<Scalar> so = gno;
    so.record_history = false;
    const auto gs = gauss_newton(sub, x0, tol, so);
    std::ptrdiff_t behind = -1;
    if (gs.status == GaussNewtonStatus::converged &&
        converged_status(options, sub, gs, &behind) == Status::converged)
      x0 = gs.x;
  }
  auto gn = gauss_newton(model, x0, tol, gno);
  if (history != nullptr) *history = std::move(gn.history);
  Vector6<Scalar> x = gn.x;
  x.template head<3>() += g;
  for (int i = kOmega; i <= kKappa; ++i) x(i) = wrap_angle(x(i));  // the same M, in (−π, π]
  out.estimate = ExteriorOrientation<Scalar>::from_vector(x);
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
  ResectionModel<Scalar> model(problem, scan.centroid);
  model.record_residuals(options.store_residuals ? &report.residuals : nullptr);
  const auto gn = adjust_plain(problem, scan, approximation, options, report, model,
                               options.store_history ? &report.history : nullptr);
  conclude(problem, options, model, gn, report);
}

/// Largest distance of a photo point from the principal point [mm].
template <typename Scalar>
Scalar image_radius(const Problem<Scalar>& problem) {
  Scalar r(0);
  for (const auto& p : problem.points) {
    const Scalar d = (p.image - Vector2<Scalar>(problem.interior.x0, problem.interior.y0)).norm();
    r = d > r ? d : r;
  }
  return r;
}

/// Everything else (general_model.hpp): dynamic-size Gauss–Newton with the ground points
/// eliminated, then the interior orientation, the ground points and the priors of the report.
template <typename Scalar>
void adjust_general(const Problem<Scalar>& problem, const PointScan<Scalar>& scan,
                    const ExteriorOrientation<Scalar>& approximation,
                    const Options<Scalar>& options, Report<Scalar>& report) {
  using std::abs;
  using std::sqrt;
  const Vector3<Scalar> g = scan.centroid;
  VectorTheta<Scalar> theta0;
  theta0 << approximation.to_vector(), problem.interior.to_vector();
  theta0.template head<3>() -= g;
  GeneralModel<Scalar> model(problem, g, theta0, options.position_tolerance);
  model.record_residuals(options.store_residuals ? &report.residuals : nullptr);
  const ParameterLayout& layout = model.layout();
  const int u = layout.size();
  // Tolerances: m, rad, and the photo-coordinate effect of the interior parameters.
  const Scalar r = image_radius(problem) + Scalar(1e-3);
  const Scalar effect[kNumIop] = {Scalar(1),
                                  Scalar(1),
                                  Scalar(1),
                                  r * r * r,
                                  r * r * r * r * r,
                                  r * r * r * r * r * r * r,
                                  Scalar(3) * r * r,
                                  Scalar(3) * r * r,
                                  r,
                                  r};
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> tol(u);
  for (int j = 0; j < u; ++j) {
    const int k = layout.theta[std::size_t(j)];
    tol(j) = k < 3         ? options.position_tolerance
             : k < kNumEop ? options.angle_tolerance
                           : options.interior_tolerance / effect[k - kNumEop];
  }
  auto gn = gauss_newton(model, model.initial(), tol, options.gauss_newton);
  report.history.clear();
  for (const auto& it : gn.history) {
    GaussNewtonIteration<Scalar, kNumEop> h;
    h.number = it.number;
    h.correction.setZero();
    for (int j = 0; j < u; ++j)
      if (layout.theta[std::size_t(j)] < kNumEop)
        h.correction(layout.theta[std::size_t(j)]) = it.correction(j);
    h.vtpv_before = it.vtpv_before;
    h.vtpv_after = it.vtpv_after;
    report.history.push_back(h);
  }
  VectorTheta<Scalar> t = model.theta(gn.x);
  Vector6<Scalar> x = t.template head<kNumEop>();
  x.template head<3>() += g;
  for (int i = kOmega; i <= kKappa; ++i) x(i) = wrap_angle(x(i));
  report.estimate = ExteriorOrientation<Scalar>::from_vector(x);
  report.interior = InteriorOrientation<Scalar>::from_vector(t.template tail<kNumIop>());
  report.rcond = gn.rcond;
  report.parameter_index = layout.theta;
  report.parameters =
      compute_precision<Scalar, Eigen::Dynamic>(gn.inverse, gn.vtpv, report.precision.redundancy);
  exterior_precision(report);
  conclude(problem, options, model, gn, report);

  const bool self_calibration = layout.size() > 0 && layout.theta.back() >= kNumEop;
  if (self_calibration && gn.status == GaussNewtonStatus::singular) {
    // Name the parameter that depends on the others, and its closest partner.
    const Eigen::Index j = gn.failed_parameter;
    const auto& N = gn.normal_matrix;
    if (j >= 0 && j < u && N.allFinite()) {
      Eigen::Index partner = -1;
      Scalar best(-1);
      for (Eigen::Index k = 0; k < u; ++k) {
        if (k == j) continue;
        const Scalar c = abs(N(j, k)) / sqrt(N(j, j) * N(k, k));
        if (c > best) best = c, partner = k;
      }
      if (partner >= 0) {
        report.status = Status::undetermined_parameters;
        report.message =
            std::string("self-calibration refused: ") +
            theta_name(layout.theta[std::size_t(std::min(j, partner))]) + " and " +
            theta_name(layout.theta[std::size_t(std::max(j, partner))]) +
            " cannot be separated by this geometry (the normal matrix is singular; their design "
            "columns correlate at " +
            format_number(double(best), "%.6f") +
            "); for example, f and Z0 are one for flat ground seen vertically: fix one of "
            "them, or add control points at other depths or an oblique view";
      }
    }
  } else if (self_calibration && report.usable()) {
    Scalar worst(0);
    int wa = -1, wb = -1;
    for (int a = 0; a < u; ++a)
      for (int b = a + 1; b < u; ++b) {
        if (layout.theta[std::size_t(b)] < kNumEop) continue;  // an interior parameter in it
        const Scalar c = abs(report.parameters.correlation(a, b));
        if (c > worst) worst = c, wa = a, wb = b;
      }
    if (wa >= 0 && worst > options.max_iop_correlation) {
      report.status = Status::undetermined_parameters;
      report.message =
          std::string("self-calibration refused: ") + theta_name(layout.theta[std::size_t(wa)]) +
          " and " + theta_name(layout.theta[std::size_t(wb)]) + " correlate at ρ = " +
          format_number(double(report.parameters.correlation(wa, wb)), "%.6f") + " (limit " +
          format_number(double(options.max_iop_correlation), "%g") +
          "): the geometry cannot tell them apart; fix one of them, or add control points at "
          "other depths or an oblique view";
    }
  }

  // Weighted ground points: adjusted coordinates, residuals and std devs
  // (Q_GG = N_GG⁻¹ + K·Q_xx·Kᵀ from the last linearisation).
  report.ground.clear();
  for (std::size_t i = 0; i < problem.points.size(); ++i) {
    if (!model.weighted_ground(i)) continue;
    GroundResult<Scalar> gr;
    gr.index = i;
    gr.adjusted = model.ground(i) + g;
    gr.residual = gr.adjusted - problem.points[i].ground;
    if (report.parameters.covariance_apriori.allFinite()) {
      const auto K = model.K(i);
      const Matrix3<Scalar> Qgg =
          model.Ngg_inv(i) +
          K.lazyProduct(report.parameters.covariance_apriori).lazyProduct(K.transpose());
      const Vector3<Scalar> s = ground_sigma(problem, problem.points[i]);
      Vector3<Scalar> q = Qgg.diagonal();
      for (int c = 0; c < 3; ++c) q(c) = s(c) > Scalar(0) ? q(c) : Scalar(0);
      gr.std_dev_apriori = q.cwiseSqrt();
      gr.std_dev = (q * report.parameters.sigma0_squared).cwiseSqrt();
    }
    report.ground.push_back(gr);
  }
  for (int j = 0; j < kNumEop; ++j)
    if (has_prior(problem, j)) report.prior_residuals(j) = model.prior_residual(t, j);
}

/// The adjustment from one start, after precheck(): Gauss–Newton, precision, status, check
/// points.
/// A singular or ill-conditioned end of an adjustment with φ within gimbal_lock_tolerance of ±90°
/// becomes gimbal_lock (see Status), with a message saying why and what to do.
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

template <typename Scalar>
void adjust_from(const Problem<Scalar>& problem, const PointScan<Scalar>& scan,
                 const ExteriorOrientation<Scalar>& approximation, const Options<Scalar>& options,
                 Report<Scalar>& report) {
  describe_problem(problem, scan, report);
  report.approximation = approximation;
  if (scan.plain) {
    adjust_plain(problem, scan, approximation, options, report);
    report.parameter_index = {kX0, kY0, kZ0, kOmega, kPhi, kKappa};
    report.parameters = report.precision;
  } else {
    adjust_general(problem, scan, approximation, options, report);
  }
  mark_gimbal_lock(options, report);
  evaluate_check_points(problem, scan.centroid, report);
}

/// Scale of the scene [m] (for comparing poses): the largest distance from the first point.
template <typename Scalar>
Scalar scene_scale(const Problem<Scalar>& problem) {
  Scalar s(0);
  for (const auto& p : problem.points) {
    const Scalar d = (p.ground - problem.points.front().ground).norm();
    s = d > s ? d : s;
  }
  return s;
}

/// True when two adjusted orientations are the same minimum.
template <typename Scalar>
bool same_minimum(const ExteriorOrientation<Scalar>& a, const ExteriorOrientation<Scalar>& b,
                  Scalar scale) {
  const Matrix3<Scalar> Ra = rotation_matrix(a.omega, a.phi, a.kappa);
  const Matrix3<Scalar> Rb = rotation_matrix(b.omega, b.phi, b.kappa);
  return (a.position - b.position).norm() <= Scalar(1e-6) * (scale + Scalar(1)) &&
         (Ra - Rb).norm() <= Scalar(1e-8);
}

/// "Plausibility" of an exact 3-point solution: |cos| of the angle between the optical axis (z
/// of the image frame) and the normal of the plane of the first three ground points; 1 = the
/// image plane parallel to theirs (a vertical aerial image of level ground, a façade taken
/// square on), the geometry of most photographs.
template <typename Lazy = void>  // a template only so that it is compiled where it is called
double plausibility(const Problem<double>& problem, const ExteriorOrientation<double>& eo) {
  const Eigen::Matrix3d M = rotation_matrix(eo.omega, eo.phi, eo.kappa);
  const auto& P = problem.points;
  const Eigen::Vector3d normal = (P[1].ground - P[0].ground).cross(P[2].ground - P[0].ground);
  return std::abs((M * normal.normalized()).z());
}

/// Adjusts from every distinct closed-form hypothesis (few points only) and keeps the distinct
/// usable minima whose vᵀPv is within Options::alternative_vtpv_ratio of the best, best first,
/// as `alternatives` of `report` (which becomes the best of them).
template <typename Lazy = void>  // a template only so that it is compiled where it is called
void search_alternatives(const Problem<double>& problem, const PointScan<double>& scan,
                         const ClosedFormResult& cf, const Options<double>& options,
                         Report<double>& report, const ExteriorOrientation<double>* nearest_to) {
  const double scale = scene_scale(problem);
  std::vector<Report<double>> minima;
  if (report.usable()) minima.push_back(report);
  for (const auto& h : cf.kept) {
    // Hypotheses that fit less than half as many points as the best are not near a minimum.
    if (2 * h.inliers < cf.kept.front().inliers) continue;
    Report<double> r;
    adjust_from(problem, scan, h.pose, options, r);
    if (!r.usable()) continue;
    bool known = false;
    for (const auto& m : minima) known = known || same_minimum(m.estimate, r.estimate, scale);
    if (!known) minima.push_back(std::move(r));
  }
  if (minima.empty()) return;
  // The main answer: nearest the approximation (when given, for exact solutions), else the
  // smallest vᵀPv, and among exact ones (redundancy 0) the most plausible.
  auto key = [&](const Report<double>& r) {
    if (nearest_to != nullptr && r.precision.redundancy == 0)
      return (r.estimate.to_vector() - nearest_to->to_vector()).head<3>().norm() / (scale + 1) +
             (rotation_matrix(r.estimate.omega, r.estimate.phi, r.estimate.kappa) -
              rotation_matrix(nearest_to->omega, nearest_to->phi, nearest_to->kappa))
                 .norm();
    if (r.precision.redundancy == 0) return -plausibility(problem, r.estimate);
    return r.precision.vtpv;
  };
  std::sort(minima.begin(), minima.end(),
            [&](const Report<double>& a, const Report<double>& b) { return key(a) < key(b); });
  const auto source = report.approximation_source;
  auto notes = report.notes;
  report = minima.front();
  report.approximation_source = source;
  report.notes = notes;
  const double best = std::max(report.precision.vtpv, 1e-12 * double(report.num_observations));
  report.alternatives.clear();
  for (std::size_t i = 1; i < minima.size(); ++i)
    if (report.precision.redundancy == 0 ||
        minima[i].precision.vtpv <= options.alternative_vtpv_ratio * best)
      report.alternatives.push_back({minima[i].estimate, minima[i].precision.vtpv});
  if (!report.alternatives.empty() && report.precision.redundancy > 0)
    report.notes.push_back(
        "ambiguous: " + std::to_string(report.alternatives.size()) +
        " other minimum(s) with vᵀPv within a factor " +
        format_number(double(options.alternative_vtpv_ratio), "%g") +
        " of the best (listed as alternatives); few points, or nearly planar ones, allow "
        "more than one orientation");
  else if (!report.alternatives.empty())
    report.notes.push_back(std::to_string(report.alternatives.size()) +
                           " other exact solution(s) of the three points (listed as "
                           "alternatives)");
}

}  // namespace detail

/// Space resection of one image from an approximation (X0 Y0 Z0 [m] in the ground frame, ω φ κ
/// [rad]): Gauss–Newton on the collinearity equations, and the precision of the result. When the
/// adjustment from the approximation fails (diverges, does not converge, ends with points behind
/// the camera or fails numerically) or ends far from fitting (vᵀPv/σ0² above the χ²(r; 0.999)
/// bound times Options::fallback_vtpv_factor), the closed-form start is tried as well and the
/// better minimum kept (approximation_source = closed_form_after_given_failed). Never throws on
/// bad data.
template <typename Scalar>
Report<Scalar> solve(const Problem<Scalar>& problem,
                     const ExteriorOrientation<Scalar>& approximation,
                     const Options<Scalar>& options = {}) {
  Report<Scalar> report;
  detail::PointScan<Scalar> scan;
  if (!detail::precheck(problem, options, report, &scan)) return report;
  if (!approximation.to_vector().allFinite()) {
    report.status = Status::invalid_input;
    report.message = "the approximation has a value that is not a finite number";
    return report;
  }
  report.approximation_source = ApproximationSource::given;
  detail::adjust_from(problem, scan, approximation, options, report);
  if constexpr (std::is_same<Scalar, double>::value) {
    const int r = report.precision.redundancy;
    // Singular at the approximation itself, or ill-conditioned at convergence, is a diagnostic
    // of the geometry there (kept); singular on the way is a failure of the start.
    const bool diagnostic =
        report.status == Status::ill_conditioned || report.status == Status::gimbal_lock ||
        (report.status == Status::singular_normal_matrix && report.iterations == 0);
    const bool failed = !report.usable() && !diagnostic;
    const bool poor_fit = detail::poor_fit(options, report);
    bool any_fixed = false;  // a fixed parameter holds the given approximation: no other start
    for (bool f : problem.fixed) any_fixed = any_fixed || f;
    if (options.closed_form_fallback && !any_fixed && (failed || poor_fit || r == 0)) {
      const ClosedFormResult cf = closed_form_start(problem, options.closed_form);
      if (cf.ok) {
        Report<double> given = report;
        Report<double> alt;
        detail::adjust_from(problem, scan, cf.best.pose, options, alt);
        const bool better =
            alt.usable() &&
            (!given.usable() || alt.precision.vtpv < given.precision.vtpv * (1 - 1e-9));
        if (r == 0 && (report.usable() || failed)) {
          detail::search_alternatives(problem, scan, cf, options, report, &approximation);
        } else if (r == 0) {
          // The given start ended at a diagnostic (singular, ill-conditioned): keep it, and list
          // the usable exact solutions as alternatives.
          Report<double> others = alt;
          others.approximation_source = ApproximationSource::closed_form;
          detail::search_alternatives(problem, scan, cf, options, others, &approximation);
          if (others.usable())
            report.alternatives.push_back({others.estimate, others.precision.vtpv});
          for (const auto& a : others.alternatives) report.alternatives.push_back(a);
        } else if (better) {
          report = std::move(alt);
          report.approximation_source = ApproximationSource::closed_form_after_given_failed;
          report.notes.push_back(
              "the adjustment from the given approximation " +
              std::string(given.usable() ? "ended at vᵀPv = " +
                                               detail::format_number(double(given.precision.vtpv))
                                         : std::string("failed (") + given.message + ")") +
              "; the closed-form start was used instead");
        }
      }
    }
  }
  return report;
}

/// Space resection without an approximation: the closed-form start (closed_form.hpp), then
/// Gauss–Newton; with few points (Options::alternatives_max_points) every distinct closed-form
/// hypothesis is adjusted too, and the other minima within Options::alternative_vtpv_ratio of the
/// best are listed as `alternatives` (for exactly 3 points: the other exact solutions).
template <typename Lazy = void>  // a template only so that it is compiled where it is called
Report<double> solve(const Problem<double>& problem, const Options<double>& options = {}) {
  Report<double> report;
  detail::PointScan<double> scan;
  if (!detail::precheck(problem, options, report, &scan)) return report;
  for (int j = 0; j < kNumEop; ++j)
    if (problem.fixed[std::size_t(j)]) {
      report.status = Status::invalid_input;
      report.message = std::string("the parameter ") + eop_names[std::size_t(j)] +
                       " is fixed, which holds it at the approximation: give one";
      return report;
    }
  if (problem.prior.allFinite() && problem.prior_sigma.allFinite()) {
    // A complete prior (GNSS/IMU) is the approximation.
    report = solve(problem, ExteriorOrientation<double>::from_vector(problem.prior), options);
    if (report.approximation_source == ApproximationSource::given)
      report.approximation_source = ApproximationSource::prior;
    return report;
  }
  const ClosedFormResult cf = closed_form_start(problem, options.closed_form);
  report.approximation_source = ApproximationSource::closed_form;
  if (cf.kept.empty()) {
    report.status = Status::no_solution;
    report.message =
        "no triple of points has a P3P solution: check the photo coordinates, f and the point "
        "identification";
    return report;
  }
  if (!cf.ok) {
    // No hypothesis is confirmed by a point beyond its triple (few points, weak geometry): let
    // the adjustment decide among the hypotheses.
    report.status = Status::no_solution;
    report.message =
        "no closed-form start is confirmed by a fourth point within the inlier threshold, and "
        "no adjustment from the candidates converged: check the photo coordinates, f and the "
        "point identification";
    detail::search_alternatives(problem, scan, cf, options, report, nullptr);
    if (report.usable())
      report.notes.push_back(
          "the closed-form start was not confirmed by a fourth point within the inlier "
          "threshold; the adjustment from the best candidate converged");
    return report;
  }
  detail::adjust_from(problem, scan, cf.best.pose, options, report);
  if (int(problem.points.size()) <= options.alternatives_max_points || !report.usable())
    detail::search_alternatives(problem, scan, cf, options, report, nullptr);
  return report;
}

}  // namespace resection
