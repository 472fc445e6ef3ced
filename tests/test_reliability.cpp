// Reliability: Monte-Carlo validation of the predicted precision, simulate(), and a stress run
// of random (and nasty) problems through solve().

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <random>
#include <resection/detail/weak_geometry.hpp>
#include <resection/resection.hpp>
#include <resection/simulation.hpp>
#include <string>
#include <vector>

#include "support/sanitizer.hpp"
#include "support/scenes.hpp"

using resection::deg_to_rad;
using resection::ExteriorOrientation;
using resection::Problem;
using resection::Status;

namespace {

// Empirical statistics of a set of 6-vectors.
struct Scatter {
  Eigen::Matrix<double, 6, 1> mean = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> std_dev;
  Eigen::Matrix<double, 6, 6> correlation;
};

Scatter scatter(const std::vector<Eigen::Matrix<double, 6, 1>>& e) {
  Scatter s;
  for (const auto& x : e) s.mean += x;
  s.mean /= double(e.size());
  Eigen::Matrix<double, 6, 6> C = Eigen::Matrix<double, 6, 6>::Zero();
  for (const auto& x : e) C += (x - s.mean) * (x - s.mean).transpose();
  C /= double(e.size() - 1);
  s.std_dev = C.diagonal().cwiseSqrt();
  s.correlation = C.array() / (s.std_dev * s.std_dev.transpose()).array();
  return s;
}

}  // namespace

// For a seeded scene of each kind, 10 000 realisations of Gaussian noise (σ = 0.005 mm, the σ of
// the weights) on the exact projections, each adjusted from the truth: the scatter of the
// estimates must be the a-priori covariance σ0²·N⁻¹ the adjustment predicts, σ̂0² must average
// 1 and the global test must reject at its level α.
TEST_CASE("Monte-Carlo: empirical precision = predicted σ0²·N⁻¹, E(σ̂0²) = 1, test level = α",
          "[monte_carlo][precision]") {
  const char* const kinds[] = {"near-vertical aerial", "oblique", "close range"};
  const int runs = 10000;
  const double alpha = 0.05;
  for (int kind = 0; kind < 3; ++kind) {
    INFO("scene: " << kinds[kind]);
    std::mt19937 rng(1000 + unsigned(kind));
    const testdata::Scene s = testdata::random_scene(kind, 12, rng, 0.0);
    resection::Options<double> o = s.options;
    o.store_history = false;
    o.store_residuals = false;
    o.closed_form_fallback = false;
    const auto predicted = resection::solve(s.problem, s.truth, o);
    REQUIRE(predicted.usable());
    const int r = predicted.precision.redundancy;
    REQUIRE(r == 2 * 12 - 6);
    const double lower = resection::stats::chi2_quantile(alpha / 2, r);
    const double upper = resection::stats::chi2_quantile(1 - alpha / 2, r);
    std::normal_distribution<double> G(0.0, 0.005);
    std::vector<Eigen::Matrix<double, 6, 1>> errors;
    double s0 = 0;
    int rejected = 0;
    for (int k = 0; k < runs; ++k) {
      Problem<double> noisy = s.problem;
      for (auto& p : noisy.points) p.image += Eigen::Vector2d(G(rng), G(rng));
      const auto e = resection::solve(noisy, s.truth, o);
      REQUIRE(e.usable());
      Eigen::Matrix<double, 6, 1> d = e.estimate.to_vector() - s.truth.to_vector();
      for (int j = 3; j < 6; ++j) d(j) = resection::wrap_angle(d(j));
      errors.push_back(d);
      s0 += e.precision.sigma0_squared;
      rejected += (e.precision.vtpv < lower || e.precision.vtpv > upper) ? 1 : 0;
    }
    const Scatter sc = scatter(errors);
    for (int j = 0; j < 6; ++j) {
      INFO("parameter " << resection::eop_names[std::size_t(j)] << ": empirical " << sc.std_dev(j)
                        << ", predicted " << predicted.precision.std_dev_apriori(j));
      CHECK(sc.std_dev(j) / predicted.precision.std_dev_apriori(j) == Approx(1.0).margin(0.05));
      // No bias beyond sampling: |mean| within 4 standard errors.
      CHECK(std::abs(sc.mean(j)) < 4 * sc.std_dev(j) / std::sqrt(double(runs)));
      for (int i = 0; i < j; ++i)
        CHECK(sc.correlation(i, j) == Approx(predicted.precision.correlation(i, j)).margin(0.05));
    }
    CHECK(s0 / runs == Approx(1.0).margin(0.03));
    CHECK(double(rejected) / runs == Approx(alpha).margin(0.01));
  }
}

TEST_CASE("simulate(): predicted against empirical precision of a user's configuration",
          "[monte_carlo][simulate]") {
  std::mt19937 rng(7);
  testdata::Scene s = testdata::random_scene(0, 9, rng, 0.0);
  resection::SimulationOptions<double> so;
  // Under ASan a twentieth of the runs, and the statistics are checked in release only.
  const int runs = 3000 / testdata::kSceneShare;
  const bool statistics = testdata::kSceneShare == 1;
  so.runs = runs;
  so.seed = 11;

  SECTION("photo coordinates only; the same numbers on 1 and 2 threads") {
    const auto a = resection::simulate(s.problem, s.truth, so);
    REQUIRE(a.ok());
    CHECK(a.runs == runs);
    CHECK(a.usable_runs == runs);
    CHECK(a.redundancy == 12);
    REQUIRE(a.parameter_index.size() == 6);
    // The prediction is the a-priori covariance of the noise-free adjustment.
    resection::Options<double> o;
    const auto exact = resection::solve(s.problem, s.truth, o);
    for (int j = 0; j < 6; ++j) {
      CHECK(a.predicted_std_dev(j) == Approx(exact.precision.std_dev_apriori(j)).epsilon(1e-6));
      if (statistics)
        CHECK(a.empirical_std_dev(j) / a.predicted_std_dev(j) == Approx(1).margin(0.08));
    }
    if (statistics) {
      CHECK(a.mean_sigma0_squared == Approx(1).margin(0.05));
      CHECK(a.rejection_rate == Approx(0.05).margin(0.015));
    }
    so.threads = 2;
    const auto b = resection::simulate(s.problem, s.truth, so);
    CHECK(b.empirical_std_dev == a.empirical_std_dev);
    CHECK(b.mean_sigma0_squared == a.mean_sigma0_squared);
    so.seed = 12;
    const auto c = resection::simulate(s.problem, s.truth, so);
    CHECK(c.empirical_std_dev != a.empirical_std_dev);
  }

  SECTION("correlated photo coordinates, weighted ground points and priors are drawn too") {
    for (std::size_t i = 0; i < s.problem.points.size(); ++i) {
      auto& p = s.problem.points[i];
      p.sigma << 0.004, 0.007;
      p.rho = i % 2 ? 0.6 : -0.4;
    }
    s.problem.ground_sigma << 0.05, 0.05, 0.1;
    s.problem.prior << s.truth.position, s.truth.omega, s.truth.phi, s.truth.kappa;
    s.problem.prior_sigma << 0.3, 0.3, 0.3, 1e-4, 1e-4, 1e-4;
    const auto a = resection::simulate(s.problem, s.truth, so);
    REQUIRE(a.ok());
    CHECK(a.usable_runs == runs);
    CHECK(a.redundancy == 2 * 9 + 3 * 9 + 6 - 6 - 3 * 9);
    if (statistics) {
      for (int j = 0; j < 6; ++j)
        CHECK(a.empirical_std_dev(j) / a.predicted_std_dev(j) == Approx(1).margin(0.08));
      CHECK(a.mean_sigma0_squared == Approx(1).margin(0.05));
    }
    // Without the noise on the ground points the scatter would be too small: it is drawn.
    s.problem.ground_sigma.setZero();
    const auto without = resection::simulate(s.problem, s.truth, so);
    REQUIRE(without.ok());
    CHECK(without.predicted_std_dev(0) < 0.9 * a.predicted_std_dev(0));
  }

  SECTION("an unusable configuration is reported, not simulated") {
    s.problem.points.resize(2);
    const auto a = resection::simulate(s.problem, s.truth, so);
    CHECK_FALSE(a.ok());
    CHECK(a.status == Status::too_few_points);
    CHECK(a.usable_runs == 0);
  }
}

TEST_CASE("status gimbal_lock at phi = ±90°, converged just outside", "[solve][status]") {
  // A close-range camera looking along the ground X axis (φ = 90° − ε): ω and κ turn about the
  // same axis as ε → 0, so N loses rank there.
  for (const double sign : {1.0, -1.0})
    for (const double eps_deg : {0.5, 0.01, 1e-4, 0.0}) {
      INFO("phi = " << sign * (90 - eps_deg) << "°");
      std::mt19937 rng(3);
      std::uniform_real_distribution<double> U(-1, 1);
      testdata::Scene s = testdata::random_scene(2, 0, rng, 0.0);
      s.truth.phi = sign * deg_to_rad(90.0 - eps_deg);
      const Eigen::Matrix3d M =
          resection::rotation_matrix(s.truth.omega, s.truth.phi, s.truth.kappa);
      for (int i = 0; i < 15; ++i) {
        resection::ControlPoint<double> c;
        c.id = std::to_string(i + 1);
        const Eigen::Vector3d ray =
            M.transpose() * Eigen::Vector3d(0.5 * U(rng), 0.5 * U(rng), -1).normalized();
        c.ground = s.truth.position + (5 + 10 * (U(rng) + 1)) * ray;
        c.image = resection::project(s.truth, s.problem.interior, c.ground);
        s.problem.points.push_back(c);
      }
      ExteriorOrientation<double> start = s.truth;
      start.position += Eigen::Vector3d(0.3, -0.2, 0.1);
      start.omega += 0.01;
      start.kappa -= 0.01;
      for (const auto& r : {resection::solve(s.problem, start, s.options),
                            resection::solve(s.problem, s.options)}) {
        INFO(r.message);
        if (eps_deg >= 0.5) {
          CHECK(r.status == Status::converged);
          CHECK((r.estimate.position - s.truth.position).norm() < 1e-6);
        } else if (eps_deg >= 0.01) {  // either still well enough conditioned, or named
          CHECK((r.status == Status::converged || r.status == Status::gimbal_lock));
        } else {
          CHECK(r.status == Status::gimbal_lock);
          CHECK_FALSE(r.usable());
          CHECK(r.message.find("gimbal lock") != std::string::npos);
        }
      }
    }
}

TEST_CASE("weak geometry: eigenvalues, the plane's normal, the danger cylinder's offset",
          "[solve][status]") {
  using resection::detail::GeometryFigures;
  // S = R·diag(9, 4, 1e-6)·Rᵀ: the eigenvalues are the diagonal, the normal R's third column.
  const Eigen::Matrix3d R = resection::rotation_matrix(0.3, -0.7, 1.9);
  const Eigen::Matrix3d S = R * Eigen::Vector3d(9, 4, 1e-6).asDiagonal() * R.transpose();
  const Eigen::Vector3d l = resection::detail::symmetric_eigenvalues(S);
  CHECK(l(0) == Approx(9).epsilon(1e-12));
  CHECK(l(1) == Approx(4).epsilon(1e-12));
  CHECK(l(2) == Approx(1e-6).margin(1e-12));
  const Eigen::Vector3d n = resection::detail::eigenvector(S, l(2));
  CHECK(std::abs(n.dot(R.col(2))) == Approx(1).epsilon(1e-9));
  CHECK(resection::detail::symmetric_eigenvalues(Eigen::Matrix3d(2 * Eigen::Matrix3d::Identity()))
            .isApprox(Eigen::Vector3d::Constant(2)));

  // Three points on the circle of radius 50 about (10, 20, 5) in a plane tilted about X by
  // 30°; a camera on the normal through the centre, then 3 m outside the cylinder.
  const Eigen::Vector3d c(10, 20, 5);
  const Eigen::Matrix3d T = resection::rotation_matrix(resection::deg_to_rad(30.0), 0.0, 0.0);
  Problem<double> pb;
  for (double t : {0.2, 2.3, 4.1}) {
    resection::ControlPoint<double> p;
    p.ground = c + T.transpose() * Eigen::Vector3d(50 * std::cos(t), 50 * std::sin(t), 0);
    pb.points.push_back(p);
  }
  const Eigen::Vector3d axis = T.transpose() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d out = T.transpose() * Eigen::Vector3d(53, 0, 0);
  GeometryFigures<double> g;
  resection::detail::measure_cylinder(pb, Eigen::Vector3d(c + 400 * axis + out), g);
  CHECK(g.cylinder_radius == Approx(50).epsilon(1e-12));
  CHECK(g.cylinder_offset == Approx(3).epsilon(1e-9));
  resection::detail::measure_spread(pb, g);
  CHECK(g.relief == Approx(0).margin(1e-7));
  CHECK(std::abs(g.normal.dot(axis)) == Approx(1).epsilon(1e-9));
}

namespace {

// A random problem for the stress test: any of the scenes of random_scene(), or a degenerate or
// extreme one, with or without an approximation (NaN: none).
struct StressCase {
  Problem<double> problem;
  ExteriorOrientation<double> approximation;
  int kind = 0;
};

StressCase stress_case(std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  std::uniform_int_distribution<int> pick(0, 11);
  StressCase c;
  c.kind = pick(rng);
  const int n = std::uniform_int_distribution<int>(0, 25)(rng);
  testdata::Scene s = testdata::random_scene(c.kind % 3, std::max(n, 3), rng, 0.005 * (U(rng) + 1));
  auto& pb = s.problem;
  const double big = std::pow(10.0, 7 * (U(rng) + 1) / 2);  // offsets up to 10⁷ m
  const Eigen::Vector3d shift(big * U(rng), big * U(rng), big * U(rng) / 100);
  for (auto& p : pb.points) p.ground += shift;
  s.truth.position += shift;
  switch (c.kind) {
    case 3: {  // f from 1 mm to 10 m, the photo coordinates scaled with it
      const double f = std::pow(10.0, 4 * (U(rng) + 1) / 2);
      for (auto& p : pb.points) p.image *= f / pb.interior.f;
      pb.image_sigma *= f / pb.interior.f;
      pb.interior.f = f;
      break;
    }
    case 4:  // nearly collinear ground points
      for (auto& p : pb.points)
        p.ground = pb.points[0].ground + U(rng) * Eigen::Vector3d(300, 200, 10) +
                   1e-6 * Eigen::Vector3d(U(rng), U(rng), 0);
      break;
    case 5:  // some points behind the camera
      for (auto& p : pb.points)
        if (U(rng) > 0.5) p.ground = 2 * s.truth.position - p.ground;
      break;
    case 6:  // extreme but finite values
      for (auto& p : pb.points) {
        if (U(rng) > 0.7) p.image *= 1e150;
        if (U(rng) > 0.8) p.ground(std::size_t(rng() % 3)) = 1e300 * U(rng);
      }
      break;
    case 7:  // all photo points nearly at one place
      for (auto& p : pb.points) p.image = pb.points[0].image + 1e-9 * Eigen::Vector2d(U(rng), 0);
      break;
    case 8:  // φ near ±90°
      s.truth.phi = (U(rng) > 0 ? 1 : -1) * deg_to_rad(90 - 1e-3 * (U(rng) + 1));
      for (auto& p : pb.points) p.image = resection::project(s.truth, pb.interior, p.ground);
      break;
    case 9:  // random garbage coordinates
      for (auto& p : pb.points) {
        p.image = 100 * Eigen::Vector2d(U(rng), U(rng));
        p.ground = 1e4 * Eigen::Vector3d(U(rng), U(rng), U(rng));
      }
      break;
    case 10:  // coincident ground points
      for (auto& p : pb.points) p.ground = pb.points[0].ground;
      break;
    default:
      break;
  }
  if (n < 3) pb.points.resize(std::size_t(n));
  const double a = U(rng);
  if (a < -0.3) {
    c.approximation = ExteriorOrientation<double>::from_vector(
        Eigen::Matrix<double, 6, 1>::Constant(std::numeric_limits<double>::quiet_NaN()));
  } else {
    c.approximation = s.truth;
    c.approximation.position += (a > 0.8 ? 1e4 : 10.0) * Eigen::Vector3d(U(rng), U(rng), U(rng));
    c.approximation.kappa += (a > 0.8 ? 3.0 : 0.05) * U(rng);
  }
  c.problem = std::move(pb);
  return c;
}

// The count of the stress run: RESECTION_STRESS_COUNT, else a default that keeps CI short.
int stress_count() {
  if (const char* e = std::getenv("RESECTION_STRESS_COUNT")) return std::atoi(e);
#ifdef NDEBUG
  return 20000;
#else
  return 1000;  // sanitizer build
#endif
}

}  // namespace

TEST_CASE("stress: random and nasty problems never give a usable report with non-finite numbers",
          "[stress]") {
  const int count = stress_count();
  std::mt19937 rng(20261213);
  std::vector<int> by_status(resection::kNumStatus, 0);
  resection::Options<double> o;
  o.store_history = false;
  for (int t = 0; t < count; ++t) {
    const StressCase c = stress_case(rng);
    const bool given = c.approximation.to_vector().allFinite();
    const auto r =
        given ? resection::solve(c.problem, c.approximation, o) : resection::solve(c.problem, o);
    ++by_status[std::size_t(r.status)];
    if (!r.usable()) {
      if (r.message.empty()) FAIL("case " << t << ": no message for " << to_string(r.status));
      continue;
    }
    const auto& p = r.precision;
    const bool finite =
        r.estimate.to_vector().allFinite() && std::isfinite(p.vtpv) &&
        p.covariance_apriori.allFinite() && p.std_dev_apriori.allFinite() &&
        (p.redundancy == 0 || (std::isfinite(p.sigma0_squared) && p.covariance.allFinite())) &&
        std::isfinite(r.rcond) && r.rcond > 0 &&
        std::abs(r.estimate.omega) <= resection::pi<double>() &&
        std::abs(r.estimate.phi) <= resection::pi<double>() &&
        std::abs(r.estimate.kappa) <= resection::pi<double>();
    bool residuals = true;
    for (const auto& v : r.residuals) residuals = residuals && v.allFinite();
    if (!finite || !residuals)
      FAIL("case " << t << " (kind " << c.kind << "): usable with a non-finite number or an "
                   << "angle out of range: phi = " << r.estimate.phi << ", rcond = " << r.rcond
                   << ", std devs " << p.std_dev_apriori.transpose() << ", residuals "
                   << residuals);
    const auto q = resection::assess(c.problem, r);
    if (!q.computed || (p.redundancy > 0 && !std::isfinite(q.global.statistic)))
      FAIL("case " << t << ": the quality control of a usable report failed: " << q.message);
  }
  std::string summary;
  for (std::size_t k = 0; k < by_status.size(); ++k)
    if (by_status[k] > 0)
      summary += std::string(" ") + to_string(Status(k)) + " " + std::to_string(by_status[k]);
  WARN(count << " problems:" << summary);
  // The run covers the statuses it is meant to (not only trivial successes).
  CHECK(by_status[std::size_t(Status::converged)] > count / 4);
  CHECK(by_status[std::size_t(Status::gimbal_lock)] > 0);
  CHECK(by_status[std::size_t(Status::too_few_points)] > 0);
  CHECK(by_status[std::size_t(Status::collinear_points)] > 0);
}
