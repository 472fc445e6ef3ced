#pragma once
/// \file outliers.hpp
/// Blunder handling: iterative data snooping (Baarda's w-test, one point at a time) and robust
/// estimation by iteratively reweighted least squares (Huber, Danish), each ending with a plain
/// adjustment of the points kept, whose covariance is therefore uncorrupted by the weights.
///
/// Data snooping (Baarda 1968; Kavouras 1982): adjust, test every observation, remove the point
/// (both coordinates: a blunder is usually a misidentified point) whose |w| (or |τ|) is the
/// largest above the critical value, adjust again; stop when no statistic exceeds it or when
/// removing a point would leave a redundancy below 1. With redundancy r ≤ 2 nothing is removed:
/// the test statistics cannot locate a blunder there (for r = 1 all |w| are equal). When the
/// first adjustment of all points fails (a blunder of metres drags it away: divergence, a
/// singular N), the points that disagree with the closed-form consensus are removed first, if
/// they are few enough (QualityOptions::max_removed_share), and snooping starts again from the
/// consensus pose.
///
/// Robust estimation: IRLS on the point weight factors p_i = ψ(u_i), u_i = max(|vx|/σx, |vy|/σy)
/// the point's larger residual of the current weighted adjustment in units of its a-priori σ
/// (not the studentised w, whose variance grows as the weight falls, so that a down-weighted
/// blunder would look innocent again), with
///   Huber:  ψ(u) = 1 for u ≤ c, c/u beyond (c = 1.5 by default);
///   Danish: ψ(u) = 1 for u ≤ c, exp(1 − (u/c)²) beyond (c = 2.5 by default; Krarup, Juhl & Kubik
///           1980, in the continuous form of Jørgensen et al.),
/// until the weights change by less than weight_tolerance. When the first, unweighted
/// adjustment fails or fits far worse than σ says (vᵀPv beyond Options::fallback_vtpv_factor
/// times χ²(r; 0.999)), the IRLS starts from the closed-form consensus instead: its pose, and
/// the weights ψ(u) of the residuals there (one gross blunder drags a least-squares start away
/// from every point, and the weights of that start would down-weight the good points). A point is
/// rejected when its u in the final weighted adjustment exceeds the w-test's critical value z(1 −
/// α0/2); the others get a last plain adjustment, against which each rejected point is tested once
/// more as a check point, v/√(σ² + (A·Q·Aᵀ)_kk): those within the critical value are re-admitted.

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "config.hpp"
#include "observations.hpp"
#include "quality.hpp"
#include "solve.hpp"

namespace resection {

/// One point removed (snooping) or rejected (robust estimation).
template <typename Scalar = double>
struct Rejection {
  std::size_t index = 0;  ///< index of the point in the input problem
  std::string id;         ///< its id
  int coordinate = 0;     ///< 0 = x, 1 = y: the observation whose statistic removed it
  /// That w (or τ); for robust estimation the signed w = v/(σ·√r) of the final weighted
  /// adjustment (r the observation's redundancy number there); for a point removed by the
  /// consensus, its signed v/σ against the consensus pose.
  Scalar statistic = detail::not_computed<Scalar>();
  /// Removed before any test: the first adjustment of all points failed (a gross blunder can
  /// drag it away), and the point disagrees with the best three-point pose of the closed-form
  /// start (its RANSAC consensus), from which the screening then started.
  bool by_consensus = false;
};

/// The result of data snooping or robust estimation.
template <typename Scalar = double>
struct Screening {
  Problem<Scalar> problem;        ///< the points of the final adjustment (weights back to 1)
  std::vector<std::size_t> kept;  ///< for each point of `problem`, its index in the input
  /// The final plain adjustment of `problem`; its approximation and approximation_source are
  /// those of the first adjustment (of all points): where the screening started.
  Report<Scalar> report;
  Quality<Scalar> quality;                  ///< its quality control
  std::vector<Rejection<Scalar>> rejected;  ///< in the order removed
  /// Robust estimation: the final IRLS weight factor of every input point (input order);
  /// data snooping: 1 for kept points, 0 for removed ones.
  std::vector<Scalar> weights;
  int rounds = 0;        ///< adjustments made (snooping rounds, or IRLS iterations)
  bool refused = false;  ///< snooping found a flagged point but the redundancy was too small
  /// Started again from the consensus of the closed-form start: the first adjustment of all
  /// points failed, or blunders spoilt it.
  bool from_consensus = false;
  bool settled = true;  ///< robust estimation: the weights settled within max_iterations
  std::string message;  ///< what was done, in a sentence
};

/// The weight function of robust estimation.
enum class RobustFunction { huber, danish };

/// "huber" or "danish".
inline const char* to_string(RobustFunction f) {
  return f == RobustFunction::huber ? "huber" : "danish";
}

/// Options of robust_adjustment(); every field has a default.
template <typename Scalar = double>
struct RobustOptions {
  RobustFunction function = RobustFunction::danish;
  /// Tuning constant c of ψ: Huber 1.5, Danish 2.5 (in units of the standardised residual w).
  Scalar huber_c = Scalar(1.5);
  Scalar danish_c = Scalar(2.5);
  /// IRLS stops when max_i |p_i − p_i,previous| ≤ weight_tolerance, or after max_iterations.
  Scalar weight_tolerance = Scalar(1e-4);
  int max_iterations = 50;
  /// Danish weights below this are set to this (keeps N positive definite).
  Scalar min_weight = Scalar(1e-8);
};

/// ψ(u) of the robust weight function for a standardised residual u ≥ 0.
template <typename Scalar>
Scalar robust_weight(const RobustOptions<Scalar>& o, Scalar u) {
  using std::exp;
  if (o.function == RobustFunction::huber) return u <= o.huber_c ? Scalar(1) : o.huber_c / u;
  if (u <= o.danish_c) return Scalar(1);
  const Scalar z = u / o.danish_c;
  const Scalar p = exp(Scalar(1) - z * z);
  return p > o.min_weight ? p : o.min_weight;
}

/// Iterative data snooping from an approximation; see the file comment. Never throws on bad data.
template <typename Scalar>
Screening<Scalar> data_snooping(const Problem<Scalar>& problem,
                                const ExteriorOrientation<Scalar>& approximation,
                                const Options<Scalar>& options = {},
                                const QualityOptions<Scalar>& qoptions = {});

/// Iterative data snooping from the closed-form start (Scalar: a floating-point type).
template <typename Scalar>
Screening<Scalar> data_snooping(const Problem<Scalar>& problem, const Options<Scalar>& options = {},
                                const QualityOptions<Scalar>& qoptions = {});

/// Robust estimation by IRLS from an approximation, then a plain adjustment without the
/// rejected points; see the file comment. Never throws on bad data.
template <typename Scalar>
Screening<Scalar> robust_adjustment(const Problem<Scalar>& problem,
                                    const ExteriorOrientation<Scalar>& approximation,
                                    const Options<Scalar>& options = {},
                                    const QualityOptions<Scalar>& qoptions = {},
                                    const RobustOptions<Scalar>& robust = {});

/// Robust estimation from the closed-form start (Scalar: a floating-point type).
template <typename Scalar>
Screening<Scalar> robust_adjustment(const Problem<Scalar>& problem,
                                    const Options<Scalar>& options = {},
                                    const QualityOptions<Scalar>& qoptions = {},
                                    const RobustOptions<Scalar>& robust = {});

/// After a plain adjustment (solve()): a converged report whose fit the data spoilt becomes
/// Status::poor_fit (not usable; its numbers are still shown): with an a-priori σ, vᵀPv above
/// Options::fallback_vtpv_factor times χ²(r; 0.999) (far beyond a failed global test); without
/// one, the points the closed-form consensus keeps fitting the adjusted pose with a median |v|
/// over 3 times the one they have at the consensus pose. Either is no answer: gross blunders
/// drag a least-squares fit away from every point, and a systematic error (units, swapped
/// columns) fits no pose. The message says what the consensus sees: most points outside the
/// best three-point pose (QualityOptions::systematic_share: a systematic error); a few, whose
/// removal lets the others fit more than 3 times better (gross blunders, named); or none of
/// that (an error common to every point: σ too small, a prior, a systematic error). True when
/// the report was marked. Never throws.
template <typename Scalar>
bool reject_spoilt_fit(const Problem<Scalar>& problem, const Options<Scalar>& options,
                       const QualityOptions<Scalar>& qoptions, Report<Scalar>& report);

#ifdef RESECTION_PRECOMPILED
extern template bool reject_spoilt_fit<double>(const Problem<double>&, const Options<double>&,
                                               const QualityOptions<double>&, Report<double>&);
extern template Screening<double> data_snooping<double>(const Problem<double>&,
                                                        const ExteriorOrientation<double>&,
                                                        const Options<double>&,
                                                        const QualityOptions<double>&);
extern template Screening<double> data_snooping<double>(const Problem<double>&,
                                                        const Options<double>&,
                                                        const QualityOptions<double>&);
extern template Screening<double> robust_adjustment<double>(const Problem<double>&,
                                                            const ExteriorOrientation<double>&,
                                                            const Options<double>&,
                                                            const QualityOptions<double>&,
                                                            const RobustOptions<double>&);
extern template Screening<double> robust_adjustment<double>(const Problem<double>&,
                                                            const Options<double>&,
                                                            const QualityOptions<double>&,
                                                            const RobustOptions<double>&);
#endif

}  // namespace resection

#ifndef RESECTION_PRECOMPILED
#include "impl/outliers_inl.hpp"
#endif
