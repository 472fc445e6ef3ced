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
  /// Keep every point's record in Quality::points (176 bytes each). false: Quality::points stays
  /// empty, everything else (the worst statistic, num_flagged) is computed as before, and a
  /// PointAssessor gives any point's record on demand — for a report of 10⁶ points, where
  /// writing the records to fresh memory costs several times computing them.
  bool store_points = true;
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
  /// In the order of the problem's points (empty when QualityOptions::store_points is false).
  std::vector<PointQuality<Scalar>> points;
  std::size_t num_flagged = 0;                       ///< points with PointQuality::flagged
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

/// The per-point statistics of assess() (PointQuality), one point at a time: what assess()
/// stores in Quality::points, bit for bit, for a caller that streams them instead of keeping
/// 176 bytes per point (QualityOptions::store_points = false). The construction takes the parts
/// shared by all points (Q = N⁻¹, the camera, δ0, the critical value); point(i) then costs a
/// few hundred flops and, for the seed's model, no heap allocation. It keeps references to
/// `problem` and `report`, which must outlive it.
template <typename Scalar>
class PointAssessor {
 public:
  PointAssessor(const Problem<Scalar>& problem, const Report<Scalar>& report,
                const QualityOptions<Scalar>& options = {})
      : problem_(problem),
        report_(report),
        options_(options),
        valid_(report.usable() && !problem.points.empty() &&
               report.residuals.size() == problem.points.size()),
        u_(int(report.parameter_index.size())),
        origin_(valid_ ? problem.points.front().ground : Vector3<Scalar>::Zero()),
        theta_(reduced_theta(report, origin_)),
        fixed_size_(valid_ && u_ == kNumEop && report.ground.empty() &&
                    eop_in_order(report.parameter_index) && is_plain(problem)),
        model_(fixed_size_ || !valid_ ? none_ : problem, origin_, theta_, Scalar(0)),
        Q6_(fixed_size_ ? Matrix6<Scalar>(report.parameters.covariance_apriori)
                        : Matrix6<Scalar>::Zero()),
        cam_(reduced_estimate(report, origin_), report.interior),
        var_(problem.image_sigma.cwiseAbs2()) {
    using std::sqrt;
    const int dof = report.precision.redundancy;
    delta0_ = Scalar(stats::baarda_delta0(double(options.alpha0), double(options.beta)));
    critical_ = options.tau_test ? Scalar(stats::tau_critical(dof, double(options.alpha0)))
                                 : Scalar(stats::normal_quantile(1 - double(options.alpha0) / 2));
    sigma0_hat_ =
        dof > 0 ? sqrt(report.precision.sigma0_squared) : std::numeric_limits<Scalar>::quiet_NaN();
    if (valid_ && !fixed_size_)
      for (const auto& g : report.ground) model_.set_ground(g.index, g.adjusted - origin_);
    for (int a = 0; a < u_; ++a) {
      const int j = report.parameter_index[std::size_t(a)];
      if (j < kNumEop) adjusted_[std::size_t(j)] = true;
    }
  }
  PointAssessor(const PointAssessor&) = delete;
  PointAssessor& operator=(const PointAssessor&) = delete;

  /// False when the report is not usable or its residuals were not stored (point() must then
  /// not be called).
  bool valid() const { return valid_; }
  Scalar delta0() const { return delta0_; }      ///< z(1 − α0/2) + z(β)
  Scalar critical() const { return critical_; }  ///< z(1 − α0/2), or τ_crit(r, α0)

  /// The statistics of point i of the problem (i < number of points; valid() must be true).
  PointQuality<Scalar> point(std::size_t i) const { return compute<true>(i); }

  /// point(i) without the minimal detectable biases and the external reliability (mdb,
  /// external, external_max left NaN): the tests alone, for a pass that looks for the worst.
  PointQuality<Scalar> tests(std::size_t i) const { return compute<false>(i); }

 private:
  template <bool kReliability>
  PointQuality<Scalar> compute(std::size_t i) const {
    using std::abs;
    using std::isnan;
    using std::sqrt;
    if (fixed_size_) return compute_plain<kReliability>(i);
    const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
    const auto& idx = report_.parameter_index;
    PointQuality<Scalar> pq;
    Matrix2<Scalar> Sigma, P, Qvv;
    Eigen::Matrix<Scalar, 6, 2> ext_gain;  // the exterior rows of Q·Bᵀ·P (0: fixed)
    {  // the general model: B_i, Σ_i, P_i and the ground term from point_design()
      const auto& Q = report_.parameters.covariance_apriori;
      const auto d = detail::point_design(model_, theta_, i);
      const Eigen::Matrix<Scalar, Eigen::Dynamic, 2> QBt = Q.lazyProduct(d.B.transpose());
      Sigma = d.Sigma;
      P = d.P;
      Qvv = d.Sigma - d.B.lazyProduct(QBt) - d.ground_term;
      const Eigen::Matrix<Scalar, Eigen::Dynamic, 2> gain = QBt * d.P;  // Q·Bᵀ·P
      ext_gain.setZero();
      for (int a = 0; a < u_; ++a)
        if (idx[std::size_t(a)] < kNumEop) ext_gain.row(idx[std::size_t(a)]) = gain.row(a);
    }
    const Vector2<Scalar>& v = report_.residuals[i];
    for (int k = 0; k < 2; ++k) {
      // r_k = (Qvv·P)_kk; with a diagonal P that is Qvv_kk/σ_k². It lies in [0, 1]; the
      // difference Σ − B·Q·Bᵀ cancels to rounding where r ≈ 0 or 1 (found by fuzz_solve:
      // −1e-6 with r = 0 and weighted ground points), so it is clamped into that range, and an
      // r below √ε (1.5e-8 in double) is taken as the 0 it is (an observation that nothing
      // controls, as every one of three points): then w and τ are NaN and ∇ is infinite, not
      // numbers made of rounding.
      Scalar r = std::min(Scalar(1), std::max(Scalar(0), Scalar((Qvv * P)(k, k))));
      if (r < sqrt(std::numeric_limits<Scalar>::epsilon())) r = Scalar(0);
      const Scalar qvv = r > Scalar(0) && Qvv(k, k) > Scalar(0) ? Qvv(k, k) : Scalar(0);
      pq.redundancy(k) = r;
      pq.w(k) = qvv > Scalar(0) ? v(k) / sqrt(qvv) : nan;
      pq.tau(k) = qvv > Scalar(0) ? v(k) / (sigma0_hat_ * sqrt(qvv)) : nan;
      const Scalar t = options_.tau_test ? pq.tau(k) : pq.w(k);
      if (abs(t) > critical_) pq.flagged = true;
      if constexpr (kReliability) {
        const Scalar s_k = sqrt(Sigma(k, k));
        pq.mdb(k) =
            r > Scalar(0) ? delta0_ * s_k / sqrt(r) : std::numeric_limits<Scalar>::infinity();
        // ∇x = Q·Bᵀ·P·e_k·∇, its exterior part.
        for (int j = 0; j < kNumEop; ++j)
          pq.external(j, k) = adjusted_[std::size_t(j)] ? ext_gain(j, k) * pq.mdb(k) : Scalar(0);
      }
    }
    if constexpr (kReliability) {
      // max_jk |external_jk|/σ_j (NaN quotients ignored) as max_j (max_k |external_jk|)/σ_j:
      // the same number (a correctly rounded division is monotonic), one division per parameter.
      Scalar em(0);
      for (int a = 0; a < u_; ++a) {
        const int j = idx[std::size_t(a)];
        if (j >= kNumEop) continue;
        const Scalar e0 = abs(pq.external(j, 0)), e1 = abs(pq.external(j, 1));
        const Scalar e = (e1 > e0 || isnan(e0)) ? e1 : e0;  // the larger; NaN only if both are
        em = std::max(em, e / report_.precision.std_dev_apriori(j));
      }
      pq.external_max = em;
    }
    return pq;
  }

  /// compute() of the seed's model (fixed_size_: the six exterior parameters adjusted, in
  /// EopIndex order, no ground term): B = J, the 2×6 collinearity Jacobian, Σ_i = diag(σx²,
  /// σy²)/weight_i and P_i its inverse, both diagonal, so only the diagonal of
  /// Qvv_i = Σ_i − J·Q·Jᵀ is formed: (Qvv·P)_kk = Qvv_kk·P_kk.
  template <bool kReliability>
  PointQuality<Scalar> compute_plain(std::size_t i) const {
    using std::abs;
    using std::isnan;
    using std::sqrt;
    const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
    const auto& pt = problem_.points[i];
    Matrix26<Scalar> J;
    cam_.project(pt.ground - origin_, J);
    const Eigen::Matrix<Scalar, 6, 2> QJt = Q6_.lazyProduct(J.transpose());  // Q·Jᵀ
    const Vector2<Scalar>& v = report_.residuals[i];
    PointQuality<Scalar> pq;
    for (int k = 0; k < 2; ++k) {
      const Scalar sigma2 = var_(k) / pt.weight, p = pt.weight / var_(k);
      const Scalar qvv_kk = sigma2 - J.row(k).dot(QJt.col(k));
      // r_k clamped into [0, 1] and taken as 0 below √ε, as in compute().
      Scalar r = std::min(Scalar(1), std::max(Scalar(0), qvv_kk * p));
      if (r < sqrt(std::numeric_limits<Scalar>::epsilon())) r = Scalar(0);
      const Scalar qvv = r > Scalar(0) && qvv_kk > Scalar(0) ? qvv_kk : Scalar(0);
      const Scalar sq = sqrt(qvv);
      pq.redundancy(k) = r;
      pq.w(k) = qvv > Scalar(0) ? v(k) / sq : nan;
      pq.tau(k) = qvv > Scalar(0) ? v(k) / (sigma0_hat_ * sq) : nan;
      const Scalar t = options_.tau_test ? pq.tau(k) : pq.w(k);
      if (abs(t) > critical_) pq.flagged = true;
      if constexpr (kReliability) {
        pq.mdb(k) = r > Scalar(0) ? delta0_ * sqrt(sigma2) / sqrt(r)
                                  : std::numeric_limits<Scalar>::infinity();
        pq.external.col(k) = (QJt.col(k) * p) * pq.mdb(k);  // ∇x = Q·Jᵀ·P·e_k·∇
      }
    }
    if constexpr (kReliability) {
      Scalar em(0);  // max_j (max_k |external_jk|)/σ_j, NaN quotients ignored, as in compute()
      for (int j = 0; j < kNumEop; ++j) {
        const Scalar e0 = abs(pq.external(j, 0)), e1 = abs(pq.external(j, 1));
        const Scalar e = (e1 > e0 || isnan(e0)) ? e1 : e0;
        em = std::max(em, e / report_.precision.std_dev_apriori(j));
      }
      pq.external_max = em;
    }
    return pq;
  }

  // Whether the adjusted parameters are X0 Y0 Z0 ω φ κ in EopIndex order.
  static bool eop_in_order(const std::vector<int>& index) {
    for (std::size_t a = 0; a < index.size(); ++a)
      if (index[a] != int(a)) return false;
    return true;
  }

  // θ with the position reduced to the first point (to keep digits).
  static VectorTheta<Scalar> reduced_theta(const Report<Scalar>& report,
                                           const Vector3<Scalar>& origin) {
    VectorTheta<Scalar> theta;
    theta << report.estimate.to_vector(), report.interior.to_vector();
    theta.template head<3>() -= origin;
    return theta;
  }
  static ExteriorOrientation<Scalar> reduced_estimate(const Report<Scalar>& report,
                                                      const Vector3<Scalar>& origin) {
    ExteriorOrientation<Scalar> eo = report.estimate;
    eo.position -= origin;
    return eo;
  }

  const Problem<Scalar>& problem_;
  const Report<Scalar>& report_;
  QualityOptions<Scalar> options_;
  bool valid_;
  int u_;  // adjusted parameters
  Vector3<Scalar> origin_;
  VectorTheta<Scalar> theta_;
  bool fixed_size_;  // the seed's model: the fixed-size path
  // The general model (its design blocks), built on the problem only when needed (the model
  // keeps a reference: `none_` lives as long as it).
  const Problem<Scalar> none_;
  detail::GeneralModel<Scalar> model_;
  Matrix6<Scalar> Q6_;  // Q of the fixed-size path
  Collinearity<Scalar> cam_;
  Vector2<Scalar> var_;                   // σx², σy²
  std::array<bool, kNumEop> adjusted_{};  // the exterior parameters in x
  Scalar delta0_, critical_, sigma0_hat_;
};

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

  // Per point.
  const PointAssessor<Scalar> assessor(problem, report, options);
  q.delta0 = assessor.delta0();
  q.critical = assessor.critical();
  const auto& all = report.parameters;
  const auto& idx = report.parameter_index;
  const int u = int(idx.size());
  const auto& Q = all.covariance_apriori;
  // Each point's record is filled on the stack and appended: the big vector is written once
  // (resize() would first write every record with its NaN defaults).
  if (options.store_points) q.points.reserve(problem.points.size());
  Scalar worst = Scalar(-1);
  for (std::size_t i = 0; i < problem.points.size(); ++i) {
    const PointQuality<Scalar> pq = options.store_points ? assessor.point(i) : assessor.tests(i);
    for (int k = 0; k < 2; ++k) {
      const Scalar t = abs(options.tau_test ? pq.tau(k) : pq.w(k));
      if (t > worst) {
        worst = t;
        q.worst_point = std::ptrdiff_t(i);
        q.worst_coordinate = k;
        q.worst_statistic = options.tau_test ? pq.tau(k) : pq.w(k);
      }
    }
    q.num_flagged += pq.flagged ? 1 : 0;
    if (options.store_points) q.points.push_back(pq);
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
