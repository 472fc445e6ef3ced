#pragma once
/// \file batch.hpp
/// Many independent resections: solve_compact(), the Solution of solve() without the Report's
/// heap-allocated parts, and solve_batch(), which runs it over a batch of problems in a pool of
/// standard-library threads (parallel.hpp).
///
/// solve_compact() of the plain model (ModelKind::plain) from an approximation makes no heap
/// allocation: the checks, the fixed-size Gauss–Newton and the precision run on the stack.
/// Whatever it cannot settle on that path (another model, an adjustment that fails or fits so
/// poorly that solve() tries the closed-form start as well, no redundancy) goes through solve()
/// itself, and the Solution part of its Report is returned: the answer is always solve()'s.

#include <vector>

#include "config.hpp"
#include "parallel.hpp"
#include "solve.hpp"

namespace resection {

/// The Solution of solve(problem, approximation, options): status, estimate, iterations and
/// precision (both covariances) of the exterior orientation, with no message, residuals or
/// history. No heap allocation for the plain model when the adjustment converges with a
/// plausible fit and redundancy > 0.
template <typename Scalar>
Solution<Scalar> solve_compact(const Problem<Scalar>& problem,
                               const ExteriorOrientation<Scalar>& approximation,
                               const Options<Scalar>& options = {});

/// solve_compact() of every problem from its approximation (approximations[i] for
/// problems[i]), on `threads` threads (0: hardware_threads()), into out[i] (resized to the
/// number of problems; a vector kept from one batch to the next costs no allocation and no
/// first touch of its memory). An approximation with a non-finite value means "none": that
/// problem is solved from the closed-form start (solve(problem, options)). The sizes of the
/// two input vectors must agree; otherwise every result is invalid_input.
template <typename Scalar>
void solve_batch(const std::vector<Problem<Scalar>>& problems,
                 const std::vector<ExteriorOrientation<Scalar>>& approximations,
                 std::vector<Solution<Scalar>>& out, const Options<Scalar>& options = {},
                 int threads = 1);

/// solve_batch() into a new vector, in input order.
template <typename Scalar>
std::vector<Solution<Scalar>> solve_batch(
    const std::vector<Problem<Scalar>>& problems,
    const std::vector<ExteriorOrientation<Scalar>>& approximations,
    const Options<Scalar>& options = {}, int threads = 1);

#ifdef RESECTION_PRECOMPILED
extern template Solution<double> solve_compact<double>(const Problem<double>&,
                                                       const ExteriorOrientation<double>&,
                                                       const Options<double>&);
extern template void solve_batch<double>(const std::vector<Problem<double>>&,
                                         const std::vector<ExteriorOrientation<double>>&,
                                         std::vector<Solution<double>>&, const Options<double>&,
                                         int);
extern template std::vector<Solution<double>> solve_batch<double>(
    const std::vector<Problem<double>>&, const std::vector<ExteriorOrientation<double>>&,
    const Options<double>&, int);
#endif

}  // namespace resection

#ifndef RESECTION_PRECOMPILED
#include "impl/batch_inl.hpp"
#endif
