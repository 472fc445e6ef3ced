#pragma once
/// \file batch.hpp
/// Many independent resections: solve_compact(), the Solution of solve() without the Report's
/// heap-allocated parts, and solve_batch(), which runs it over a batch of problems in a pool of
/// standard-library threads (parallel_for()).
///
/// solve_compact() of the seed's model (is_plain()) from an approximation makes no heap
/// allocation: the checks, the fixed-size Gauss–Newton and the precision run on the stack.
/// Whatever it cannot settle on that path (another model, an adjustment that fails or fits so
/// poorly that solve() tries the closed-form start as well, no redundancy) goes through solve()
/// itself, and the Solution part of its Report is returned: the answer is always solve()'s.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "solve.hpp"

namespace resection {

namespace detail {

/// The fast path of solve_compact() into s: the seed's model (is_plain()) from a finite
/// approximation, converged with a plausible fit and redundancy > 0. True when it settled the
/// problem (then every field of s is written, whatever s held before); false when solve() must
/// (s then partly written). No heap allocation.
template <typename Scalar>
bool solve_compact_plain(const Problem<Scalar>& problem,
                         const ExteriorOrientation<Scalar>& approximation,
                         const Options<Scalar>& options, Solution<Scalar>& s) {
  PointScan<Scalar> scan;
  if (!approximation.to_vector().allFinite() || !check_problem(problem, options, &scan).ok() ||
      !scan.plain)
    return false;
  describe_problem(problem, scan, s);  // counts, redundancy, relative_precision
  if (s.precision.redundancy <= 0) return false;
  s.approximation = approximation;
  s.approximation_source = ApproximationSource::given;
  ResectionModel<Scalar> model(problem, scan.centroid);
  std::vector<GaussNewtonIteration<Scalar, kNumEop>>* no_history = nullptr;
  // estimate, rcond, iterations and every field of the precision
  const auto gn = adjust_plain(problem, scan, approximation, options, s, model, no_history);
  if (gn.status != GaussNewtonStatus::converged) return false;
  s.status = converged_status(options, model, gn, &s.point);
  return s.usable() && !poor_fit(options, s);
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

/// Asks the processor to start loading into its cache the first 8 KiB of `problem`'s points and
/// the result record `out` (GCC and Clang; elsewhere nothing). solve_batch() does it for the next
/// problem while it solves one: a batch far larger than the cache otherwise waits for memory at
/// the first pass over each problem (the point scan), its slowest part.
template <typename Scalar>
void prefetch(const Problem<Scalar>& problem, const Solution<Scalar>& out) {
#if defined(__GNUC__)
  const char* p = reinterpret_cast<const char*>(problem.points.data());
  const std::size_t bytes =
      std::min<std::size_t>(problem.points.size() * sizeof(ControlPoint<Scalar>), 8192);
  for (std::size_t b = 0; b < bytes; b += 64) __builtin_prefetch(p + b);
  const char* o = reinterpret_cast<const char*>(&out);
  for (std::size_t b = 0; b < sizeof out; b += 64) __builtin_prefetch(o + b, 1);
#else
  (void)problem;
  (void)out;
#endif
}

}  // namespace detail

/// The Solution of solve(problem, approximation, options): status, estimate, iterations and
/// precision (both covariances) of the exterior orientation, with no message, residuals or
/// history. No heap allocation for the seed's model when the adjustment converges with a
/// plausible fit and redundancy > 0.
template <typename Scalar>
Solution<Scalar> solve_compact(const Problem<Scalar>& problem,
                               const ExteriorOrientation<Scalar>& approximation,
                               const Options<Scalar>& options = {}) {
  Solution<Scalar> s;
  if (detail::solve_compact_plain(problem, approximation, options, s)) return s;
  return detail::solve_solution(problem, approximation, options);
}

/// Calls f(i) for i = 0 … count − 1 on `threads` threads (≤ 1: on the calling thread), each
/// taking the next chunk of indices from a shared counter (guided: the chunks shrink as the
/// work runs out), so that uneven problems and uneven threads balance.
/// The calls for different i must be independent. An exception thrown by f stops the loop and
/// is rethrown on the calling thread.
template <class F>
void parallel_for(std::size_t count, int threads, F&& f) {
  if (threads <= 1 || count < 2) {
    for (std::size_t i = 0; i < count; ++i) f(i);
    return;
  }
  const std::size_t workers = std::min<std::size_t>(std::size_t(threads), count);
  // Guided chunks: a quarter of each worker's share of what is left, at least
  // count / (256·workers) (and 1): large ones first (few atomic operations), then smaller
  // and smaller, so that the workers finish within about one small chunk of each other.
  const std::size_t min_chunk = std::max<std::size_t>(1, count / (256 * workers));
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&]() {
    try {
      for (;;) {
        std::size_t begin = next.load(std::memory_order_relaxed);
        std::size_t size = 0;
        do {
          if (begin >= count || stop.load(std::memory_order_relaxed)) return;
          size = std::max(min_chunk, (count - begin) / (4 * workers));
        } while (!next.compare_exchange_weak(begin, begin + size));
        const std::size_t end = std::min(count, begin + size);
        for (std::size_t i = begin; i < end; ++i) f(i);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      stop = true;
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  for (std::size_t t = 1; t < workers; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

/// The number of hardware threads (at least 1).
inline int hardware_threads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : int(n);
}

/// solve_compact() of every problem from its approximation (approximations[i] for
/// problems[i]), on `threads` threads (0: hardware_threads()), into out[i] (resized to the
/// number of problems; a vector kept from one batch to the next costs no allocation and no
/// first touch of its memory). An approximation with a non-finite value means "none": that
/// problem is solved from the closed-form start (solve(problem, options); double only). The
/// sizes of the two input vectors must agree; otherwise every result is invalid_input.
template <typename Scalar>
void solve_batch(const std::vector<Problem<Scalar>>& problems,
                 const std::vector<ExteriorOrientation<Scalar>>& approximations,
                 std::vector<Solution<Scalar>>& out, const Options<Scalar>& options = {},
                 int threads = 1) {
  out.resize(problems.size());
  if (approximations.size() != problems.size()) {
    std::fill(out.begin(), out.end(), Solution<Scalar>());  // each: invalid_input
    return;
  }
  if (threads == 0) threads = hardware_threads();
  parallel_for(problems.size(), threads, [&](std::size_t i) {
    if (i + 1 < problems.size()) detail::prefetch(problems[i + 1], out[i + 1]);
    if (approximations[i].to_vector().allFinite()) {
      // solve_compact() straight into out[i] (no copy of the record)
      if (!detail::solve_compact_plain(problems[i], approximations[i], options, out[i]))
        out[i] = detail::solve_solution(problems[i], approximations[i], options);
      return;
    }
    out[i] = Solution<Scalar>();
    if constexpr (std::is_same<Scalar, double>::value) {
      Options<Scalar> o = options;
      o.store_residuals = false;
      o.store_history = false;
      out[i] = Solution<Scalar>(solve(problems[i], o));
    }
  });
}

/// solve_batch() into a new vector, in input order.
template <typename Scalar>
std::vector<Solution<Scalar>> solve_batch(
    const std::vector<Problem<Scalar>>& problems,
    const std::vector<ExteriorOrientation<Scalar>>& approximations,
    const Options<Scalar>& options = {}, int threads = 1) {
  std::vector<Solution<Scalar>> out;
  solve_batch(problems, approximations, out, options, threads);
  return out;
}

}  // namespace resection
