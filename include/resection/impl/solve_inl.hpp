#pragma once
/// \file impl/solve_inl.hpp
/// The definitions of solve() (solve.hpp): the checks, the adjustment from the approximation,
/// and the closed-form start when there is none or when the given one fails; the search for
/// other minima with few points.

#include <string>
#include <type_traits>
#include <utility>

#include "../closed_form.hpp"
#include "../detail/adjustment.hpp"
#include "../detail/alternatives.hpp"
#include "../detail/format.hpp"
#include "../detail/planar_ambiguity.hpp"
#include "../detail/problem_check.hpp"
#include "../solve.hpp"
#include "../statistics.hpp"
#include "closed_form_inl.hpp"

namespace resection {
namespace detail {

/// True when the adjustment from a given start failed, but for a diagnosis of the geometry
/// (singular at the approximation itself, ill-conditioned or gimbal lock at convergence):
/// then another start may succeed.
template <typename Scalar>
bool start_failed(const Report<Scalar>& report) {
  const bool diagnosis =
      report.status == Status::ill_conditioned || report.status == Status::gimbal_lock ||
      (report.status == Status::singular_normal_matrix && report.iterations == 0);
  return !report.usable() && !diagnosis;
}

/// Whether solve() from an approximation tries the closed-form start after the adjustment
/// `report`: when the start failed, fits poorly, or has no redundancy (the other exact
/// solutions); never when a parameter is fixed (it holds the given approximation).
template <typename Scalar>
bool wants_closed_form(const Problem<Scalar>& problem, const Options<Scalar>& options,
                       const Report<Scalar>& report) {
  bool any_fixed = false;
  for (bool f : problem.fixed) any_fixed = any_fixed || f;
  return options.closed_form_fallback && !any_fixed &&
         (start_failed(report) || poor_fit(options, report) || report.precision.redundancy == 0);
}

/// The closed-form start after the adjustment from `approximation` (report) failed, fitted
/// poorly or had no redundancy: with redundancy 0 the exact solutions are the answer and the
/// alternatives; otherwise the closed-form minimum replaces the given one when it is better.
template <typename Scalar>
void fall_back_to_closed_form(const Problem<Scalar>& problem, const PointScan<Scalar>& scan,
                              const ExteriorOrientation<Scalar>& approximation,
                              const Options<Scalar>& options, Report<Scalar>& report) {
  const ClosedFormResult cf = closed_form_start(problem, options.closed_form);
  if (!cf.ok) return;
  const bool failed = start_failed(report);
  const Report<Scalar> given = report;
  Report<Scalar> alt;
  adjust_from(problem, scan, cf.best.pose.template cast<Scalar>(), options, alt);
  const bool better =
      alt.usable() &&
      (!given.usable() || alt.precision.vtpv < given.precision.vtpv * Scalar(1 - 1e-9));
  const int r = report.precision.redundancy;
  if (r == 0 && (report.usable() || failed)) {
    search_alternatives(problem, scan, cf, options, report, &approximation);
  } else if (r == 0) {
    // The given start ended at a diagnostic (singular, ill-conditioned): keep it, and list the
    // usable exact solutions as alternatives.
    Report<Scalar> others = alt;
    others.approximation_source = ApproximationSource::closed_form;
    search_alternatives(problem, scan, cf, options, others, &approximation);
    if (others.usable()) report.alternatives.push_back({others.estimate, others.precision.vtpv});
    for (const auto& a : others.alternatives) report.alternatives.push_back(a);
  } else if (better || (failed && alt.status == Status::camera_below_control)) {
    // Better, or the given start failed and the closed-form one converged to the mirror pose,
    // whose status says what is wrong with the data.
    report = std::move(alt);
    report.approximation_source = ApproximationSource::closed_form_after_given_failed;
    report.notes.push_back(
        "the adjustment from the given approximation " +
        std::string(given.usable()
                        ? "ended at vᵀPv = " + format_number(double(given.precision.vtpv))
                        : std::string("failed (") + given.message + ")") +
        "; the closed-form start was used instead");
  }
}

}  // namespace detail

template <typename Scalar>
Report<Scalar> solve(const Problem<Scalar>& problem,
                     const ExteriorOrientation<Scalar>& approximation,
                     const Options<Scalar>& options) {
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
  if (detail::wants_closed_form(problem, options, report))
    detail::fall_back_to_closed_form(problem, scan, approximation, options, report);
  detail::compare_minima(problem, scan, options, report);
  return report;
}

template <typename Scalar>
Report<Scalar> solve(const Problem<Scalar>& problem, const Options<Scalar>& options) {
  Report<Scalar> report;
  detail::PointScan<Scalar> scan;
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
    report = solve(problem, ExteriorOrientation<Scalar>::from_vector(problem.prior), options);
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
    detail::search_alternatives(problem, scan, cf, options, report,
                                static_cast<const ExteriorOrientation<Scalar>*>(nullptr));
    if (report.usable())
      report.notes.push_back(
          "the closed-form start was not confirmed by a fourth point within the inlier "
          "threshold; the adjustment from the best candidate converged");
    detail::compare_minima(problem, scan, options, report);
    return report;
  }
  detail::adjust_from(problem, scan, cf.best.pose.template cast<Scalar>(), options, report);
  if (detail::num_points(problem) <= std::size_t(options.alternatives_max_points) ||
      !report.usable())
    detail::search_alternatives(problem, scan, cf, options, report,
                                static_cast<const ExteriorOrientation<Scalar>*>(nullptr));
  detail::compare_minima(problem, scan, options, report);
  return report;
}

}  // namespace resection
