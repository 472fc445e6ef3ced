#pragma once
/// \file quality.hpp
/// Quality control of one adjustment: the global test of the variance factor, the redundancy
/// numbers, Baarda's w-test (or Pope's τ-test), internal and external reliability, and flags for
/// high correlations.
///
/// Per point i (2 observations, weight P_i = σ0²·Σ_i⁻¹, design block A_i = ∂F_i/∂x at the
/// estimate, Q = N⁻¹, σ0 = 1), never as a 2n×2n matrix:
///   Qvv_i = Σ_i/σ0² − A_i·Q·A_iᵀ                (2×2 block of the residuals' cofactor matrix)
///   r_ik  = (Qvv_i·P_i)_kk                        (redundancy numbers; Σ r = n − u)
///   w_ik  = v_ik / (σ0·√(Qvv_i)_kk)               (Baarda; standard normal under H0)
///   τ_ik  = v_ik / (σ̂0·√(Qvv_i)_kk)              (Pope; τ-distributed with r degrees of freedom)
///   ∇_ik  = δ0·σ_ik/√r_ik                         (minimal detectable bias, internal reliability)
///   ∇x_ik = Q·A_iᵀ·P_i·e_k·∇_ik                   (its effect on the parameters, external)
/// Global test: vᵀPv/σ0² ~ χ²(n − u) under H0; passed when χ²(r; α/2) ≤ vᵀPv/σ0² ≤ χ²(r; 1 − α/2).
/// With weighted ground points A_i·Q·A_iᵀ includes their eliminated block (general_model.hpp):
/// Qvv_i = Σ_i − B_i·Q·B_iᵀ − J_G·N_GG⁻¹·J_Gᵀ with B_i = J_x − J_G·K_i.
/// Priors (m of them, residuals v_p, a-priori Σ_p): T = v_pᵀ·(Σ_p − Q_pp)⁻¹·v_p ~ χ²(m) under H0 —
/// the increase of vᵀPv that the priors cause over the image-only adjustment (the misclosure of
/// the prior with the image data, tested); passed when T ≤ χ²(m; 1 − α); per prior
/// w_j = v_j/√(Σ_p − Q_pp)_jj.
/// Baarda, A testing procedure for use in geodetic networks (1968); Pope, The statistics of
/// residuals and the detection of outliers (1976); Förstner (1987).

#include <Eigen/Core>
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "collinearity.hpp"
#include "detail/not_computed.hpp"
#include "general_model.hpp"
#include "observations.hpp"
#include "orientation.hpp"
#include "solve.hpp"
#include "statistics.hpp"

namespace resection {

/// Levels of the tests; every field has a default.
template <typename Scalar = double>
struct QualityOptions {
  /// Two-sided level of the global test: passed when χ²(r; α/2) ≤ vᵀPv/σ0² ≤ χ²(r; 1 − α/2).
  Scalar alpha = Scalar(0.05);
  /// Two-sided level of each observation's test: |w| > z(1 − α0/2) (3.29 for 0.001) flags it.
  Scalar alpha0 = Scalar(0.001);
  /// Power of the w-test against the minimal detectable bias: δ0 = z(1 − α0/2) + z(β).
  Scalar beta = Scalar(0.80);
  /// Flag with Pope's τ = v/(σ̂0·√Qvv) against τ_crit(r, α0) instead of Baarda's w.
  bool tau_test = false;
  /// Correlations with |ρ| above this are flagged.
  Scalar correlation_limit = Scalar(0.9);
};

/// The global test of the variance factor.
template <typename Scalar = double>
struct GlobalTest {
  Scalar statistic = detail::not_computed<Scalar>();  ///< vᵀPv/σ0² (σ0 = 1)
  int dof = 0;                                        ///< redundancy n − u
  Scalar lower = detail::not_computed<Scalar>();      ///< χ²(dof; α/2)
  Scalar upper = detail::not_computed<Scalar>();      ///< χ²(dof; 1 − α/2)
  Scalar alpha = detail::not_computed<Scalar>();      ///< two-sided level
  bool defined = false;                               ///< false when dof = 0: nothing to test
  bool passed = false;                                ///< lower ≤ statistic ≤ upper
};

/// Statistics of one point's two observations (x, y). NaN until computed.
template <typename Scalar = double>
struct PointQuality {
  Vector2<Scalar> redundancy = detail::not_computed<Vector2<Scalar>>();  ///< r_x, r_y ∈ [0, 1]
  Vector2<Scalar> w = detail::not_computed<Vector2<Scalar>>();           ///< Baarda's w
  Vector2<Scalar> tau = detail::not_computed<Vector2<Scalar>>();  ///< Pope's τ (NaN if r = 0)
  Vector2<Scalar> mdb = detail::not_computed<Vector2<Scalar>>();  ///< ∇x, ∇y [mm]
  /// Effect of an undetected ∇ in x (column 0) and in y (column 1) on X0 Y0 Z0 [m], ω φ κ [rad].
  Eigen::Matrix<Scalar, 6, 2> external = detail::not_computed<Eigen::Matrix<Scalar, 6, 2>>();
  /// Largest effect in units of the parameters' a-priori std devs: max_jk |external_jk|/σ_j.
  Scalar external_max = detail::not_computed<Scalar>();
  bool flagged = false;  ///< |w| (or |τ|) of x or y beyond the critical value
};

/// Whether the priors on the exterior orientation agree with the image data.
template <typename Scalar = double>
struct PriorTest {
  bool defined = false;                               ///< priors given and Σ_p − Q_pp invertible
  int dof = 0;                                        ///< number of priors m
  Scalar statistic = detail::not_computed<Scalar>();  ///< T = v_pᵀ·(Σ_p − Q_pp)⁻¹·v_p
  Scalar critical = detail::not_computed<Scalar>();   ///< χ²(m; 1 − α)
  bool passed = false;                                ///< T ≤ critical
  /// w_j = v_j/√(Σ_p − Q_pp)_jj per prior (EopIndex order; NaN without a prior).
  Vector6<Scalar> w = Vector6<Scalar>::Constant(std::numeric_limits<Scalar>::quiet_NaN());
};

/// A pair of parameters whose correlation is beyond QualityOptions::correlation_limit.
template <typename Scalar = double>
struct CorrelationFlag {
  int i = 0, j = 0;  ///< parameter indices in θ (EopIndex, then kNumEop + IopIndex), i < j
  Scalar rho = detail::not_computed<Scalar>();  ///< the correlation
  std::string why;                              ///< a sentence on why it occurs
};

/// Quality control of one adjustment; `computed` is false when the adjustment was not usable.
template <typename Scalar = double>
struct Quality {
  bool computed = false;
  GlobalTest<Scalar> global;
  std::vector<PointQuality<Scalar>> points;          ///< in the order of the problem's points
  bool tau_test = false;                             ///< the flags use τ (else w)
  Scalar critical = detail::not_computed<Scalar>();  ///< z(1 − α0/2), or τ_crit(r, α0)
  Scalar delta0 = detail::not_computed<Scalar>();    ///< z(1 − α0/2) + z(β)
  Scalar alpha0 = detail::not_computed<Scalar>();
  Scalar beta = detail::not_computed<Scalar>();
  /// The largest |test statistic|: point index (−1 if none), coordinate (0 = x, 1 = y), value.
  std::ptrdiff_t worst_point = -1;
  int worst_coordinate = 0;
  Scalar worst_statistic = detail::not_computed<Scalar>();
  std::vector<CorrelationFlag<Scalar>> high_correlations;
  PriorTest<Scalar> prior;  ///< the test of the priors (defined only when there are some)
  std::string message;      ///< why it was not computed, when it was not
};

namespace detail {

/// Why two exterior-orientation parameters correlate strongly, in a sentence.
inline std::string correlation_reason(int i, int j) {
  if (j >= kNumEop)
    return i >= kNumEop ? "interior-orientation parameters with similar image effects; more "
                          "points towards the corners of the image, or more images, separate "
                          "them"
                        : "the interior and exterior orientation compensate each other in this "
                          "geometry; points at more depths, or an oblique view, separate them";
  if ((i == kX0 && j == kPhi) || (i == kY0 && j == kOmega))
    return std::string("in a near-vertical image a shift of the projection centre along ") +
           (i == kX0 ? "X moves the image almost as a rotation phi about Y"
                     : "Y moves the "
                       "image almost as a "
                       "rotation omega "
                       "about X") +
           " does; only the height differences of the control points and the angular extent of "
           "the image tell them apart";
  if (j == kKappa || i == kZ0 || j == kZ0)
    return "the control points cover too small a part of the image, or too narrow a depth "
           "range, to separate these parameters";
  return "the geometry of the control points separates these parameters poorly";
}

}  // namespace detail

/// The quality control of a usable adjustment `report` of `problem` (with its residuals stored).
template <typename Scalar>
Quality<Scalar> assess(const Problem<Scalar>& problem, const Report<Scalar>& report,
                       const QualityOptions<Scalar>& options = {}) {
  using std::abs;
  using std::sqrt;
  Quality<Scalar> q;
  q.tau_test = options.tau_test;
  q.alpha0 = options.alpha0;
  q.beta = options.beta;
  if (!report.usable() || report.residuals.size() != problem.points.size()) {
    q.message = report.usable() ? "the residuals were not stored (Options::store_residuals)"
                                : "the adjustment is not usable: " + report.message;
    return q;
  }
  const auto& prec = report.precision;
  const int dof = prec.redundancy;
  const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();

  // Global test.
  q.global.dof = dof;
  q.global.alpha = options.alpha;
  q.global.statistic = prec.vtpv;  // / σ0², σ0 = 1
  if (dof > 0) {
    q.global.defined = true;
    q.global.lower = Scalar(stats::chi2_quantile(double(options.alpha) / 2, dof));
    q.global.upper = Scalar(stats::chi2_quantile(1 - double(options.alpha) / 2, dof));
    q.global.passed = q.global.lower <= q.global.statistic && q.global.statistic <= q.global.upper;
  }
  q.delta0 = Scalar(stats::baarda_delta0(double(options.alpha0), double(options.beta)));
  q.critical = options.tau_test ? Scalar(stats::tau_critical(dof, double(options.alpha0)))
                                : Scalar(stats::normal_quantile(1 - double(options.alpha0) / 2));
  const Scalar sigma0_hat = dof > 0 ? sqrt(prec.sigma0_squared) : nan;

  // Per point, with the design at the estimate (reduced to the first point, to keep digits).
  const auto& all = report.parameters;
  const auto& idx = report.parameter_index;
  const int u = int(idx.size());
  const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& Q = all.covariance_apriori;
  const Vector3<Scalar> origin = problem.points.front().ground;
  VectorTheta<Scalar> theta;
  theta << report.estimate.to_vector(), report.interior.to_vector();
  theta.template head<3>() -= origin;
  // The seed's model: the same quantities with fixed-size matrices (B = the 2×6 collinearity
  // Jacobian, Σ_i = diag(σx², σy²)/weight_i, no ground term), no heap allocation per point.
  const bool fixed_size = u == kNumEop && report.ground.empty() && is_plain(problem);
  // The general model (its design blocks), built on the problem only when needed (the model
  // keeps a reference: `none` lives as long as it).
  const Problem<Scalar> none;
  detail::GeneralModel<Scalar> model(fixed_size ? none : problem, origin, theta, Scalar(0));
  if (!fixed_size)
    for (const auto& g : report.ground) model.set_ground(g.index, g.adjusted - origin);
  const Matrix6<Scalar> Q6 = fixed_size ? Matrix6<Scalar>(Q) : Matrix6<Scalar>::Zero();
  ExteriorOrientation<Scalar> eo = report.estimate;
  eo.position -= origin;
  const Collinearity<Scalar> cam(eo, report.interior);
  const Vector2<Scalar> var = problem.image_sigma.cwiseAbs2();  // σx², σy²
  std::array<bool, kNumEop> adjusted{};                         // the exterior parameters in x
  for (int a = 0; a < u; ++a)
    if (idx[std::size_t(a)] < kNumEop) adjusted[std::size_t(idx[std::size_t(a)])] = true;
  // Each point's record is filled on the stack and appended: the big vector is written once
  // (resize() would first write every record with its NaN defaults).
  q.points.reserve(problem.points.size());
  Scalar worst = Scalar(-1);
  for (std::size_t i = 0; i < problem.points.size(); ++i) {
    PointQuality<Scalar> pq;
    Matrix2<Scalar> Sigma, P, Qvv;
    Eigen::Matrix<Scalar, 6, 2> ext_gain;  // the exterior rows of Q·Bᵀ·P (0: fixed)
    if (fixed_size) {
      const auto& pt = problem.points[i];
      Matrix26<Scalar> J;
      cam.project(pt.ground - origin, J);
      Sigma << var(0) / pt.weight, Scalar(0), Scalar(0), var(1) / pt.weight;
      P << pt.weight / var(0), Scalar(0), Scalar(0), pt.weight / var(1);
      const Eigen::Matrix<Scalar, 6, 2> QBt = Q6.lazyProduct(J.transpose());
      Qvv = Sigma - J.lazyProduct(QBt);
      ext_gain.col(0) = QBt.col(0) * P(0, 0);
      ext_gain.col(1) = QBt.col(1) * P(1, 1);
    } else {
      const auto d = detail::point_design(model, theta, i);
      const Eigen::Matrix<Scalar, Eigen::Dynamic, 2> QBt = Q.lazyProduct(d.B.transpose());
      Sigma = d.Sigma;
      P = d.P;
      Qvv = d.Sigma - d.B.lazyProduct(QBt) - d.ground_term;
      const Eigen::Matrix<Scalar, Eigen::Dynamic, 2> gain = QBt * d.P;  // Q·Bᵀ·P
      ext_gain.setZero();
      for (int a = 0; a < u; ++a)
        if (idx[std::size_t(a)] < kNumEop) ext_gain.row(idx[std::size_t(a)]) = gain.row(a);
    }
    const Vector2<Scalar>& v = report.residuals[i];
    for (int k = 0; k < 2; ++k) {
      const Scalar qvv = Qvv(k, k) > Scalar(0) ? Qvv(k, k) : Scalar(0);
      // r_k = (Qvv·P)_kk; with a diagonal P that is Qvv_kk/σ_k². It lies in [0, 1]; the
      // difference Σ − B·Q·Bᵀ cancels to rounding where r ≈ 0 or 1 (found by fuzz_solve:
      // −1e-6 with r = 0 and weighted ground points), so it is clamped into that range.
      const Scalar r = std::min(Scalar(1), std::max(Scalar(0), Scalar((Qvv * P)(k, k))));
      pq.redundancy(k) = r;
      pq.w(k) = qvv > Scalar(0) ? v(k) / sqrt(qvv) : nan;
      pq.tau(k) = qvv > Scalar(0) ? v(k) / (sigma0_hat * sqrt(qvv)) : nan;
      const Scalar s_k = sqrt(Sigma(k, k));
      pq.mdb(k) =
          r > Scalar(0) ? q.delta0 * s_k / sqrt(r) : std::numeric_limits<Scalar>::infinity();
      // ∇x = Q·Bᵀ·P·e_k·∇, its exterior part.
      for (int j = 0; j < kNumEop; ++j)
        pq.external(j, k) = adjusted[std::size_t(j)] ? ext_gain(j, k) * pq.mdb(k) : Scalar(0);
      const Scalar t = options.tau_test ? pq.tau(k) : pq.w(k);
      if (abs(t) > q.critical) pq.flagged = true;
      if (abs(t) > worst) {
        worst = abs(t);
        q.worst_point = std::ptrdiff_t(i);
        q.worst_coordinate = k;
        q.worst_statistic = t;
      }
    }
    Scalar em(0);
    for (int a = 0; a < u; ++a) {
      const int j = idx[std::size_t(a)];
      if (j >= kNumEop) continue;
      const Scalar sd = prec.std_dev_apriori(j);
      for (int k = 0; k < 2; ++k) em = std::max(em, abs(pq.external(j, k)) / sd);
    }
    pq.external_max = em;
    q.points.push_back(pq);
  }

  for (int a = 0; a < u; ++a)
    for (int b = a + 1; b < u; ++b)
      if (abs(all.correlation(a, b)) > options.correlation_limit) {
        CorrelationFlag<Scalar> f;
        f.i = idx[std::size_t(a)];
        f.j = idx[std::size_t(b)];
        f.rho = all.correlation(a, b);
        f.why = detail::correlation_reason(f.i, f.j);
        q.high_correlations.push_back(f);
      }

  // The priors against the image data.
  std::vector<int> pri;  // positions in x of the parameters with a prior
  std::vector<int> which;
  for (int j = 0; j < kNumEop; ++j)
    if (has_prior(problem, j))
      for (int a = 0; a < u; ++a)
        if (idx[std::size_t(a)] == j) pri.push_back(a), which.push_back(j);
  const int m = int(pri.size());
  if (m > 0) {
    Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> Qvv(m, m);
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> vp(m);
    for (int a = 0; a < m; ++a) {
      vp(a) = report.prior_residuals(which[std::size_t(a)]);
      for (int b = 0; b < m; ++b) Qvv(a, b) = -Q(pri[std::size_t(a)], pri[std::size_t(b)]);
      const Scalar sp = problem.prior_sigma(which[std::size_t(a)]);
      Qvv(a, a) += sp * sp;
    }
    ScaledCholesky<Scalar, Eigen::Dynamic> chol(m);
    q.prior.dof = m;
    q.prior.critical = Scalar(stats::chi2_quantile(1 - double(options.alpha), m));
    if (chol.compute(Qvv) && chol.min_pivot() > Scalar(1e-12) && vp.allFinite()) {
      q.prior.defined = true;
      q.prior.statistic = vp.dot(chol.solve(vp));
      q.prior.passed = q.prior.statistic <= q.prior.critical;
      for (int a = 0; a < m; ++a)
        q.prior.w(which[std::size_t(a)]) = Qvv(a, a) > Scalar(0) ? vp(a) / sqrt(Qvv(a, a)) : nan;
    }
  }
  q.computed = true;
  return q;
}

}  // namespace resection
