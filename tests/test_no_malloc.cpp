// The fixed-size 6-parameter path allocates nothing on Eigen's heap: the whole adjustment runs
// with Eigen's run-time allocation check armed (EIGEN_RUNTIME_NO_MALLOC, own executable so the
// macro is the same in every translation unit that sees Eigen).

#define EIGEN_RUNTIME_NO_MALLOC
#include <catch2/catch.hpp>
#include <resection/solve.hpp>

#include "support/exercise.hpp"

TEST_CASE("the seed's fixed-size adjustment makes no Eigen heap allocation",
          "[gauss_newton][no_malloc]") {
  const auto problem = testdata::exercise_problem();
  const auto approx = testdata::exercise_approximation();
  resection::Options<double> options;
  resection::Report<double> r;
  resection::detail::PointScan<double> scan;
  REQUIRE(resection::detail::precheck(problem, options, r, &scan));
  r.residuals.reserve(problem.points.size());
  Eigen::internal::set_is_malloc_allowed(false);
  resection::detail::adjust_plain(problem, scan, approx, options, r);
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(r.status == resection::Status::converged);
}
