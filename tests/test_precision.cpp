// precision.hpp: σ̂0², both covariances, standard deviations and correlations from N⁻¹.

#include <catch2/catch.hpp>
#include <cmath>
#include <resection/precision.hpp>

TEST_CASE("precision from a known cofactor matrix", "[precision]") {
  Eigen::Matrix2d Q;
  Q << 4.0, 1.2, 1.2, 9.0;  // σ0²-scaled cofactors: std 2 and 3, ρ = 1.2/6 = 0.2
  const auto p = resection::compute_precision<double, 2>(Q, 18.0, 8);
  CHECK(p.redundancy == 8);
  CHECK(p.vtpv == 18.0);
  CHECK(p.sigma0_squared == Approx(2.25));
  CHECK(p.std_dev_apriori(0) == Approx(2.0));
  CHECK(p.std_dev_apriori(1) == Approx(3.0));
  CHECK(p.std_dev(0) == Approx(2.0 * 1.5));  // σ̂0 = 1.5
  CHECK(p.std_dev(1) == Approx(3.0 * 1.5));
  CHECK(p.covariance(0, 1) == Approx(1.2 * 2.25));
  CHECK(p.covariance_apriori(0, 1) == Approx(1.2));
  CHECK(p.correlation(0, 1) == Approx(0.2));
  CHECK(p.correlation(1, 0) == Approx(0.2));
  CHECK(p.correlation(0, 0) == Approx(1.0));
}

TEST_CASE("no redundancy: sigma0 and the a-posteriori covariance are undefined", "[precision]") {
  const Eigen::Matrix2d Q = Eigen::Vector2d(1.0, 4.0).asDiagonal();
  const auto p = resection::compute_precision<double, 2>(Q, 0.0, 0);
  CHECK(std::isnan(p.sigma0_squared));
  CHECK(std::isnan(p.std_dev(0)));
  CHECK(std::isnan(p.covariance(1, 1)));
  CHECK(p.std_dev_apriori(1) == Approx(2.0));
}

TEST_CASE("a default Precision is not computed", "[precision]") {
  const resection::Precision<double, 6> p;
  CHECK(std::isnan(p.sigma0_squared));
  CHECK(std::isnan(p.vtpv));
  CHECK(p.redundancy == 0);
}
