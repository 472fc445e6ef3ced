// statistics.hpp: normal, χ² and Student t quantiles against published tables (4 significant
// digits), CDF/quantile round trips, Pope's τ and Baarda's δ0.

#include <catch2/catch.hpp>
#include <cmath>
#include <resection/statistics.hpp>

namespace st = resection::stats;
using Catch::Matchers::WithinRel;

TEST_CASE("normal quantiles against the table", "[statistics]") {
  CHECK_THAT(st::normal_quantile(0.975), WithinRel(1.95996, 1e-5));
  CHECK_THAT(st::normal_quantile(0.995), WithinRel(2.57583, 1e-5));
  CHECK_THAT(st::normal_quantile(0.9995), WithinRel(3.29053, 1e-5));
  CHECK_THAT(st::normal_quantile(0.80), WithinRel(0.841621, 1e-5));
  CHECK_THAT(st::normal_quantile(0.95), WithinRel(1.64485, 1e-5));
  CHECK_THAT(st::normal_quantile(1e-10), WithinRel(-6.36134, 1e-5));
  CHECK(st::normal_quantile(0.5) == Approx(0.0).margin(1e-15));
  CHECK(std::isnan(st::normal_quantile(0.0)));
  CHECK(std::isnan(st::normal_quantile(1.5)));
  for (double p : {1e-12, 0.001, 0.2, 0.5, 0.7, 0.999, 1 - 1e-12})
    CHECK(st::normal_cdf(st::normal_quantile(p)) == Approx(p).epsilon(1e-12));
}

TEST_CASE("chi-square quantiles against the table", "[statistics]") {
  // Abramowitz & Stegun, table 26.8 (and any statistics textbook), 4 significant digits.
  CHECK_THAT(st::chi2_quantile(0.025, 8), WithinRel(2.180, 5e-4));
  CHECK_THAT(st::chi2_quantile(0.975, 8), WithinRel(17.535, 5e-5));
  CHECK_THAT(st::chi2_quantile(0.95, 1), WithinRel(3.841, 5e-4));
  CHECK_THAT(st::chi2_quantile(0.05, 10), WithinRel(3.940, 5e-4));
  CHECK_THAT(st::chi2_quantile(0.99, 5), WithinRel(15.086, 5e-5));
  CHECK_THAT(st::chi2_quantile(0.5, 2), WithinRel(1.386, 5e-4));
  CHECK_THAT(st::chi2_quantile(0.975, 100), WithinRel(129.561, 5e-5));
  CHECK_THAT(st::chi2_quantile(0.005, 30), WithinRel(13.787, 5e-5));
  CHECK_THAT(st::chi2_quantile(0.001, 1), WithinRel(1.571e-6, 5e-4));
  for (double dof : {1.0, 2.0, 7.0, 54.0, 1000.0})
    for (double p : {0.001, 0.025, 0.5, 0.975, 0.999})
      CHECK(st::chi2_cdf(st::chi2_quantile(p, dof), dof) == Approx(p).epsilon(1e-10));
}

TEST_CASE("Student t quantiles against the table", "[statistics]") {
  CHECK_THAT(st::student_t_quantile(0.975, 1), WithinRel(12.706, 5e-5));
  CHECK_THAT(st::student_t_quantile(0.975, 10), WithinRel(2.228, 5e-4));
  CHECK_THAT(st::student_t_quantile(0.995, 5), WithinRel(4.032, 5e-4));
  CHECK_THAT(st::student_t_quantile(0.95, 30), WithinRel(1.697, 5e-4));
  CHECK(st::student_t_quantile(0.025, 10) == Approx(-st::student_t_quantile(0.975, 10)));
}

TEST_CASE("Pope's tau critical value and Baarda's delta0", "[statistics]") {
  // δ0(α0 = 0.001, β = 0.80) = 3.2905 + 0.8416.
  CHECK_THAT(st::baarda_delta0(0.001, 0.80), WithinRel(4.1321, 5e-5));
  // τ ≤ √r, and τ → z for large redundancy.
  for (int r : {2, 3, 8, 30}) CHECK(st::tau_critical(r, 0.001) < std::sqrt(double(r)));
  CHECK_THAT(st::tau_critical(100000, 0.05), WithinRel(1.95996, 1e-4));
  // τ with r = 2 is the residual of a 2-observation problem: |τ| = 1 for both, so any
  // critical value must lie below √2 and above 1 (at small α).
  CHECK(st::tau_critical(2, 0.001) > 1.0);
  CHECK(std::isnan(st::tau_critical(1, 0.05)));
  // Definition, checked with the t quantile: τ = t√r/√(r − 1 + t²).
  const double t = st::student_t_quantile(1 - 0.0005, 7);
  CHECK_THAT(st::tau_critical(8, 0.001),
             WithinRel(t * std::sqrt(8.0) / std::sqrt(7.0 + t * t), 1e-12));
}
