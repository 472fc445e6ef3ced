// solve() for float: the whole pipeline instantiated for another scalar, header-only (the
// precompiled library holds double only). Built with RESECTION_HEADER_ONLY_TESTS.

#include <catch2/catch.hpp>
#include <resection/impl/solve_inl.hpp>
#include <resection/solve.hpp>

#include "support/exercise.hpp"

using resection::Status;
using testdata::Reference;

TEST_CASE("solve compiles for float", "[solve]") {
  // float runs out of digits before the double tolerances: looser ones, same answer.
  resection::Problem<float> p;
  const auto pd = testdata::exercise_problem();
  p.interior.f = 153.010f;
  p.image_sigma << 0.4f, 0.4f;
  p.sigma_given = true;
  for (const auto& c : pd.points) {
    resection::ControlPoint<float> q;
    q.id = c.id;
    q.image = c.image.cast<float>();
    q.ground = c.ground.cast<float>();
    p.points.push_back(q);
  }
  resection::Options<float> o;
  o.position_tolerance = 1e-2f;
  o.angle_tolerance = 1e-5f;
  const auto r = resection::solve(p, testdata::exercise_approximation().cast<float>(), o);
  REQUIRE(r.status == Status::converged);
  CHECK_THAT(double(r.estimate.position.x()), Catch::Matchers::WithinAbs(Reference::X0, 0.05));
}
