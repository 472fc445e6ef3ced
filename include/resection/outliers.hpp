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
/// the test statistics cannot locate a blunder there (for r = 1 all |w| are equal).
///
/// Robust estimation: IRLS on the point weight factors p_i = ψ(u_i), u_i = max(|vx|/σx, |vy|/σy)
/// the point's larger residual of the current weighted adjustment in units of its a-priori σ
/// (not the studentised w, whose variance grows as the weight falls, so that a down-weighted
/// blunder would look innocent again), with
///   Huber:  ψ(u) = 1 for u ≤ c, c/u beyond (c = 1.5 by default);
///   Danish: ψ(u) = 1 for u ≤ c, exp(1 − (u/c)²) beyond (c = 2.5 by default; Krarup, Juhl & Kubik
///           1980, in the continuous form of Jørgensen et al.),
/// until the weights change by less than weight_tolerance. A point is rejected when its u in the
/// final weighted adjustment exceeds the w-test's critical value z(1 − α0/2); the others get a
/// last plain adjustment, against which each rejected point is tested once more as a check
/// point, v/√(σ² + (A·Q·Aᵀ)_kk): those within the critical value are re-admitted.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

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
  /// That w (or τ); for robust estimation the signed v/σ of the final weighted adjustment.
  Scalar statistic = detail::not_computed<Scalar>();
};

/// The result of data snooping or robust estimation.
template <typename Scalar = double>
struct Screening {
  Problem<Scalar> problem;        ///< the points of the final adjustment (weights back to 1)
  std::vector<std::size_t> kept;  ///< for each point of `problem`, its index in the input
  Report<Scalar> report;          ///< the final plain adjustment of `problem`
  Quality<Scalar> quality;        ///< its quality control
  std::vector<Rejection<Scalar>> rejected;  ///< in the order removed
  /// Robust estimation: the final IRLS weight factor of every input point (input order);
  /// data snooping: 1 for kept points, 0 for removed ones.
  std::vector<Scalar> weights;
  int rounds = 0;        ///< adjustments made (snooping rounds, or IRLS iterations)
  bool refused = false;  ///< snooping found a flagged point but the redundancy was too small
  std::string message;   ///< what was done, in a sentence
};

namespace detail {

template <typename Scalar>
Problem<Scalar> subproblem(const Problem<Scalar>& problem, const std::vector<std::size_t>& keep) {
  Problem<Scalar> p = problem;
  p.points.clear();
  for (const std::size_t i : keep) {
    p.points.push_back(problem.points[i]);
    p.points.back().weight = Scalar(1);
  }
  return p;
}

inline const char* coordinate_name(int k) {
  return k == 0 ? "x" : "y";
}

/// solve() from *approximation, or (double only) from the closed-form start when it is null.
template <typename Scalar>
Report<Scalar> solve_from(const Problem<Scalar>& problem,
                          const ExteriorOrientation<Scalar>* approximation,
                          const Options<Scalar>& options) {
  if (approximation != nullptr) return solve(problem, *approximation, options);
  if constexpr (std::is_same<Scalar, double>::value) {
    return solve(problem, options);
  } else {
    Report<Scalar> r;
    r.status = Status::invalid_input;
    r.message = "an approximation is needed for this scalar type";
    return r;
  }
}

/// Adjusts and assesses `s.problem`, from *approximation (or the closed-form start when null);
/// false when unusable.
template <typename Scalar>
bool adjust(Screening<Scalar>& s, const ExteriorOrientation<Scalar>* approximation,
            const Options<Scalar>& options, const QualityOptions<Scalar>& qoptions) {
  Options<Scalar> o = options;
  o.store_residuals = true;
  s.report = solve_from(s.problem, approximation, o);
  ++s.rounds;
  s.quality = assess(s.problem, s.report, qoptions);
  return s.report.usable();
}

}  // namespace detail

namespace detail {

template <typename Scalar>
Screening<Scalar> data_snooping(const Problem<Scalar>& problem,
                                const ExteriorOrientation<Scalar>* approximation,
                                const Options<Scalar>& options,
                                const QualityOptions<Scalar>& qoptions) {
  Screening<Scalar> s;
  for (std::size_t i = 0; i < problem.points.size(); ++i) s.kept.push_back(i);
  s.weights.assign(problem.points.size(), Scalar(1));
  s.problem = detail::subproblem(problem, s.kept);
  ExteriorOrientation<Scalar> previous;
  const ExteriorOrientation<Scalar>* start = approximation;
  while (detail::adjust(s, start, options, qoptions)) {
    const auto& q = s.quality;
    const std::size_t worst = std::size_t(q.worst_point);
    // the worst point is flagged when its statistic is beyond the critical value
    if (q.worst_point < 0 || !(std::fabs(q.worst_statistic) > q.critical)) break;
    const int r = s.report.precision.redundancy;
    const auto& pt = s.problem.points[worst];
    const std::string stat = std::string(q.tau_test ? "tau" : "w") + "_" +
                             detail::coordinate_name(q.worst_coordinate) + " = " +
                             detail::format_number(double(q.worst_statistic), "%.2f");
    if (r - 2 < 1) {
      s.refused = true;
      s.message = describe_point(pt) + " has " + stat + " beyond " +
                  detail::format_number(double(q.critical), "%.2f") + ", but with redundancy " +
                  std::to_string(r) +
                  " a blunder cannot be located (removing a point would leave " +
                  std::to_string(r - 2) + "): nothing was removed; add control points";
      return s;
    }
    Rejection<Scalar> rej;
    rej.index = s.kept[worst];
    rej.id = pt.id;
    rej.coordinate = q.worst_coordinate;
    rej.statistic = q.worst_statistic;
    s.rejected.push_back(rej);
    s.weights[rej.index] = Scalar(0);
    s.kept.erase(s.kept.begin() + std::ptrdiff_t(worst));
    s.problem = detail::subproblem(problem, s.kept);
    previous = s.report.estimate;
    start = &previous;
  }
  if (!s.report.usable()) {
    s.message = "the adjustment failed after removing " + std::to_string(s.rejected.size()) +
                " point(s): " + s.report.message;
  } else if (s.rejected.empty()) {
    s.message = "no observation beyond the critical value " +
                detail::format_number(double(s.quality.critical), "%.2f") + ": nothing removed";
  } else {
    s.message = "removed " + std::to_string(s.rejected.size()) +
                " point(s); no observation "
                "of the final adjustment is beyond the critical value " +
                detail::format_number(double(s.quality.critical), "%.2f");
  }
  return s;
}

}  // namespace detail

/// Iterative data snooping from an approximation; see the file comment. Never throws on bad data.
template <typename Scalar>
Screening<Scalar> data_snooping(const Problem<Scalar>& problem,
                                const ExteriorOrientation<Scalar>& approximation,
                                const Options<Scalar>& options = {},
                                const QualityOptions<Scalar>& qoptions = {}) {
  return detail::data_snooping(problem, &approximation, options, qoptions);
}

/// Iterative data snooping from the closed-form start.
template <typename Lazy = void>  // a template only so that it is compiled where it is called
Screening<double> data_snooping(const Problem<double>& problem, const Options<double>& options = {},
                                const QualityOptions<double>& qoptions = {}) {
  return detail::data_snooping<double>(problem, nullptr, options, qoptions);
}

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

namespace detail {

template <typename Scalar>
Screening<Scalar> robust_adjustment(const Problem<Scalar>& problem,
                                    const ExteriorOrientation<Scalar>* approximation,
                                    const Options<Scalar>& options,
                                    const QualityOptions<Scalar>& qoptions,
                                    const RobustOptions<Scalar>& robust) {
  using std::abs;
  using std::fmax;
  Screening<Scalar> s;
  const std::size_t n = problem.points.size();
  for (std::size_t i = 0; i < n; ++i) s.kept.push_back(i);
  s.problem = detail::subproblem(problem, s.kept);  // weights 1
  ExteriorOrientation<Scalar> previous;
  const ExteriorOrientation<Scalar>* start = approximation;
  Options<Scalar> o = options;
  o.store_residuals = true;
  // σx, σy of point i of the current subproblem (its own, or the problem's).
  auto sigma_of = [](const Problem<Scalar>& pb, std::size_t i) -> Vector2<Scalar> {
    return image_covariance(pb, pb.points[i]).diagonal().cwiseSqrt();
  };
  // u_i of the current weighted adjustment: the larger |v|/σ of the point, and its coordinate.
  auto standardised = [&](std::size_t i, int* coordinate) {
    const Vector2<Scalar> u =
        s.report.residuals[i].cwiseAbs().cwiseQuotient(sigma_of(s.problem, i));
    if (coordinate != nullptr) *coordinate = u(1) > u(0) ? 1 : 0;
    return u.maxCoeff();
  };
  auto weighted = [&]() {
    s.report = solve_from(s.problem, start, o);
    ++s.rounds;
    if (s.report.usable()) {
      previous = s.report.estimate;
      start = &previous;
    }
    return s.report.usable();
  };
  bool converged = false;
  while (s.rounds < robust.max_iterations) {
    if (!weighted()) {
      s.message = "robust estimation: the weighted adjustment failed: " + s.report.message;
      return s;
    }
    Scalar change(0);
    for (std::size_t i = 0; i < n; ++i) {
      const Scalar p = robust_weight(robust, standardised(i, nullptr));
      change = fmax(change, abs(p - s.problem.points[i].weight));
      s.problem.points[i].weight = p;
    }
    if (change <= robust.weight_tolerance) {
      converged = true;
      break;
    }
  }
  // The last weighted adjustment (with the final weights) decides the rejections.
  if (!weighted()) {
    s.message = "robust estimation: the weighted adjustment failed: " + s.report.message;
    return s;
  }
  const Scalar critical = Scalar(stats::normal_quantile(1 - double(qoptions.alpha0) / 2));
  s.weights.resize(n);
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < n; ++i) {
    s.weights[i] = s.problem.points[i].weight;
    int k = 0;
    const Scalar u = standardised(i, &k);
    if (u > critical) {
      Rejection<Scalar> rej;
      rej.index = i;
      rej.id = problem.points[i].id;
      rej.coordinate = k;
      rej.statistic = s.report.residuals[i](k) / sigma_of(s.problem, i)(k);
      s.rejected.push_back(rej);
    } else {
      keep.push_back(i);
    }
  }
  const int irls_rounds = s.rounds;
  s.kept = keep;
  s.problem = detail::subproblem(problem, s.kept);
  if (!detail::adjust(s, start, options, qoptions)) {
    s.message = "robust estimation: the final adjustment without the " +
                std::to_string(s.rejected.size()) +
                " rejected point(s) failed: " + s.report.message;
    return s;
  }
  // Re-admission: a rejected point whose misclosure against this plain adjustment is within
  // the critical value, tested as a check point (v/√(σ² + (A·Q·Aᵀ)_kk)), was only pulled out by
  // the blunders' influence on the weighted solution; it goes back in.
  {
    const Collinearity<Scalar> cam(s.report.estimate, s.report.interior);
    const Matrix6<Scalar>& Q = s.report.precision.covariance_apriori;
    std::vector<Rejection<Scalar>> still;
    bool readmitted = false;
    for (const auto& rej : s.rejected) {
      const auto& pt = problem.points[rej.index];
      Matrix26<Scalar> A;
      const Vector2<Scalar> v = cam.project(pt.ground, A) - pt.image;
      const Vector2<Scalar> var =
          sigma_of(problem, rej.index).cwiseAbs2() + (A * Q * A.transpose()).diagonal();
      const Scalar u = v.cwiseAbs().cwiseQuotient(var.cwiseSqrt()).maxCoeff();
      if (u <= critical) {
        keep.push_back(rej.index);
        readmitted = true;
      } else {
        still.push_back(rej);
      }
    }
    if (readmitted) {
      std::sort(keep.begin(), keep.end());
      s.rejected = still;
      s.kept = keep;
      s.problem = detail::subproblem(problem, s.kept);
      previous = s.report.estimate;
      if (!detail::adjust(s, &previous, options, qoptions)) {
        s.message = "robust estimation: the final adjustment failed: " + s.report.message;
        return s;
      }
    }
  }
  s.message = std::string(to_string(robust.function)) + " weights, " + std::to_string(irls_rounds) +
              " weighted adjustments" + (converged ? "" : " (the weights did not settle)") +
              ": rejected " + std::to_string(s.rejected.size()) +
              " point(s); the precision is that of a plain adjustment of the others";
  return s;
}

}  // namespace detail

/// Robust estimation by IRLS from an approximation, then a plain adjustment without the
/// rejected points; see the file comment. Never throws on bad data.
template <typename Scalar>
Screening<Scalar> robust_adjustment(const Problem<Scalar>& problem,
                                    const ExteriorOrientation<Scalar>& approximation,
                                    const Options<Scalar>& options = {},
                                    const QualityOptions<Scalar>& qoptions = {},
                                    const RobustOptions<Scalar>& robust = {}) {
  return detail::robust_adjustment(problem, &approximation, options, qoptions, robust);
}

/// Robust estimation from the closed-form start.
template <typename Lazy = void>  // a template only so that it is compiled where it is called
Screening<double> robust_adjustment(const Problem<double>& problem,
                                    const Options<double>& options = {},
                                    const QualityOptions<double>& qoptions = {},
                                    const RobustOptions<double>& robust = {}) {
  return detail::robust_adjustment<double>(problem, nullptr, options, qoptions, robust);
}

}  // namespace resection
