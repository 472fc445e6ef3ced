// quality.hpp: redundancy numbers, w-test, MDB and external reliability on the seven-point exercise
// (figures computed independently, issue 3) and on synthetic scenes; Qvv against a dense
// computation; external reliability against re-solving with the bias applied; the false-alarm
// rate of the w-test (Monte Carlo with fixed seeds).

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <resection/quality.hpp>
#include <resection/statistics.hpp>

#include "support/eigen_matchers.hpp"
#include "support/exercise.hpp"
#include "support/reference_solver.hpp"
#include "support/sanitizer.hpp"
#include "support/scenes.hpp"

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("the exercise: redundancy numbers, w, MDB and the global test", "[quality]") {
  const auto problem = testdata::exercise_problem();
  const auto report = resection::solve(problem, testdata::exercise_approximation());
  REQUIRE(report.usable());
  const auto q = resection::assess(problem, report);
  REQUIRE(q.computed);
  CHECK_THAT(q.points[0].redundancy(0), WithinAbs(0.74663, 1e-5));
  CHECK_THAT(q.points[0].redundancy(1), WithinAbs(0.62680, 1e-5));
  CHECK_THAT(q.points[5].redundancy(0), WithinAbs(0.25189, 1e-5));
  CHECK_THAT(q.points[5].redundancy(1), WithinAbs(0.51853, 1e-5));
  double sum = 0;
  for (const auto& p : q.points) sum += p.redundancy.sum();
  CHECK_THAT(sum, WithinAbs(8.0, 1e-6));
  CHECK_THAT(q.points[3].w(0), WithinAbs(-2.1029, 1e-4));
  CHECK_THAT(q.points[3].w(1), WithinAbs(-0.1168, 1e-4));
  CHECK(q.worst_point == 3);
  CHECK(q.worst_coordinate == 0);
  for (const auto& p : q.points) CHECK_FALSE(p.flagged);  // no blunder at α0 = 0.001
  CHECK_THAT(q.critical, WithinRel(3.2905, 1e-4));
  // The issue's ∇ of point 1, 1.9119 mm (x) and 2.0866 mm (y), was computed with δ0 = 4.13;
  // with δ0 = z(0.9995) + z(0.80) = 4.13215 it scales by 4.13215/4.13.
  CHECK_THAT(q.points[0].mdb(0), WithinRel(1.9119 * q.delta0 / 4.13, 1e-4));
  CHECK_THAT(q.points[0].mdb(1), WithinRel(2.0866 * q.delta0 / 4.13, 1e-4));
  // Global test: vᵀPv = 4.4595 inside [2.180, 17.535].
  CHECK(q.global.defined);
  CHECK(q.global.dof == 8);
  CHECK_THAT(q.global.statistic, WithinAbs(4.4595, 1e-4));
  CHECK_THAT(q.global.lower, WithinAbs(2.180, 1e-3));
  CHECK_THAT(q.global.upper, WithinAbs(17.535, 1e-3));
  CHECK(q.global.passed);
  // The flagged correlations: X0 with φ (0.9909) and Y0 with ω.
  REQUIRE(q.high_correlations.size() == 2);
  CHECK(q.high_correlations[0].i == resection::kX0);
  CHECK(q.high_correlations[0].j == resection::kPhi);
  CHECK_THAT(q.high_correlations[0].rho, WithinAbs(0.9909, 1e-4));
  CHECK(q.high_correlations[1].i == resection::kY0);
  CHECK(q.high_correlations[1].j == resection::kOmega);
  CHECK(q.high_correlations[0].why.find("near-vertical") != std::string::npos);
}

TEST_CASE("assess() refuses the report of another problem, in every build", "[quality]") {
  // Before, a report of 7 points assessed with a problem of 6 (or of other parameters) read
  // past the ends of its matrices: an assertion in Debug, a heap overflow with -DNDEBUG.
  const auto problem = testdata::exercise_problem();
  const auto report = resection::solve(problem, testdata::exercise_approximation());
  REQUIRE(report.usable());
  auto fewer = problem;
  fewer.points.pop_back();
  auto more = problem;
  more.points.push_back(problem.points.front());
  auto calibrating = problem;
  calibrating.estimate[0] = true;  // f
  auto holding = problem;
  holding.fixed[2] = true;  // Z0
  const std::pair<const resection::Problem<double>*, const char*> others[] = {
      {&fewer, "7 residuals for 6 control points"},
      {&more, "7 residuals for 8 control points"},
      {&calibrating, "parameters are not this problem's"},
      {&holding, "parameters are not this problem's"}};
  for (const auto& [other, words] : others) {
    INFO(words);
    const auto q = resection::assess(*other, report);
    CHECK_FALSE(q.computed);
    CHECK(q.message.find(words) != std::string::npos);
    CHECK(q.points.empty());
    const resection::PointAssessor<double> assessor(*other, report);
    CHECK_FALSE(assessor.valid());
  }
  CHECK(resection::assess(problem, report).computed);  // its own problem
}

TEST_CASE("the sum of the redundancy numbers is n - u on many scenes", "[quality]") {
  for (unsigned seed = 1; seed <= 30; ++seed) {
    const int n = 4 + int(seed % 20);
    const auto s = testdata::near_vertical(n, seed, 0.005);
    const auto report = resection::solve(s.problem, s.approximation);
    REQUIRE(report.usable());
    const auto q = resection::assess(s.problem, report);
    double sum = 0;
    for (const auto& p : q.points) {
      sum += p.redundancy.sum();
      CHECK(p.redundancy.minCoeff() >= 0.0);
      CHECK(p.redundancy.maxCoeff() <= 1.0);
    }
    CHECK_THAT(sum, WithinAbs(2.0 * n - 6.0, 1e-6));
  }
}

TEST_CASE("Qvv blocks equal the dense Qll - A N^-1 A^T", "[quality]") {
  const auto s = testdata::near_vertical(9, 77, 0.005);
  const auto report = resection::solve(s.problem, s.approximation);
  REQUIRE(report.usable());
  const auto q = resection::assess(s.problem, report);
  // Dense design matrix by central differences of the test's own projection.
  const int n = int(s.problem.points.size());
  Eigen::MatrixXd A(2 * n, 6);
  const reference::Vec6 x = report.estimate.to_vector();
  const auto& io = s.problem.interior;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 6; ++j) {
      const double h = j < 3 ? 1e-4 : 1e-8;
      reference::Vec6 xp = x, xm = x;
      xp(j) += h;
      xm(j) -= h;
      A.block<2, 1>(2 * i, j) =
          (reference::project(xp, io.f, io.x0, io.y0, s.problem.points[std::size_t(i)].ground) -
           reference::project(xm, io.f, io.x0, io.y0, s.problem.points[std::size_t(i)].ground)) /
          (2 * h);
    }
  const double var = s.problem.image_sigma(0) * s.problem.image_sigma(0);
  const Eigen::MatrixXd N = A.transpose() * A / var;
  const Eigen::MatrixXd Qvv =
      var * Eigen::MatrixXd::Identity(2 * n, 2 * n) - A * N.inverse() * A.transpose();
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 2; ++k) {
      CHECK_THAT(q.points[std::size_t(i)].redundancy(k),
                 WithinAbs(Qvv(2 * i + k, 2 * i + k) / var, 1e-6));
      CHECK_THAT(q.points[std::size_t(i)].w(k), WithinRel(report.residuals[std::size_t(i)](k) /
                                                              std::sqrt(Qvv(2 * i + k, 2 * i + k)),
                                                          1e-5));
    }
}

TEST_CASE("external reliability equals the change of a solve with the bias applied", "[quality]") {
  const auto s = testdata::near_vertical(10, 5, 0.0);
  const auto clean = resection::solve(s.problem, s.approximation);
  REQUIRE(clean.usable());
  const auto q = resection::assess(s.problem, clean);
  for (std::size_t i : {std::size_t(0), std::size_t(4), std::size_t(9)})
    for (int k = 0; k < 2; ++k) {
      auto biased = s.problem;
      biased.points[i].image(k) += q.points[i].mdb(k);
      const auto b = resection::solve(biased, s.approximation);
      REQUIRE(b.usable());
      const reference::Vec6 change = b.estimate.to_vector() - clean.estimate.to_vector();
      const reference::Vec6 predicted = q.points[i].external.col(k);
      // Linear prediction of a nonlinear change: agree to a few parts in a thousand.
      CHECK((change - predicted)
                .cwiseQuotient(clean.precision.std_dev_apriori)
                .cwiseAbs()
                .maxCoeff() <
            2e-3 *
                (1.0 +
                 predicted.cwiseQuotient(clean.precision.std_dev_apriori).cwiseAbs().maxCoeff()));
      // A hundredth of the bias: the nonlinear part of the change shrinks by 10⁴, so the
      // prediction (divided by 100) must agree to 10⁻⁴ of it.
      auto nudged = s.problem;
      nudged.points[i].image(k) += 0.01 * q.points[i].mdb(k);
      const auto bn = resection::solve(nudged, s.approximation);
      REQUIRE(bn.usable());
      const reference::Vec6 change_n =
          (bn.estimate.to_vector() - clean.estimate.to_vector()) / 0.01;
      const double scale =
          predicted.cwiseQuotient(clean.precision.std_dev_apriori).cwiseAbs().maxCoeff();
      CHECK((change_n - predicted)
                .cwiseQuotient(clean.precision.std_dev_apriori)
                .cwiseAbs()
                .maxCoeff() < 1e-4 * scale);
      // And the bias is just detectable: its w is about δ0·√r/√r... w = ∇·r/√(σ²r) = δ0 at power 50
      // %.
      const auto qb = resection::assess(biased, b);
      CHECK_THAT(std::abs(qb.points[i].w(k)), WithinRel(q.delta0, 1e-2));
    }
}

TEST_CASE("Pope's tau option", "[quality]") {
  const auto problem = testdata::exercise_problem();
  const auto report = resection::solve(problem, testdata::exercise_approximation());
  resection::QualityOptions<double> o;
  o.tau_test = true;
  const auto q = resection::assess(problem, report, o);
  CHECK(q.tau_test);
  CHECK_THAT(q.points[3].tau(0), WithinRel(-2.1029 / std::sqrt(0.557436), 1e-4));
  CHECK_THAT(q.critical, WithinRel(resection::stats::tau_critical(8, 0.001), 1e-12));
}

TEST_CASE("no redundancy: every r is 0, nothing is tested, every MDB is infinite", "[quality]") {
  // Three points and six parameters: n = u, so Qvv = 0 (the adjusted observations are the
  // observed ones); Σ − A·Q·Aᵀ leaves only rounding, which must not pass for a redundancy.
  auto problem = testdata::exercise_problem();
  problem.points.resize(3);
  const auto report = resection::solve(problem, testdata::exercise_approximation());
  REQUIRE(report.usable());
  REQUIRE(report.precision.redundancy == 0);
  const auto q = resection::assess(problem, report);
  REQUIRE(q.points.size() == 3);
  for (const auto& pq : q.points) {
    for (int k = 0; k < 2; ++k) {
      CHECK(pq.redundancy(k) == 0.0);
      CHECK(std::isnan(pq.w(k)));
      CHECK(std::isnan(pq.tau(k)));
      CHECK(std::isinf(pq.mdb(k)));
    }
    CHECK_FALSE(pq.flagged);
  }
  CHECK(q.worst_point == -1);
  CHECK(q.num_flagged == 0);
  CHECK_FALSE(q.global.defined);
}

TEST_CASE("not computed for an unusable adjustment", "[quality]") {
  auto problem = testdata::exercise_problem();
  resection::Options<double> o;
  o.gauss_newton.max_iterations = 1;
  const auto report = resection::solve(problem, testdata::exercise_approximation(), o);
  const auto q = resection::assess(problem, report);
  CHECK_FALSE(q.computed);
  CHECK(q.message.find("not usable") != std::string::npos);
}

TEST_CASE("false alarms of the w-test on clean scenes: rate alpha0 within 30 percent",
          "[quality][monte_carlo]") {
  // 6000 seeded scenes of 12 points: 144 000 observations, 144 expected alarms at α0 = 0.001
  // (standard deviation 12; ±30 % is ±43). Under ASan a twentieth of them, without the rate.
  long alarms = 0, observations = 0;
  for (unsigned seed = 1; seed <= 6000 / testdata::kSceneShare; ++seed) {
    const auto s = testdata::near_vertical(12, 100000 + seed, 0.005);
    const auto report = resection::solve(s.problem, s.approximation);
    REQUIRE(report.usable());
    const auto q = resection::assess(s.problem, report);
    for (const auto& p : q.points)
      for (int k = 0; k < 2; ++k) {
        ++observations;
        if (std::abs(p.w(k)) > q.critical) ++alarms;
      }
  }
  const double rate = double(alarms) / double(observations);
  INFO("alarms " << alarms << " of " << observations);
  if (testdata::kSceneShare > 1) return;
  CHECK(rate > 0.7 * 0.001);
  CHECK(rate < 1.3 * 0.001);
}

namespace {
// a == b, or both NaN.
bool same(double a, double b) {
  return a == b || (std::isnan(a) && std::isnan(b));
}
template <class M>
bool same(const M& a, const M& b) {
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (!same(a.data()[i], b.data()[i])) return false;
  return true;
}
bool same(const resection::PointQuality<double>& a, const resection::PointQuality<double>& b) {
  return same(a.redundancy, b.redundancy) && same(a.w, b.w) && same(a.tau, b.tau) &&
         same(a.mdb, b.mdb) && same(a.external, b.external) &&
         same(a.external_max, b.external_max) && a.flagged == b.flagged;
}
}  // namespace

TEST_CASE("PointAssessor gives assess()'s records one at a time; store_points = false keeps none",
          "[quality]") {
  // Scenes of the fixed-size path (the plain model, w and τ) and of the general one (weighted
  // ground points), each with a blunder so that some points are flagged.
  struct Case {
    const char* name;
    resection::Problem<double> problem;
    resection::ExteriorOrientation<double> approximation;
    bool tau;
    bool blunder;  // one point 40σ off: flagged
  };
  std::vector<Case> cases;
  {
    auto s = testdata::near_vertical(30, 11, 0.005);
    s.problem.points[7].image(1) += 0.2;  // 40σ
    cases.push_back({"plain model, w", s.problem, s.approximation, false, true});
    cases.push_back({"plain model, tau", s.problem, s.approximation, true, true});
    s.problem.ground_sigma << 0.05, 0.05, 0.1;
    cases.push_back({"weighted ground points", s.problem, s.approximation, false, true});
  }
  cases.push_back({"the exercise", testdata::exercise_problem(), testdata::exercise_approximation(),
                   false, false});
  for (const auto& c : cases) {
    SECTION(c.name) {
      const auto report = resection::solve(c.problem, c.approximation);
      REQUIRE(report.usable());
      resection::QualityOptions<double> o;
      o.tau_test = c.tau;
      const auto q = resection::assess(c.problem, report, o);
      REQUIRE(q.computed);
      REQUIRE(q.points.size() == c.problem.points.size());
      o.store_points = false;
      const auto lean = resection::assess(c.problem, report, o);
      CHECK(lean.computed);
      CHECK(lean.points.empty());
      CHECK(lean.worst_point == q.worst_point);
      CHECK(lean.worst_coordinate == q.worst_coordinate);
      CHECK(same(lean.worst_statistic, q.worst_statistic));
      CHECK(same(lean.critical, q.critical));
      CHECK(same(lean.delta0, q.delta0));
      std::size_t flagged = 0;
      const resection::PointAssessor<double> assessor(c.problem, report, o);
      REQUIRE(assessor.valid());
      for (std::size_t i = 0; i < q.points.size(); ++i) {
        const auto& pq = q.points[i];
        // The flag from its definition: |w| (or |τ|) of x or y beyond the critical value.
        const auto& t = c.tau ? pq.tau : pq.w;
        const bool beyond = std::abs(t(0)) > q.critical || std::abs(t(1)) > q.critical;
        CHECK(pq.flagged == beyond);
        flagged += beyond ? 1 : 0;
        // external_max from its definition: max_jk |external_jk| / σ_j (a-priori).
        double em = 0;
        for (int j = 0; j < 6; ++j)
          for (int k = 0; k < 2; ++k)
            em = std::max(em, std::abs(pq.external(j, k)) / report.precision.std_dev_apriori(j));
        CHECK(pq.external_max == em);
        CHECK(same(assessor.point(i), pq));
        const auto tests = assessor.tests(i);
        CHECK((same(tests.redundancy, pq.redundancy) && same(tests.w, pq.w) &&
               same(tests.tau, pq.tau) && tests.flagged == pq.flagged));
      }
      CHECK((flagged >= 1) == c.blunder);
      CHECK(q.num_flagged == flagged);
      CHECK(lean.num_flagged == flagged);
    }
  }
  SECTION("not valid for an unusable report") {
    const auto problem = testdata::exercise_problem();
    resection::Report<double> unusable;
    CHECK_FALSE(resection::PointAssessor<double>(problem, unusable).valid());
  }
}

// Issue 23: without an a-priori σ no test may compare with a σ nobody gave. The exercise with
// unit weights (σ = 1 mm implied) against the same exercise with σ = 0.40 mm: the estimate is
// the same; τ = v/(σ̂0·√Qvv) does not depend on the scale of the weights, so it must equal the
// τ of the σ-given adjustment; ∇ = δ0·σ̂0·σ/√r must be the σ-given ∇ (δ0·0.40/√r) times the
// reference's σ̂0 = √0.557436 = 0.746617 (σ̂0 of unit weights = 0.40 mm · 0.746617).
TEST_CASE("without sigma: no global test, Pope's tau, the MDB from the data's own sigma0",
          "[quality]") {
  const auto given = testdata::exercise_problem();
  auto unit = given;
  unit.sigma_given = false;
  unit.image_sigma << 1.0, 1.0;
  const auto rg = resection::solve(given, testdata::exercise_approximation());
  const auto ru = resection::solve(unit, testdata::exercise_approximation());
  REQUIRE(rg.usable());
  REQUIRE(ru.usable());
  CHECK(ru.relative_precision);
  CHECK_FALSE(rg.relative_precision);
  resection::QualityOptions<double> tau;
  tau.tau_test = true;
  const auto qg = resection::assess(given, rg, tau);
  const auto qu = resection::assess(unit, ru);  // tau_test not asked: taken anyway
  REQUIRE(qu.computed);
  CHECK_FALSE(qu.global.defined);
  CHECK(qu.global.relative);
  CHECK(std::isnan(qu.global.statistic));
  CHECK(qg.global.defined);
  CHECK(qu.tau_test);
  CHECK_THAT(qu.critical, WithinRel(double(resection::stats::tau_critical(8, 0.001)), 1e-12));
  const double s0 = std::sqrt(testdata::Reference::sigma0_squared);
  for (std::size_t i = 0; i < 7; ++i)
    for (int k = 0; k < 2; ++k) {
      CHECK_THAT(qu.points[i].tau(k), WithinAbs(qg.points[i].tau(k), 1e-6));
      CHECK_THAT(qu.points[i].mdb(k), WithinRel(qg.points[i].mdb(k) * s0, 1e-5));
    }
  CHECK_THAT(qu.points[0].external_max, WithinRel(qg.points[0].external_max, 1e-6));
  CHECK(qu.worst_statistic == qu.points[std::size_t(qu.worst_point)].tau(qu.worst_coordinate));
}

// Every point with its own σ (sx sy columns) and no `sigma` keyword: the weights are absolute,
// so the global test is made, with the reference's vᵀPv = 4.459490 for σ = 0.40 mm.
TEST_CASE("every point with its own sigma is not a relative precision", "[quality]") {
  auto problem = testdata::exercise_problem();
  problem.sigma_given = false;
  problem.image_sigma << 1.0, 1.0;
  for (auto& p : problem.points) p.sigma << 0.40, 0.40;
  const auto report = resection::solve(problem, testdata::exercise_approximation());
  REQUIRE(report.usable());
  CHECK_FALSE(report.relative_precision);
  const auto q = resection::assess(problem, report);
  CHECK(q.global.defined);
  CHECK_FALSE(q.tau_test);
  CHECK_THAT(q.global.statistic, WithinRel(testdata::Reference::vtpv, 1e-6));
  problem.points[3].sigma.setConstant(std::numeric_limits<double>::quiet_NaN());  // one without
  CHECK(resection::solve(problem, testdata::exercise_approximation()).relative_precision);
}
