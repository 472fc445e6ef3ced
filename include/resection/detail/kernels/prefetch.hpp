#pragma once
/// \file detail/kernels/prefetch.hpp
/// Kernel: solve_batch() asks the processor to start loading the next problem while it solves
/// one (the reference: it does not).

#include <algorithm>
#include <cstddef>

#include "../../observations.hpp"
#include "../../solve.hpp"
#include "switches.hpp"

namespace resection::detail::kernels {

/// Asks the processor to start loading into its cache the first 8 KiB of `problem`'s points and
/// the result record `out` (GCC and Clang; elsewhere nothing). solve_batch() does it for the next
/// problem while it solves one: a batch far larger than the cache otherwise waits for memory at
/// the first pass over each problem (the point scan), its slowest part.
template <typename Scalar>
void prefetch(const Problem<Scalar>& problem, const Solution<Scalar>& out) {
  if (kSwitchable && !switches().prefetch) return;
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

}  // namespace resection::detail::kernels
