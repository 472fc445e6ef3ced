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

TEST_CASE("float arrays read in place give the float records' answer", "[solve][arrays]") {
  const auto pd = testdata::exercise_problem();
  resection::Problem<float> records;
  records.interior.f = 153.010f;
  records.image_sigma << 0.4f, 0.4f;
  records.sigma_given = true;
  Eigen::Matrix<float, Eigen::Dynamic, 2, Eigen::RowMajor> image(Eigen::Index(pd.points.size()), 2);
  Eigen::Matrix<float, Eigen::Dynamic, 3> ground(Eigen::Index(pd.points.size()), 3);  // col-major
  for (std::size_t i = 0; i < pd.points.size(); ++i) {
    resection::ControlPoint<float> q;
    q.id = pd.points[i].id;
    q.image = pd.points[i].image.cast<float>();
    q.ground = pd.points[i].ground.cast<float>();
    records.points.push_back(q);
    image.row(Eigen::Index(i)) = q.image.transpose();
    ground.row(Eigen::Index(i)) = q.ground.transpose();
  }
  resection::Problem<float> arrays = records;
  arrays.points.clear();
  arrays.arrays.image = image;
  arrays.arrays.ground = ground;
  resection::Options<float> o;
  o.position_tolerance = 1e-2f;
  o.angle_tolerance = 1e-5f;
  const auto start = testdata::exercise_approximation().cast<float>();
  const auto a = resection::solve(arrays, start, o);
  const auto r = resection::solve(records, start, o);
  REQUIRE(a.usable());
  REQUIRE(r.usable());
  CHECK(a.estimate.to_vector() == r.estimate.to_vector());  // the same arithmetic
  const Reference ref;
  CHECK(double(a.estimate.position.x()) == Approx(ref.X0).margin(0.05));
}
