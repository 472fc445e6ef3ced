// The fixed-size 6-parameter path allocates nothing on the heap: the adjustment runs with
// Eigen's run-time allocation check armed (EIGEN_RUNTIME_NO_MALLOC, own executable so the
// macro is the same in every translation unit that sees Eigen), and a counting replacement of
// the global operator new sees no call at all during solve_compact().

#define EIGEN_RUNTIME_NO_MALLOC
#include <atomic>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <new>
#include <resection/batch.hpp>
#include <resection/solve.hpp>
#include <vector>

#include "support/exercise.hpp"
#include "support/scenes.hpp"

// AddressSanitizer brings its own operator new; the counting one is for the plain builds (the
// release preset), where it replaces the global one for the whole executable.
#include "support/sanitizer.hpp"

#ifndef RESECTION_TEST_ASAN
namespace {
std::atomic<long> allocations{0};  // calls of operator new since the last reset
}  // namespace

[[gnu::noinline]] void* operator new(std::size_t size) {
  ++allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
[[gnu::noinline]] void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

TEST_CASE("the counting allocator counts", "[no_malloc]") {
  allocations = 0;
  {
    std::vector<double> v(100);
    v[7] = 1;
    CHECK(v[7] == 1.0);
  }
  CHECK(allocations.load() == 1);  // the vector's buffer
}

#endif  // RESECTION_TEST_ASAN

TEST_CASE("the plain model's fixed-size adjustment makes no Eigen heap allocation",
          "[gauss_newton][no_malloc]") {
  const auto problem = testdata::exercise_problem();
  const auto approx = testdata::exercise_approximation();
  resection::Options<double> options;
  resection::Report<double> r;
  resection::detail::PointScan<double> scan;
  REQUIRE(resection::detail::precheck(problem, options, r, &scan));
  r.residuals.reserve(problem.points.size());
  r.history.reserve(std::size_t(options.gauss_newton.max_iterations));
  Eigen::internal::set_is_malloc_allowed(false);
  resection::detail::adjust_plain(problem, scan, approx, options, r);
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(r.status == resection::Status::converged);
}

// Under ASan only Eigen's check runs (the sanitizer owns operator new).
TEST_CASE("solve_compact() of the plain model makes no heap allocation at all",
          "[batch][no_malloc]") {
  const auto exercise = testdata::exercise_problem();
  const auto approx = testdata::exercise_approximation();
  const auto big = testdata::near_vertical(30000, 5, 0.005);  // with the subsample start
  for (const auto* c : {&exercise, &big.problem}) {
    const auto& start = c == &exercise ? approx : big.approximation;
#ifndef RESECTION_TEST_ASAN
    allocations = 0;
#endif
    Eigen::internal::set_is_malloc_allowed(false);
    const auto s = resection::solve_compact(*c, start);
    Eigen::internal::set_is_malloc_allowed(true);
#ifndef RESECTION_TEST_ASAN
    const long count = allocations.load();
    CHECK(count == 0);
#endif
    CHECK(s.status == resection::Status::converged);
    CHECK(s.precision.std_dev.allFinite());
  }
  // The caller's arrays (an array of structs {x, y, X, Y, Z}) are read in place: no copy.
  struct Observation {
    double x, y, X, Y, Z;
  };
  std::vector<Observation> obs;
  for (const auto& c : big.problem.points)
    obs.push_back({c.image.x(), c.image.y(), c.ground.x(), c.ground.y(), c.ground.z()});
  resection::Problem<double> arrays = big.problem;
  arrays.points.clear();
  const auto stride = std::ptrdiff_t(sizeof(Observation));
  arrays.arrays.image = resection::StridedRows<double, 2>(&obs[0].x, obs.size(), stride);
  arrays.arrays.ground = resection::StridedRows<double, 3>(&obs[0].X, obs.size(), stride);
#ifndef RESECTION_TEST_ASAN
  allocations = 0;
#endif
  Eigen::internal::set_is_malloc_allowed(false);
  const auto s = resection::solve_compact(arrays, big.approximation);
  Eigen::internal::set_is_malloc_allowed(true);
#ifndef RESECTION_TEST_ASAN
  CHECK(allocations.load() == 0);
#endif
  CHECK(s.status == resection::Status::converged);
  CHECK((s.estimate.position - big.truth.position).norm() < 0.1);
#ifndef RESECTION_TEST_ASAN
  // The counter is live: solve() (a Report with message, residuals and history) allocates.
  allocations = 0;
  const auto r = resection::solve(exercise, approx);
  CHECK(allocations.load() > 0);
  CHECK(r.usable());
#endif
}
