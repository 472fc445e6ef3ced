#pragma once
/// \file impl/batch_inl.hpp
/// The definitions of batch.hpp: solve_compact() (the plain model from an approximation on the
/// stack, anything else through solve()) and solve_batch() on the thread pool.

#include <algorithm>
#include <cstddef>
#include <type_traits>
#include <vector>

#include "../batch.hpp"
#include "../detail/adjustment.hpp"
#include "../detail/diagnosis.hpp"
#include "../detail/planar_ambiguity.hpp"
#include "../detail/problem_check.hpp"
#include "../models/plain_model.hpp"
#include "../parallel.hpp"
#include "../solve.hpp"
#include "solve_inl.hpp"

namespace resection {

namespace detail {

/// The fast path of solve_compact() into s: the plain model from a finite approximation,
/// converged with a plausible fit and redundancy > 0, not at the mirror pose of swapped columns
/// (below_control()), the field not a nearly flat one seen obliquely (solve() compares the
/// planar ambiguity's mirror pose there). True when it settled the problem (then every field of
/// s is written, whatever s held before); false when solve() must (s then partly written). No
/// heap allocation.
template <typename Scalar>
bool solve_compact_plain(const Problem<Scalar>& problem,
                         const ExteriorOrientation<Scalar>& approximation,
                         const Options<Scalar>& options, Solution<Scalar>& s) {
  PointScan<Scalar> scan;
  if (!approximation.to_vector().allFinite() || !check_problem(problem, options, &scan).ok() ||
      scan.model != ModelKind::plain)
    return false;
  describe_problem(problem, scan, s);  // counts, redundancy, relative_precision
  if (s.precision.redundancy <= 0) return false;
  s.approximation = approximation;
  s.approximation_source = ApproximationSource::given;
  PlainModel<Scalar> model(problem, scan.centroid);
  std::vector<GaussNewtonIteration<Scalar, kNumEop>>* no_history = nullptr;
  // estimate, rcond, iterations and every field of the precision
  const auto gn = adjust_plain(problem, scan, approximation, options, s, model, no_history);
  if (gn.status != GaussNewtonStatus::converged) return false;
  s.status = converged_status(options, model, gn, &s.point);
  bool steep = false;  // the mirror pose of swapped columns: solve() names it
  return s.usable() && !poor_fit(options, s) &&
         !below_control(problem, options, s.estimate, &steep) &&
         ambiguous_plane(problem, scan, options, s.estimate).isZero();
}

/// The Solution part of solve()'s Report (no residuals or history kept).
template <typename Scalar>
Solution<Scalar> solve_solution(const Problem<Scalar>& problem,
                                const ExteriorOrientation<Scalar>& approximation,
                                const Options<Scalar>& options) {
  Options<Scalar> o = options;
  o.store_residuals = false;
  o.store_history = false;
  return Solution<Scalar>(solve(problem, approximation, o));
}

}  // namespace detail

template <typename Scalar>
Solution<Scalar> solve_compact(const Problem<Scalar>& problem,
                               const ExteriorOrientation<Scalar>& approximation,
                               const Options<Scalar>& options) {
  Solution<Scalar> s;
  if (detail::solve_compact_plain(problem, approximation, options, s)) return s;
  return detail::solve_solution(problem, approximation, options);
}

template <typename Scalar>
void solve_batch(const std::vector<Problem<Scalar>>& problems,
                 const std::vector<ExteriorOrientation<Scalar>>& approximations,
                 std::vector<Solution<Scalar>>& out, const Options<Scalar>& options, int threads) {
  out.resize(problems.size());
  if (approximations.size() != problems.size()) {
    std::fill(out.begin(), out.end(), Solution<Scalar>());  // each: invalid_input
    return;
  }
  if (threads == 0) threads = hardware_threads();
  parallel_for(problems.size(), threads, [&](std::size_t i) {
    if (approximations[i].to_vector().allFinite()) {
      // solve_compact() straight into out[i] (no copy of the record)
      if (!detail::solve_compact_plain(problems[i], approximations[i], options, out[i]))
        out[i] = detail::solve_solution(problems[i], approximations[i], options);
      return;
    }
    out[i] = Solution<Scalar>();
    if constexpr (std::is_floating_point<Scalar>::value) {
      Options<Scalar> o = options;
      o.store_residuals = false;
      o.store_history = false;
      out[i] = Solution<Scalar>(solve(problems[i], o));
    }
  });
}

template <typename Scalar>
std::vector<Solution<Scalar>> solve_batch(
    const std::vector<Problem<Scalar>>& problems,
    const std::vector<ExteriorOrientation<Scalar>>& approximations, const Options<Scalar>& options,
    int threads) {
  std::vector<Solution<Scalar>> out;
  solve_batch(problems, approximations, out, options, threads);
  return out;
}

}  // namespace resection
