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
#include <array>
#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "collinearity.hpp"
#include "config.hpp"
#include "detail/not_computed.hpp"
#include "observations.hpp"
#include "orientation.hpp"
#include "solve.hpp"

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
  /// Flag with Pope's τ = v/(σ̂0·√Qvv) against τ_crit(r, α0) instead of Baarda's w. Without an
  /// a-priori σ (Solution::relative_precision) τ is used whatever this says: w = v/(σ0·√Qvv)
  /// would test against a σ nobody gave.
  bool tau_test = false;
  /// Correlations with |ρ| above this are flagged.
  Scalar correlation_limit = Scalar(0.9);
  /// Data snooping and robust estimation stop with Status::screening_failed (not usable) when
  /// they would remove more than max(1, ⌊max_removed_share·n⌋) of the n points: blunders are
  /// few; more points that do not fit mean a systematic error or the wrong minimum, and removing
  /// them until the rest agree ends at a confident wrong answer. 0.2: one point of 5–9, two of
  /// 10–14, …
  Scalar max_removed_share = Scalar(0.2);
  /// When more than this share of the points disagree with the consensus of the closed-form
  /// start (the inliers of its best three-point pose), the data have a systematic error (units,
  /// swapped columns, f, the principal point), not blunders: screening stops with
  /// Status::screening_failed. (The flags of the first adjustment cannot tell: one gross blunder
  /// spreads over every point of a least-squares fit.)
  Scalar systematic_share = Scalar(0.5);
  /// Keep every point's record in Quality::points. false: Quality::points stays empty,
  /// everything else (the worst statistic, num_flagged) is computed as before, and a
  /// PointAssessor gives any point's record on demand — for a report of 10⁶ points, where
  /// writing the records to fresh memory costs several times computing them.
  bool store_points = true;
};

/// The most points data snooping or robust estimation may remove from n:
/// max(1, ⌊max_removed_share·n⌋).
template <typename Scalar>
std::size_t max_removed(const QualityOptions<Scalar>& o, std::size_t n) {
  const auto k = std::size_t(double(o.max_removed_share) * double(n));
  return k > 1 ? k : 1;
}

/// True when `flagged` (disagreeing) of n points is more than QualityOptions::systematic_share
/// of them.
template <typename Scalar>
bool systematic(const QualityOptions<Scalar>& o, std::size_t flagged, std::size_t n) {
  return n > 0 && double(flagged) > double(o.systematic_share) * double(n);
}

/// The advice for a systematic error, in the words of Status::screening_failed.
inline constexpr const char* kSystematicAdvice =
    "a systematic error, not blunders: check the units (mm or px, the pixel size), swapped "
    "columns (E and N, x and y), f and the principal point";

/// The global test of the variance factor.
template <typename Scalar = double>
struct GlobalTest {
  Scalar statistic = detail::not_computed<Scalar>();  ///< vᵀPv/σ0² (σ0 = 1)
  int dof = 0;                                        ///< redundancy n − u
  Scalar lower = detail::not_computed<Scalar>();      ///< χ²(dof; α/2)
  Scalar upper = detail::not_computed<Scalar>();      ///< χ²(dof; 1 − α/2)
  Scalar alpha = detail::not_computed<Scalar>();      ///< two-sided level
  /// false when dof = 0 (nothing to test) or the precision is relative (no a-priori σ, so vᵀPv
  /// has no expected value to be tested against): statistic, lower and upper are then NaN.
  bool defined = false;
  bool relative =
      false;  ///< not made because no a-priori σ was given (Solution::relative_precision)
  bool passed = false;  ///< lower ≤ statistic ≤ upper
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

/// The test of an estimated interior parameter (self-calibration) against the value the problem
/// gave it, p₀ (the camera's nominal f, x0, y0; the distortion term as given, 0 when absent):
/// t = (p̂ − p₀)/σ̂_p, σ̂_p its a-posteriori std dev, against Student's t(r; 1 − α/2) with
/// QualityOptions::alpha. Not significant: the data do not show that the parameter differs
/// from p₀, and it could be held there (not estimated).
template <typename Scalar = double>
struct InteriorTest {
  int parameter = 0;                                  ///< IopIndex (iop_names)
  Scalar given = detail::not_computed<Scalar>();      ///< p₀ [mm, mm⁻², ...]
  Scalar estimate = detail::not_computed<Scalar>();   ///< p̂
  Scalar std_dev = detail::not_computed<Scalar>();    ///< σ̂_p
  Scalar statistic = detail::not_computed<Scalar>();  ///< t
  Scalar critical = detail::not_computed<Scalar>();   ///< t(r; 1 − α/2)
  Scalar alpha = detail::not_computed<Scalar>();      ///< α (two-sided)
  bool significant = false;                           ///< |t| > critical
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
  /// The test of every estimated interior parameter, in IopIndex order (empty without a
  /// self-calibration, or at zero redundancy).
  std::vector<InteriorTest<Scalar>> interior;
  std::string message;  ///< why it was not computed, when it was not
};

namespace detail {
template <typename Scalar>
class GeneralModel;
}  // namespace detail

/// The per-point statistics of assess() (PointQuality), one point at a time: what assess()
/// stores in Quality::points, bit for bit, for a caller that streams them instead of keeping
/// a record per point (QualityOptions::store_points = false). The construction takes the parts
/// shared by all points (Q = N⁻¹, the camera, δ0, the critical value); point(i) then costs a
/// few hundred flops and, for the plain model, no heap allocation. It keeps references to
/// `problem` and `report`, which must outlive it.
template <typename Scalar>
class PointAssessor {
 public:
  PointAssessor(const Problem<Scalar>& problem, const Report<Scalar>& report,
                const QualityOptions<Scalar>& options = {});
  ~PointAssessor();
  PointAssessor(const PointAssessor&) = delete;
  PointAssessor& operator=(const PointAssessor&) = delete;

  /// False when the report is not usable, its residuals were not stored or it is the report of
  /// another problem (point() must then not be called).
  bool valid() const { return valid_; }
  Scalar delta0() const { return delta0_; }      ///< z(1 − α0/2) + z(β)
  Scalar critical() const { return critical_; }  ///< z(1 − α0/2), or τ_crit(r, α0)
  /// Whether the flags use τ: QualityOptions::tau_test, or a relative precision.
  bool tau_test() const { return options_.tau_test; }

  /// The statistics of point i of the problem (i < number of points; valid() must be true).
  PointQuality<Scalar> point(std::size_t i) const { return compute<true>(i); }

  /// point(i) without the minimal detectable biases and the external reliability (mdb,
  /// external, external_max left NaN): the tests alone, for a pass that looks for the worst.
  PointQuality<Scalar> tests(std::size_t i) const { return compute<false>(i); }

 private:
  template <bool kReliability>
  PointQuality<Scalar> compute(std::size_t i) const;
  template <bool kReliability>
  PointQuality<Scalar> compute_plain(std::size_t i) const;
  template <bool kReliability>
  void coordinate(int k, Scalar redundancy, Scalar qvv, Scalar v, Scalar sigma2,
                  PointQuality<Scalar>& pq) const;
  Scalar external_max(const PointQuality<Scalar>& pq) const;

  const Problem<Scalar>& problem_;
  PointArrays<Scalar> points_;  // detail::points_of(problem_)
  const Report<Scalar>& report_;
  QualityOptions<Scalar> options_;
  bool valid_;
  bool plain_;                 // the plain model: the fixed-size path
  Vector3<Scalar> origin_;     // the positions reduced to the first point (to keep digits)
  VectorTheta<Scalar> theta_;  // the estimate and interior orientation, reduced
  std::unique_ptr<detail::GeneralModel<Scalar>> model_;  // else: its design blocks
  Matrix6<Scalar> Q6_;                                   // Q of the fixed-size path
  Collinearity<Scalar> cam_;
  Vector2<Scalar> var_;  // σx², σy²
  // the σ² of the minimal detectable bias per unit of var_: 1, or σ̂0² without an a-priori σ
  Scalar mdb_scale2_;
  std::array<bool, kNumEop> adjusted_{};  // the exterior parameters in x
  Scalar delta0_, critical_, sigma0_hat_;
};

/// The quality control of a usable adjustment `report` of `problem` (with its residuals stored).
/// A report of another problem (other points, other parameters) gives Quality::computed false
/// and says so in Quality::message, in every build.
template <typename Scalar>
Quality<Scalar> assess(const Problem<Scalar>& problem, const Report<Scalar>& report,
                       const QualityOptions<Scalar>& options = {});

#ifdef RESECTION_PRECOMPILED
extern template class PointAssessor<double>;
extern template Quality<double> assess<double>(const Problem<double>&, const Report<double>&,
                                               const QualityOptions<double>&);
#endif

}  // namespace resection

#ifndef RESECTION_PRECOMPILED
#include "impl/quality_inl.hpp"
#endif
