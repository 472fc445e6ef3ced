#pragma once
/// \file impl/quality_inl.hpp
/// The definitions of quality.hpp: the per-point statistics (PointAssessor, both models) and
/// assess() (the global test, the points, the correlations, the priors).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "../detail/small_products.hpp"
#include "../gauss_newton.hpp"
#include "../models/general_model.hpp"
#include "../quality.hpp"
#include "../statistics.hpp"

namespace resection {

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

/// Whether the observations are tested by Pope's τ: when asked, and always without an a-priori
/// σ (unit weights), where Baarda's w would test against a σ nobody gave.
template <typename Scalar>
bool uses_tau(const QualityOptions<Scalar>& options, const Report<Scalar>& report) {
  return options.tau_test || report.relative_precision;
}

/// Why `report` cannot be the adjustment of `problem` (another problem's report: other points,
/// other parameters), or an empty string. Checked in every build: the quality control of one
/// problem with another's report would read out of bounds.
template <typename Scalar>
std::string report_mismatch(const Problem<Scalar>& problem, const Report<Scalar>& report) {
  const std::size_t n = num_points(problem);
  if (report.residuals.size() != n)
    return report.residuals.empty()
               ? "the residuals were not stored (Options::store_residuals)"
               : "the report has " + std::to_string(report.residuals.size()) + " residuals for " +
                     std::to_string(n) + " control points: it is the adjustment of another problem";
  if (parameter_layout(problem).theta != report.parameter_index)
    return "the report's parameters are not this problem's (another `fix` or `estimate`): it "
           "is the adjustment of another problem";
  const auto u = Eigen::Index(report.parameter_index.size());
  const auto& Q = report.parameters.covariance_apriori;
  if (Q.rows() != u || Q.cols() != u) return "the report's covariance is not of its parameters";
  for (const auto& g : report.ground)
    if (g.index >= n)
      return "the report adjusts ground point " + std::to_string(g.index) +
             ", which this problem does not have: it is the adjustment of another problem";
  return {};
}

}  // namespace detail

template <typename Scalar>
PointAssessor<Scalar>::PointAssessor(const Problem<Scalar>& problem, const Report<Scalar>& report,
                                     const QualityOptions<Scalar>& options)
    : problem_(problem),
      points_(detail::points_of(problem)),
      report_(report),
      options_(options),
      valid_(report.usable() && points_.size() > 0 && detail::arrays_shape_error(problem).empty() &&
             detail::report_mismatch(problem, report).empty()),
      plain_(valid_ && report.model == ModelKind::plain &&
             report.parameter_index.size() == std::size_t(kNumEop) && report.ground.empty()),
      origin_(valid_ ? Vector3<Scalar>(points_.ground[0]) : Vector3<Scalar>::Zero()),
      Q6_(plain_ ? Matrix6<Scalar>(report.parameters.covariance_apriori) : Matrix6<Scalar>::Zero()),
      cam_(
          [&] {
            ExteriorOrientation<Scalar> eo = report.estimate;
            eo.position -= origin_;
            return eo;
          }(),
          report.interior),
      var_(problem.image_sigma.cwiseAbs2()) {
  using std::sqrt;
  theta_ << report.estimate.to_vector(), report.interior.to_vector();
  theta_.template head<3>() -= origin_;
  const int dof = report.precision.redundancy;
  // Without an a-priori σ the weights are unit weights: the observations are tested by τ (the
  // data's own σ̂0), and the minimal detectable biases are δ0·σ̂0·σ/√r.
  options_.tau_test = detail::uses_tau(options, report);
  delta0_ = Scalar(stats::baarda_delta0(double(options.alpha0), double(options.beta)));
  critical_ = options_.tau_test ? Scalar(stats::tau_critical(dof, double(options.alpha0)))
                                : Scalar(stats::normal_quantile(1 - double(options.alpha0) / 2));
  sigma0_hat_ =
      dof > 0 ? sqrt(report.precision.sigma0_squared) : std::numeric_limits<Scalar>::quiet_NaN();
  mdb_scale2_ = report.relative_precision ? report.precision.sigma0_squared : Scalar(1);
  if (valid_ && !plain_) {
    model_ = std::make_unique<detail::GeneralModel<Scalar>>(problem, origin_, theta_, Scalar(0));
    for (const auto& g : report.ground) model_->set_ground(g.index, g.adjusted - origin_);
  }
  for (const int j : report.parameter_index)
    if (j < kNumEop) adjusted_[std::size_t(j)] = true;
}

template <typename Scalar>
PointAssessor<Scalar>::~PointAssessor() = default;

/// The statistics of coordinate k of a point from its redundancy number (Qvv·P)_kk before
/// clamping, (Qvv)_kk, its residual v and variance σ² [mm²]. r lies in [0, 1]; the difference
/// Σ − B·Q·Bᵀ cancels to rounding where r ≈ 0 or 1 (found by fuzz_solve: −1e-6 with r = 0 and
/// weighted ground points), so it is clamped into that range, and an r below √ε (1.5e-8 in
/// double) is taken as the 0 it is (an observation that nothing controls, as every one of three
/// points): then w and τ are NaN and ∇ is infinite, not numbers made of rounding.
template <typename Scalar>
template <bool kReliability>
void PointAssessor<Scalar>::coordinate(int k, Scalar redundancy, Scalar qvv_kk, Scalar v,
                                       Scalar sigma2, PointQuality<Scalar>& pq) const {
  using std::abs;
  using std::sqrt;
  const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
  Scalar r = std::min(Scalar(1), std::max(Scalar(0), redundancy));
  if (r < sqrt(std::numeric_limits<Scalar>::epsilon())) r = Scalar(0);
  const Scalar qvv = r > Scalar(0) && qvv_kk > Scalar(0) ? qvv_kk : Scalar(0);
  const Scalar sq = sqrt(qvv);
  pq.redundancy(k) = r;
  pq.w(k) = qvv > Scalar(0) ? v / sq : nan;
  pq.tau(k) = qvv > Scalar(0) ? v / (sigma0_hat_ * sq) : nan;
  const Scalar t = options_.tau_test ? pq.tau(k) : pq.w(k);
  if (abs(t) > critical_) pq.flagged = true;
  if constexpr (kReliability)
    pq.mdb(k) = r > Scalar(0) ? delta0_ * sqrt(sigma2 * mdb_scale2_) / sqrt(r)
                              : std::numeric_limits<Scalar>::infinity();
}

/// max_jk |external_jk|/σ_j over the adjusted exterior parameters (NaN quotients ignored), as
/// max_j (max_k |external_jk|)/σ_j: the same number (a correctly rounded division is
/// monotonic), one division per parameter.
template <typename Scalar>
Scalar PointAssessor<Scalar>::external_max(const PointQuality<Scalar>& pq) const {
  using std::abs;
  using std::isnan;
  Scalar em(0);
  for (int j = 0; j < kNumEop; ++j) {
    if (!adjusted_[std::size_t(j)]) continue;
    const Scalar e0 = abs(pq.external(j, 0)), e1 = abs(pq.external(j, 1));
    const Scalar e = (e1 > e0 || isnan(e0)) ? e1 : e0;  // the larger; NaN only if both are
    // in units of the σ the biases are measured in: a posteriori without an a-priori σ, where
    // it exists (with no redundancy it does not, and ∇ is infinite: so is the effect)
    const Scalar post = report_.precision.std_dev(j);
    using std::isfinite;
    em = std::max(em, e / (report_.relative_precision && isfinite(post)
                               ? post
                               : report_.precision.std_dev_apriori(j)));
  }
  return em;
}

/// The general model: B_i, Σ_i, P_i and the ground term from point_design(), Qvv_i =
/// Σ_i − B_i·Q·B_iᵀ − ground term, ∇x = Q·Bᵀ·P·e_k·∇ (its exterior part).
template <typename Scalar>
template <bool kReliability>
PointQuality<Scalar> PointAssessor<Scalar>::compute(std::size_t i) const {
  if (plain_) return compute_plain<kReliability>(i);
  const auto& idx = report_.parameter_index;
  const auto& Q = report_.parameters.covariance_apriori;
  const auto d = detail::point_design(*model_, theta_, i);
  Eigen::Matrix<Scalar, Eigen::Dynamic, 2, 0, kNumTheta, 2> QBt;  // Q·Bᵀ
  detail::multiply(Q, d.B.transpose(), QBt);
  Matrix2<Scalar> BQBt, QvvP;
  detail::multiply(d.B, QBt, BQBt);
  const Matrix2<Scalar> Qvv = d.Sigma - BQBt - d.ground_term;
  detail::multiply(Qvv, d.P, QvvP);
  const Vector2<Scalar>& v = report_.residuals[i];
  PointQuality<Scalar> pq;
  for (int k = 0; k < 2; ++k)
    coordinate<kReliability>(k, QvvP(k, k), Qvv(k, k), v(k), d.Sigma(k, k), pq);
  if constexpr (kReliability) {
    Eigen::Matrix<Scalar, Eigen::Dynamic, 2, 0, kNumTheta, 2> gain;  // Q·Bᵀ·P
    detail::multiply(QBt, d.P, gain);
    pq.external.setZero();
    for (std::size_t a = 0; a < idx.size(); ++a)
      if (idx[a] < kNumEop)
        for (int k = 0; k < 2; ++k) pq.external(idx[a], k) = gain(Eigen::Index(a), k) * pq.mdb(k);
    pq.external_max = external_max(pq);
  }
  return pq;
}

/// The plain model (the six exterior parameters adjusted in EopIndex order, no ground term):
/// B = J, the 2×6 collinearity Jacobian, Σ_i = diag(σx², σy²)/weight_i and P_i its inverse,
/// both diagonal, so only the diagonal of Qvv_i = Σ_i − J·Q·Jᵀ is formed:
/// (Qvv·P)_kk = Qvv_kk·P_kk.
template <typename Scalar>
template <bool kReliability>
PointQuality<Scalar> PointAssessor<Scalar>::compute_plain(std::size_t i) const {
  Matrix26<Scalar> J;
  cam_.project(Vector3<Scalar>(points_.ground[i] - origin_), J);
  const Scalar weight = points_.weight(i);
  const Eigen::Matrix<Scalar, 6, 2> QJt = Q6_.lazyProduct(J.transpose());  // Q·Jᵀ
  const Vector2<Scalar>& v = report_.residuals[i];
  PointQuality<Scalar> pq;
  for (int k = 0; k < 2; ++k) {
    const Scalar sigma2 = var_(k) / weight, p = weight / var_(k);
    const Scalar qvv_kk = sigma2 - J.row(k).dot(QJt.col(k));
    coordinate<kReliability>(k, qvv_kk * p, qvv_kk, v(k), sigma2, pq);
    if constexpr (kReliability)
      pq.external.col(k) = (QJt.col(k) * p) * pq.mdb(k);  // ∇x = Q·Jᵀ·P·e_k·∇
  }
  if constexpr (kReliability) pq.external_max = external_max(pq);
  return pq;
}

namespace detail {

/// The global test of the variance factor (two-sided χ² at α).
/// Not made (defined false, `relative`) without an a-priori σ: unit weights give vᵀPv no
/// expected value.
template <typename Scalar>
GlobalTest<Scalar> global_test(const Precision<Scalar, kNumEop>& prec, Scalar alpha,
                               bool relative) {
  GlobalTest<Scalar> g;
  g.dof = prec.redundancy;
  g.alpha = alpha;
  g.relative = relative;
  if (relative) return g;
  g.statistic = prec.vtpv;  // / σ0², σ0 = 1
  if (g.dof > 0) {
    g.defined = true;
    g.lower = Scalar(stats::chi2_quantile(double(alpha) / 2, g.dof));
    g.upper = Scalar(stats::chi2_quantile(1 - double(alpha) / 2, g.dof));
    g.passed = g.lower <= g.statistic && g.statistic <= g.upper;
  }
  return g;
}

/// Every point's statistics into q (stored, or only the worst and the count of flags).
template <typename Scalar>
void assess_points(const Problem<Scalar>& problem, const Report<Scalar>& report,
                   const QualityOptions<Scalar>& options, Quality<Scalar>& q) {
  using std::abs;
  const PointAssessor<Scalar> assessor(problem, report, options);
  q.delta0 = assessor.delta0();
  q.critical = assessor.critical();
  // Each point's record is filled on the stack and appended: the big vector is written once
  // (resize() would first write every record with its NaN defaults).
  const std::size_t n = num_points(problem);
  if (options.store_points) q.points.reserve(n);
  Scalar worst = Scalar(-1);
  for (std::size_t i = 0; i < n; ++i) {
    const PointQuality<Scalar> pq = options.store_points ? assessor.point(i) : assessor.tests(i);
    for (int k = 0; k < 2; ++k) {
      const Scalar t = abs(assessor.tau_test() ? pq.tau(k) : pq.w(k));
      if (t > worst) {
        worst = t;
        q.worst_point = std::ptrdiff_t(i);
        q.worst_coordinate = k;
        q.worst_statistic = assessor.tau_test() ? pq.tau(k) : pq.w(k);
      }
    }
    q.num_flagged += pq.flagged ? 1 : 0;
    if (options.store_points) q.points.push_back(pq);
  }
}

/// The pairs of adjusted parameters whose correlation is beyond the limit.
template <typename Scalar>
std::vector<CorrelationFlag<Scalar>> high_correlations(const Report<Scalar>& report, Scalar limit) {
  using std::abs;
  std::vector<CorrelationFlag<Scalar>> flags;
  const auto& idx = report.parameter_index;
  const int u = int(idx.size());
  for (int a = 0; a < u; ++a)
    for (int b = a + 1; b < u; ++b)
      if (abs(report.parameters.correlation(a, b)) > limit) {
        CorrelationFlag<Scalar> f;
        f.i = idx[std::size_t(a)];
        f.j = idx[std::size_t(b)];
        f.rho = report.parameters.correlation(a, b);
        f.why = correlation_reason(f.i, f.j);
        flags.push_back(f);
      }
  return flags;
}

/// The priors against the image data: T = v_pᵀ·(Σ_p − Q_pp)⁻¹·v_p and w per prior.
template <typename Scalar>
PriorTest<Scalar> prior_test(const Problem<Scalar>& problem, const Report<Scalar>& report,
                             Scalar alpha) {
  using std::sqrt;
  PriorTest<Scalar> t;
  const auto& idx = report.parameter_index;
  std::vector<int> pri, which;  // positions in x of the parameters with a prior, and which
  for (int j = 0; j < kNumEop; ++j)
    if (has_prior(problem, j))
      for (std::size_t a = 0; a < idx.size(); ++a)
        if (idx[a] == j) pri.push_back(int(a)), which.push_back(j);
  const int m = int(pri.size());
  if (m == 0) return t;
  const auto& Q = report.parameters.covariance_apriori;
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> Qvv(m, m);
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> vp(m);
  for (int a = 0; a < m; ++a) {
    vp(a) = report.prior_residuals(which[std::size_t(a)]);
    for (int b = 0; b < m; ++b) Qvv(a, b) = -Q(pri[std::size_t(a)], pri[std::size_t(b)]);
    const Scalar sp = problem.prior_sigma(which[std::size_t(a)]);
    Qvv(a, a) += sp * sp;
  }
  ScaledCholesky<Scalar, Eigen::Dynamic> chol(m);
  t.dof = m;
  t.critical = Scalar(stats::chi2_quantile(1 - double(alpha), m));
  if (chol.compute(Qvv) && chol.min_pivot() > Scalar(1e-12) && vp.allFinite()) {
    t.defined = true;
    t.statistic = vp.dot(chol.solve(vp));
    t.passed = t.statistic <= t.critical;
    for (int a = 0; a < m; ++a)
      t.w(which[std::size_t(a)]) = Qvv(a, a) > Scalar(0) ? vp(a) / sqrt(Qvv(a, a))
                                                         : std::numeric_limits<Scalar>::quiet_NaN();
  }
  return t;
}

/// The InteriorTest of every estimated interior parameter of a usable `report`.
template <typename Scalar>
std::vector<InteriorTest<Scalar>> interior_tests(const Problem<Scalar>& problem,
                                                 const Report<Scalar>& report, Scalar alpha) {
  std::vector<InteriorTest<Scalar>> tests;
  const int r = report.precision.redundancy;
  if (r <= 0) return tests;
  const auto given = problem.interior.to_vector(), estimate = report.interior.to_vector();
  const Scalar critical = Scalar(stats::student_t_quantile(1 - double(alpha) / 2, r));
  using std::abs;
  for (int k = 0; k < kNumIop; ++k) {
    if (!problem.estimate[std::size_t(k)]) continue;
    InteriorTest<Scalar> t;
    t.parameter = k;
    t.given = given(k);
    t.estimate = estimate(k);
    t.std_dev = report.iop_std_dev(k);
    t.statistic = (t.estimate - t.given) / t.std_dev;
    t.critical = critical;
    t.alpha = alpha;
    t.significant = abs(t.statistic) > critical;
    tests.push_back(t);
  }
  return tests;
}

}  // namespace detail

template <typename Scalar>
Quality<Scalar> assess(const Problem<Scalar>& problem, const Report<Scalar>& report,
                       const QualityOptions<Scalar>& options) {
  Quality<Scalar> q;
  q.tau_test = detail::uses_tau(options, report);
  q.alpha0 = options.alpha0;
  q.beta = options.beta;
  if (!report.usable()) {
    q.message = "the adjustment is not usable: " + report.message;
    return q;
  }
  q.message = detail::arrays_shape_error(problem);
  if (q.message.empty()) q.message = detail::report_mismatch(problem, report);
  if (!q.message.empty()) return q;
  q.global = detail::global_test(report.precision, options.alpha, report.relative_precision);
  detail::assess_points(problem, report, options, q);
  q.high_correlations = detail::high_correlations(report, options.correlation_limit);
  q.prior = detail::prior_test(problem, report, options.alpha);
  q.interior = detail::interior_tests(problem, report, options.alpha);
  q.computed = true;
  return q;
}

}  // namespace resection
