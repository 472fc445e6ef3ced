// Issue 5: lens distortion, per-point weights, weighted ground control (Schur complement),
// check points, priors, fixed parameters and self-calibration.

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <resection/distortion.hpp>
#include <resection/models/general_model.hpp>
#include <resection/quality.hpp>
#include <resection/solve.hpp>

#include "support/exercise.hpp"
#include "support/reference_solver.hpp"
#include "support/sanitizer.hpp"
#include "support/scenes.hpp"

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using resection::deg_to_rad;
using resection::InteriorOrientation;
using resection::Problem;
using resection::Status;

namespace {

InteriorOrientation<double> lens() {
  InteriorOrientation<double> io;
  io.f = 35.2;
  io.x0 = 0.11;
  io.y0 = -0.07;
  io.K1 = 8e-5;
  io.K2 = -6e-8;
  io.K3 = 3e-11;
  io.P1 = 4e-6;
  io.P2 = -7e-6;
  io.B1 = 2e-4;
  io.B2 = -1e-4;
  return io;
}

// A close-range scene: a camera 20 m in front of a façade-like block of points with 6 m of
// depth, the photo points of a 36 × 24 mm format computed with the lens `io` (noise σ, seeded).
struct CloseRange {
  Problem<double> problem;
  resection::ExteriorOrientation<double> truth, approximation;
};

CloseRange close_range(const InteriorOrientation<double>& io, int n, unsigned seed, double noise) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  std::normal_distribution<double> G(0, 1);
  CloseRange s;
  s.problem.interior = io;
  s.problem.image_sigma.setConstant(noise > 0 ? noise : 0.001);
  s.problem.sigma_given = true;
  // Looking along +Y (ω = 90°): the image frame's −z axis points to +Y.
  s.truth =
      resection::ExteriorOrientation<double>::from_degrees(1000.3, 2000.7, 101.2, 88.0, 3.0, -2.0);
  const resection::Collinearity<double> cam(s.truth, io);
  while (int(s.problem.points.size()) < n) {
    const Eigen::Vector3d X(1000 + 9 * U(rng), 2020 + 3 * U(rng), 101 + 6 * U(rng));
    const Eigen::Vector2d xy = cam(X);
    if (std::abs(xy.x() - io.x0) > 17 || std::abs(xy.y() - io.y0) > 11.5) continue;
    resection::ControlPoint<double> p;
    p.id = "C" + std::to_string(s.problem.points.size() + 1);
    p.ground = X;
    p.image = xy + noise * Eigen::Vector2d(G(rng), G(rng));
    s.problem.points.push_back(p);
  }
  s.approximation = s.truth;
  s.approximation.position += Eigen::Vector3d(0.8, -1.1, 0.6);
  s.approximation.omega += deg_to_rad(1.5);
  s.approximation.kappa -= deg_to_rad(2.0);
  return s;
}

}  // namespace

TEST_CASE("distortion: derivatives and inversion", "[distortion]") {
  const auto io = lens();
  const Eigen::Vector2d u(12.3, -8.1);
  const double h = 1e-6;
  Eigen::Matrix2d num;
  for (int j = 0; j < 2; ++j) {
    Eigen::Vector2d up = u, um = u;
    up(j) += h, um(j) -= h;
    num.col(j) = (resection::distortion(io, up) - resection::distortion(io, um)) / (2 * h);
  }
  CHECK((resection::distortion_du(io, u) - num).cwiseAbs().maxCoeff() < 1e-9);
  // Δ is linear in the seven coefficients.
  Eigen::Matrix<double, 7, 1> k;
  k << io.K1, io.K2, io.K3, io.P1, io.P2, io.B1, io.B2;
  CHECK((resection::distortion_dk(u) * k - resection::distortion(io, u)).norm() < 1e-15);
  // The formula of the issue, written out once more.
  const double x = u(0), y = u(1), r2 = x * x + y * y;
  const double radial = io.K1 * r2 + io.K2 * r2 * r2 + io.K3 * r2 * r2 * r2;
  const double dx =
      x * radial + io.P1 * (r2 + 2 * x * x) + 2 * io.P2 * x * y + io.B1 * x + io.B2 * y;
  const double dy = y * radial + io.P2 * (r2 + 2 * y * y) + 2 * io.P1 * x * y;
  CHECK_THAT(resection::distortion(io, u).x(), WithinAbs(dx, 1e-15));
  CHECK_THAT(resection::distortion(io, u).y(), WithinAbs(dy, 1e-15));
  // distort() inverts u + Δ(u) = p.
  const Eigen::Vector2d p = u + resection::distortion(io, u);
  Eigen::Vector2d back;
  REQUIRE(resection::distort(io, p, back));
  CHECK((back - u).norm() < 1e-12);
  // K1 > 0: the observed point lies nearer the principal point than the ideal one (barrel).
  InteriorOrientation<double> barrel;
  barrel.f = 35;
  barrel.K1 = 1e-4;
  Eigen::Vector2d obs;
  REQUIRE(resection::distort(barrel, Eigen::Vector2d(15, 0), obs));
  CHECK(obs.x() < 15);
}

TEST_CASE("collinearity with distortion: the Jacobian against central differences",
          "[distortion][collinearity]") {
  const auto s = close_range(lens(), 5, 3, 0);
  const resection::Collinearity<double> cam(s.truth, s.problem.interior);
  for (const auto& p : s.problem.points) {
    resection::Matrix26<double> J;
    const Eigen::Vector2d F = cam.project(p.ground, J);
    CHECK((F - cam(p.ground)).norm() < 1e-12);
    // u + Δ(u) equals the pin-hole projection.
    InteriorOrientation<double> pin;
    pin.f = s.problem.interior.f;
    pin.x0 = s.problem.interior.x0;
    pin.y0 = s.problem.interior.y0;
    const Eigen::Vector2d ideal = resection::project(s.truth, pin, p.ground);
    const Eigen::Vector2d u = F - Eigen::Vector2d(pin.x0, pin.y0);
    CHECK(
        (u + resection::distortion(s.problem.interior, u) + Eigen::Vector2d(pin.x0, pin.y0) - ideal)
            .norm() < 1e-11);
    for (int j = 0; j < 6; ++j) {
      const double h = j < 3 ? 1e-5 : 1e-8;
      auto e = s.truth.to_vector();
      auto ep = e, em = e;
      ep(j) += h, em(j) -= h;
      const Eigen::Vector2d d =
          (resection::project(resection::ExteriorOrientation<double>::from_vector(ep),
                              s.problem.interior, p.ground) -
           resection::project(resection::ExteriorOrientation<double>::from_vector(em),
                              s.problem.interior, p.ground)) /
          (2 * h);
      CHECK((J.col(j) - d).norm() < 1e-6 * (1 + d.norm()));
    }
  }
}

TEST_CASE("general model: ∂F/∂θ against central differences", "[distortion]") {
  const auto s = close_range(lens(), 4, 5, 0);
  resection::VectorTheta<double> t;
  t << s.truth.to_vector(), s.problem.interior.to_vector();
  using Model = resection::detail::GeneralModel<double>;
  for (const auto& p : s.problem.points) {
    Eigen::Vector2d F;
    Model::Jacobian J;
    REQUIRE(Model::project(s.problem.interior, t, p.ground, F, &J));
    // a camera model's forward distortion has no part in the photogrammetric camera
    CHECK(J.rightCols<resection::kNumForwardIop>().isZero(0));
    for (int k = 0; k < resection::kNumEop + resection::kNumPhotogrammetricIop; ++k) {
      // Steps that move the image by about 1e-6 mm at r ≈ 20 mm.
      const double r = 20;
      const double steps[] = {1e-5,
                              1e-5,
                              1e-5,
                              1e-8,
                              1e-8,
                              1e-8,
                              1e-6,
                              1e-6,
                              1e-6,
                              1e-6 / std::pow(r, 3),
                              1e-6 / std::pow(r, 5),
                              1e-6 / std::pow(r, 7),
                              1e-6 / (r * r),
                              1e-6 / (r * r),
                              1e-6 / r,
                              1e-6 / r};
      const double h = steps[k];
      auto tp = t, tm = t;
      tp(k) += h, tm(k) -= h;
      Eigen::Vector2d Fp, Fm;
      REQUIRE(Model::project(s.problem.interior, tp, p.ground, Fp));
      REQUIRE(Model::project(s.problem.interior, tm, p.ground, Fm));
      const Eigen::Vector2d d = (Fp - Fm) / (2 * h);
      CHECK((J.col(k) - d).norm() <= 1e-5 * (1 + d.norm()));
    }
  }
}

TEST_CASE("a scene with known distortion is solved back to the truth", "[distortion][solve]") {
  const auto s = close_range(lens(), 12, 7, 0);
  const auto r = resection::solve(s.problem, s.approximation);
  REQUIRE(r.status == Status::converged);
  CHECK((r.estimate.position - s.truth.position).norm() < 1e-7);
  CHECK(std::abs(r.estimate.omega - s.truth.omega) < 1e-10);
  CHECK(std::abs(r.estimate.kappa - s.truth.kappa) < 1e-10);
  CHECK(r.precision.vtpv < 1e-12);
  // Ignoring the distortion leaves metres of error and a poor fit.
  auto plain = s.problem;
  plain.interior = InteriorOrientation<double>{lens().f, lens().x0, lens().y0};
  const auto r0 = resection::solve(plain, s.approximation);
  CHECK(r0.precision.vtpv > 1e3);
  // Without an approximation, the closed-form start works on the undistorted points.
  const auto rc = resection::solve(s.problem);
  REQUIRE(rc.status == Status::converged);
  CHECK((rc.estimate.position - s.truth.position).norm() < 1e-7);
}

TEST_CASE("the general path gives the exercise's answer", "[solve]") {
  // Per-point σ equal to the global one sends the exercise through the general model.
  auto p = testdata::exercise_problem();
  for (auto& c : p.points) c.sigma << 0.40, 0.40;
  REQUIRE(resection::model_kind(p) == resection::ModelKind::general);
  const auto r = resection::solve(p, testdata::exercise_approximation());
  REQUIRE(r.status == Status::converged);
  using R = testdata::Reference;
  CHECK_THAT(r.estimate.position.x(), WithinAbs(R::X0, 1e-5));
  CHECK_THAT(r.estimate.position.y(), WithinAbs(R::Y0, 1e-5));
  CHECK_THAT(r.estimate.position.z(), WithinAbs(R::Z0, 1e-5));
  CHECK_THAT(resection::rad_to_deg(r.estimate.kappa), WithinAbs(R::kappa_deg, 1e-7));
  CHECK_THAT(r.precision.vtpv, WithinRel(R::vtpv, 1e-6));
  for (int j = 0; j < 6; ++j)  // the reference quotes the angles' std devs in degrees
    CHECK_THAT(j < 3 ? r.precision.std_dev(j) : resection::rad_to_deg(r.precision.std_dev(j)),
               WithinRel(R::std_post[j], 1e-5));
  CHECK_THAT(r.residuals[3].x(), WithinAbs(R::vx_point4, 1e-6));
}

TEST_CASE("per-point covariance with correlation: the gradient vanishes at the solution",
          "[solve]") {
  auto s = testdata::near_vertical(15, 21, 0.01);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> U(0.5, 2.0), R(-0.6, 0.6);
  for (auto& c : s.problem.points) {
    c.sigma << 0.01 * U(rng), 0.01 * U(rng);
    c.rho = R(rng);
  }
  const auto r = resection::solve(s.problem, s.approximation);
  REQUIRE(r.status == Status::converged);
  // Objective written out here, its numerical gradient at the estimate.
  auto objective = [&](const Eigen::Matrix<double, 6, 1>& x) {
    double sum = 0;
    for (const auto& c : s.problem.points) {
      const Eigen::Vector2d v = reference::project(x, s.problem.interior.f, s.problem.interior.x0,
                                                   s.problem.interior.y0, c.ground) -
                                c.image;
      Eigen::Matrix2d S;
      S << c.sigma(0) * c.sigma(0), c.rho * c.sigma(0) * c.sigma(1),
          c.rho * c.sigma(0) * c.sigma(1), c.sigma(1) * c.sigma(1);
      sum += v.dot(S.inverse() * v);
    }
    return sum;
  };
  const Eigen::Matrix<double, 6, 1> x = r.estimate.to_vector();
  CHECK_THAT(objective(x), WithinRel(r.precision.vtpv, 1e-9));
  for (int j = 0; j < 6; ++j) {
    const double h = j < 3 ? 1e-3 : 1e-6;
    auto xp = x, xm = x;
    xp(j) += h, xm(j) -= h;
    // At the minimum the objective grows both ways by about the curvature, never less.
    CHECK(objective(xp) >= objective(x) - 1e-9);
    CHECK(objective(xm) >= objective(x) - 1e-9);
    CHECK(std::abs(objective(xp) - objective(xm)) / (2 * h) * h < 1e-6 * (1 + objective(x)));
  }
}

namespace {

// A second, independent implementation of weighted ground control: all ground points as
// parameters in full normal equations (6 + 3n unknowns, 2n + 3n observations), a numerical
// Jacobian, the projection of reference_solver.hpp and a dense inverse.
struct FullResult {
  Eigen::VectorXd x;
  Eigen::MatrixXd Q;  // N⁻¹ (6 + 3n)
  Eigen::MatrixXd A;  // design (5n × (6 + 3n)) at x
  Eigen::VectorXd w;  // diagonal of P
  double vtpv = 0;
};

FullResult full_normal_equations(const Problem<double>& p, const Eigen::Matrix<double, 6, 1>& x0,
                                 const Eigen::Vector3d& sg) {
  const int n = int(p.points.size());
  const int u = 6 + 3 * n;
  Eigen::VectorXd x(u);
  x.head<6>() = x0;
  for (int i = 0; i < n; ++i) x.segment<3>(6 + 3 * i) = p.points[i].ground;
  auto residuals = [&](const Eigen::VectorXd& y) {
    Eigen::VectorXd r(5 * n);
    for (int i = 0; i < n; ++i) {
      r.segment<2>(2 * i) = reference::project(y.head<6>(), p.interior.f, p.interior.x0,
                                               p.interior.y0, y.segment<3>(6 + 3 * i)) -
                            p.points[i].image;
      r.segment<3>(2 * n + 3 * i) = y.segment<3>(6 + 3 * i) - p.points[i].ground;
    }
    return r;
  };
  Eigen::VectorXd w(5 * n);
  for (int i = 0; i < n; ++i) {
    w.segment<2>(2 * i) = p.image_sigma.cwiseAbs2().cwiseInverse();
    w.segment<3>(2 * n + 3 * i) = sg.cwiseAbs2().cwiseInverse();
  }
  Eigen::MatrixXd A(5 * n, u);
  for (int it = 0; it < 30; ++it) {
    const Eigen::VectorXd r = residuals(x);
    for (int j = 0; j < u; ++j) {
      const double h = (j < 3 || j >= 6) ? 1e-4 : 1e-7;
      Eigen::VectorXd xp = x, xm = x;
      xp(j) += h, xm(j) -= h;
      A.col(j) = (residuals(xp) - residuals(xm)) / (2 * h);
    }
    const Eigen::MatrixXd N = A.transpose() * w.asDiagonal() * A;
    const Eigen::VectorXd dx = -N.ldlt().solve(A.transpose() * w.asDiagonal() * r);
    x += dx;
    if (dx.cwiseAbs().maxCoeff() < 1e-10) break;
  }
  FullResult out;
  out.x = x;
  const Eigen::VectorXd r = residuals(x);
  out.vtpv = r.dot(w.cwiseProduct(r));
  out.Q = (A.transpose() * w.asDiagonal() * A).inverse();
  out.A = A;
  out.w = w;
  return out;
}

}  // namespace

TEST_CASE("weighted ground control: sigma_ground 0 is the fixed-control answer, bit for bit",
          "[ground]") {
  const auto p = testdata::exercise_problem();
  auto q = p;
  q.ground_sigma.setZero();
  for (auto& c : q.points) c.ground_sigma.setZero();
  const auto a = resection::solve(p, testdata::exercise_approximation());
  const auto b = resection::solve(q, testdata::exercise_approximation());
  REQUIRE(a.status == Status::converged);
  CHECK(a.estimate.to_vector() == b.estimate.to_vector());
  CHECK(a.precision.covariance == b.precision.covariance);
  CHECK(b.ground.empty());
}

TEST_CASE(
    "weighted ground control matches full normal equations with the ground points as "
    "parameters",
    "[ground]") {
  auto p = testdata::exercise_problem();
  p.ground_sigma << 0.5, 0.5, 0.5;
  const auto r = resection::solve(p, testdata::exercise_approximation());
  REQUIRE(r.status == Status::converged);
  const auto full = full_normal_equations(p, testdata::exercise_approximation().to_vector(),
                                          Eigen::Vector3d(0.5, 0.5, 0.5));
  const int n = int(p.points.size());
  CHECK(r.precision.redundancy == 8);  // 14 + 21 observations, 6 + 21 unknowns
  CHECK_THAT(r.precision.vtpv, WithinRel(full.vtpv, 1e-6));
  CHECK((r.estimate.position - full.x.head<3>()).norm() < 1e-5);
  CHECK(std::abs(r.estimate.kappa - full.x(5)) < 1e-9);
  const double s02 = full.vtpv / 8;
  for (int j = 0; j < 6; ++j)
    CHECK_THAT(r.precision.std_dev(j), WithinRel(std::sqrt(s02 * full.Q(j, j)), 1e-4));
  REQUIRE(int(r.ground.size()) == n);
  for (int i = 0; i < n; ++i) {
    const auto& g = r.ground[std::size_t(i)];
    CHECK((g.adjusted - full.x.segment<3>(6 + 3 * i)).norm() < 1e-5);
    CHECK((g.residual - (full.x.segment<3>(6 + 3 * i) - p.points[std::size_t(i)].ground)).norm() <
          1e-5);
    for (int c = 0; c < 3; ++c)
      CHECK_THAT(g.std_dev(c),
                 WithinRel(std::sqrt(s02 * full.Q(6 + 3 * i + c, 6 + 3 * i + c)), 1e-4));
  }
  // The ground coordinates now absorb part of the misfit: vᵀPv drops below the fixed case.
  CHECK(r.precision.vtpv < testdata::Reference::vtpv);
  // Quality control through the Schur complement: the redundancy numbers and w of the photo
  // coordinates equal the dense Qvv = P⁻¹ − A·N⁻¹·Aᵀ of the full model.
  const auto q = resection::assess(p, r);
  REQUIRE(q.computed);
  const Eigen::MatrixXd Qvv =
      Eigen::MatrixXd(full.w.cwiseInverse().asDiagonal()) - full.A * full.Q * full.A.transpose();
  double sum_r = 0;
  for (int k = 0; k < 5 * n; ++k) sum_r += Qvv(k, k) * full.w(k);
  CHECK_THAT(sum_r, WithinAbs(8.0, 1e-6));
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 2; ++c) {
      const int k = 2 * i + c;
      CHECK_THAT(q.points[std::size_t(i)].redundancy(c), WithinAbs(Qvv(k, k) * full.w(k), 1e-5));
      CHECK_THAT(q.points[std::size_t(i)].w(c),
                 WithinAbs(r.residuals[std::size_t(i)](c) / std::sqrt(Qvv(k, k)), 1e-4));
    }
}

TEST_CASE("a ground point with a very large σ stops mattering", "[ground]") {
  auto p = testdata::exercise_problem();
  p.points[2].ground_sigma.setConstant(1e5);  // point 3
  const auto r = resection::solve(p, testdata::exercise_approximation());
  auto q = testdata::exercise_problem();
  q.points.erase(q.points.begin() + 2);
  const auto r6 = resection::solve(q, testdata::exercise_approximation());
  REQUIRE(r.status == Status::converged);
  REQUIRE(r6.status == Status::converged);
  // Its 2 photo coordinates and 3 pseudo-observations still count (r = 14 + 3 − 9 = 8), but
  // carry no information: the same estimate, vᵀPv and a-priori precision as without it.
  CHECK(r.precision.redundancy == 8);
  CHECK((r.estimate.position - r6.estimate.position).norm() < 1e-3);
  CHECK_THAT(r.precision.vtpv, WithinRel(r6.precision.vtpv, 1e-6));
  for (int j = 0; j < 6; ++j)
    CHECK_THAT(r.precision.std_dev_apriori(j), WithinRel(r6.precision.std_dev_apriori(j), 1e-6));
  REQUIRE(r.ground.size() == 1);
  CHECK(r.ground[0].index == 2);
}

TEST_CASE("check points: the projection from the adjusted orientation minus the measurement",
          "[check]") {
  auto p = testdata::exercise_problem();
  const auto approx = testdata::exercise_approximation();
  p.check_points.push_back(p.points.back());  // point 7 becomes a check point
  p.points.pop_back();
  const auto r = resection::solve(p, approx);
  REQUIRE(r.status == Status::converged);
  REQUIRE(r.check_points.size() == 1);
  // The difference, from the reference solver's own projection of point 7.
  const auto& c = p.check_points[0];
  const Eigen::Vector2d F = reference::project(r.estimate.to_vector(), 153.010, 0, 0, c.ground);
  CHECK((r.check_points[0].difference - (F - c.image)).norm() < 1e-9);
  CHECK_THAT(r.check_rms.x(), WithinAbs(std::abs(F.x() - c.image.x()), 1e-9));
  CHECK(r.num_points == 6);
  // Noise-free scene: check points agree to rounding.
  auto s = testdata::near_vertical(14, 3, 0);
  for (int k = 0; k < 4; ++k) {
    s.problem.check_points.push_back(s.problem.points.back());
    s.problem.points.pop_back();
  }
  const auto rs = resection::solve(s.problem, s.approximation);
  REQUIRE(rs.check_points.size() == 4);
  CHECK(rs.check_rms.maxCoeff() < 1e-9);
}

TEST_CASE("priors: tiny σ pins the parameters; the prior test", "[prior]") {
  auto p = testdata::exercise_problem();
  const auto approx = testdata::exercise_approximation();
  const auto free = resection::solve(p, approx);
  REQUIRE(free.usable());
  // A prior 30 m away from the image-only answer, with σ = 1 mm and 1e-6 rad: it wins.
  Eigen::Matrix<double, 6, 1> prior = free.estimate.to_vector();
  prior(0) += 30;
  prior(5) += deg_to_rad(0.5);
  p.prior = prior;
  p.prior_sigma << 1e-3, 1e-3, 1e-3, 1e-6, 1e-6, 1e-6;
  const auto r = resection::solve(p, approx);
  REQUIRE(r.status == Status::converged);
  CHECK((r.estimate.to_vector() - prior).head<3>().norm() < 1e-3);
  CHECK((r.estimate.to_vector() - prior).tail<3>().cwiseAbs().maxCoeff() < 1e-6);
  CHECK(r.precision.redundancy == 14);
  CHECK(r.precision.std_dev_apriori(0) < 1.01e-3);
  const auto q = resection::assess(p, r);
  REQUIRE(q.prior.defined);
  CHECK(q.prior.dof == 6);
  CHECK_FALSE(q.prior.passed);  // 30 m against σ(X0) ≈ 14 m of the image data and more

  // A prior at the image-only answer with realistic σ: the test passes, residuals are small.
  p.prior = free.estimate.to_vector();
  p.prior_sigma << 5, 5, 5, deg_to_rad(0.1), deg_to_rad(0.1), deg_to_rad(0.1);
  const auto r2 = resection::solve(p, approx);
  REQUIRE(r2.status == Status::converged);
  const auto q2 = resection::assess(p, r2);
  CHECK(q2.prior.passed);
  CHECK(q2.prior.statistic < 1e-6);
  // The prior test equals the increase of vᵀPv over the image-only adjustment (linear theory;
  // an offset prior checks it away from zero).
  p.prior(0) += 20;
  p.prior(1) -= 15;
  const auto r3 = resection::solve(p, approx);
  const auto q3 = resection::assess(p, r3);
  CHECK_THAT(q3.prior.statistic, WithinRel(r3.precision.vtpv - free.precision.vtpv, 0.02));
  // A complete prior and no approximation: the prior is the start.
  const auto r4 = resection::solve(p);
  CHECK(r4.approximation_source == resection::ApproximationSource::prior);
  CHECK((r4.estimate.position - r3.estimate.position).norm() < 1e-4);
}

TEST_CASE("fixed parameters are held at the approximation", "[fix]") {
  auto p = testdata::exercise_problem();
  const auto approx = testdata::exercise_approximation();
  p.fixed[resection::kKappa] = true;
  p.fixed[resection::kZ0] = true;
  const auto r = resection::solve(p, approx);
  REQUIRE(r.status == Status::converged);
  CHECK(r.estimate.kappa == approx.kappa);
  CHECK(r.estimate.position.z() == approx.position.z());
  CHECK(r.precision.redundancy == 10);
  CHECK(r.precision.std_dev(resection::kKappa) == 0);
  CHECK(r.parameter_index.size() == 4);
  // The same as priors with σ → 0 on those two.
  auto q = testdata::exercise_problem();
  q.prior(resection::kKappa) = approx.kappa;
  q.prior(resection::kZ0) = approx.position.z();
  q.prior_sigma(resection::kKappa) = resection::deg_to_rad(1e-9);  // the smallest σ taken
  q.prior_sigma(resection::kZ0) = 1e-9;
  const auto rq = resection::solve(q, approx);
  REQUIRE(rq.status == Status::converged);
  CHECK((r.estimate.position - rq.estimate.position).norm() < 1e-5);
  CHECK(std::abs(r.estimate.omega - rq.estimate.omega) < 1e-9);
  CHECK_THAT(r.precision.vtpv, WithinRel(rq.precision.vtpv, 1e-6));
  // Without an approximation a fixed parameter has nothing to be held at.
  const auto none = resection::solve(p);
  CHECK(none.status == Status::invalid_input);
  CHECK_THAT(none.message, Catch::Matchers::Contains("fixed"));
}

TEST_CASE("as many parameters fixed as estimated: each flag counts, not their number", "[fix]") {
  // `fix kappa` with `estimate f` has six unknowns, as the plain model has: it was taken for
  // it, kappa adjusted, f held, the interior's precision missing (and resect crashed).
  InteriorOrientation<double> truth;
  truth.f = 35.2;
  auto s = close_range(truth, 60, 1, 0.002);
  s.problem.interior.f = 35.0;
  auto p = s.problem;
  p.fixed[resection::kKappa] = true;
  p.estimate[resection::kF] = true;
  CHECK(resection::model_kind(p) == resection::ModelKind::general);
  const auto r = resection::solve(p, s.approximation);
  REQUIRE(r.status == Status::converged);
  CHECK(r.estimate.kappa == s.approximation.kappa);
  CHECK(std::isfinite(r.iop_std_dev(resection::kF)));
  CHECK(r.interior.f != 35.0);  // adjusted, not held at the value given
  CHECK(std::abs(r.interior.f - truth.f) < 3 * r.iop_std_dev(resection::kF));
  REQUIRE(r.parameter_index.size() == 6);
  // The same as a prior with σ → 0 on kappa, a path that never counted the unknowns.
  auto q = s.problem;
  q.estimate[resection::kF] = true;
  q.prior(resection::kKappa) = s.approximation.kappa;
  q.prior_sigma(resection::kKappa) = resection::deg_to_rad(1e-9);
  const auto rq = resection::solve(q, s.approximation);
  REQUIRE(rq.status == Status::converged);
  CHECK(std::abs(r.interior.f - rq.interior.f) < 1e-6);
  CHECK((r.estimate.position - rq.estimate.position).norm() < 1e-6);
  CHECK(resection::assess(p, r).computed);
}

TEST_CASE("self-calibration of f, x0, y0 and K1 on a non-planar close-range scene",
          "[self_calibration]") {
  InteriorOrientation<double> truth;
  truth.f = 35.2;
  truth.x0 = 0.11;
  truth.y0 = -0.07;
  truth.K1 = 8e-5;
  int within = 0, runs = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    auto s = close_range(truth, 60, seed, 0.002);
    auto start = truth;
    start.f = 35.0, start.x0 = 0, start.y0 = 0, start.K1 = 0;
    s.problem.interior = start;
    for (int k : {resection::kF, resection::kPpx, resection::kPpy, resection::kK1})
      s.problem.estimate[std::size_t(k)] = true;
    const auto r = resection::solve(s.problem, s.approximation);
    REQUIRE(r.status == Status::converged);
    REQUIRE(r.parameter_index.size() == 10);
    const auto est = r.interior.to_vector(), tru = truth.to_vector();
    for (int k : {resection::kF, resection::kPpx, resection::kPpy, resection::kK1}) {
      REQUIRE(std::isfinite(r.iop_std_dev(k)));
      ++runs;
      within += std::abs(est(k) - tru(k)) <= r.iop_std_dev(k) ? 1 : 0;
      CHECK(std::abs(est(k) - tru(k)) <= 4 * r.iop_std_dev(k));
    }
    CHECK(r.precision.redundancy == 120 - 10);
  }
  // About 68 % within 1σ; accept 50 % over these 40 estimates.
  CHECK(within >= runs / 2);
}

TEST_CASE("the test of each estimated interior parameter against the value given",
          "[self_calibration][quality]") {
  // Given f = 35.0, x0 = y0 = K1 = 0 for a lens of 35.2, 0.11, −0.07, 8e-5: every one of them
  // differs by many σ, so every test must call it significant. Given the true values, |t| exceeds
  // t(r; 0.975) with probability α = 0.05: over 4 parameters × 60 scenes the share must be near
  // it (binomial, 240 trials: 2.0 % – 9.2 % holds with 99 % probability). Under ASan a
  // twentieth of the scenes, without the rate.
  InteriorOrientation<double> truth;
  truth.f = 35.2, truth.x0 = 0.11, truth.y0 = -0.07, truth.K1 = 8e-5;
  const int ks[] = {resection::kF, resection::kPpx, resection::kPpy, resection::kK1};
  int tests = 0, alarms = 0;
  for (unsigned seed = 1; seed <= 60 / unsigned(testdata::kSceneShare); ++seed) {
    auto s = close_range(truth, 40, 100 + seed, 0.002);
    for (int k : ks) s.problem.estimate[std::size_t(k)] = true;
    const auto at_truth = resection::solve(s.problem, s.approximation);
    REQUIRE(at_truth.usable());
    const auto q = resection::assess(s.problem, at_truth);
    REQUIRE(q.interior.size() == 4);
    for (const auto& t : q.interior) {
      CHECK(t.given == truth.to_vector()(t.parameter));
      CHECK_THAT(t.statistic, WithinRel((t.estimate - t.given) / t.std_dev, 1e-12));
      CHECK_THAT(t.critical, WithinAbs(2.0, 0.01));  // t(72; 0.975) = 1.993
      ++tests;
      alarms += t.significant;
    }
    if (seed > 5) continue;
    auto off = s;
    off.problem.interior.f = 35.0, off.problem.interior.x0 = 0, off.problem.interior.y0 = 0;
    off.problem.interior.K1 = 0;
    const auto r = resection::solve(off.problem, off.approximation);
    REQUIRE(r.usable());
    const auto qo = resection::assess(off.problem, r);
    REQUIRE(qo.interior.size() == 4);
    for (const auto& t : qo.interior) CHECK(t.significant);
  }
  INFO(alarms << " of " << tests << " tests significant at the true values");
  if (testdata::kSceneShare == 1) {
    CHECK(alarms >= tests * 2 / 100);
    CHECK(alarms <= tests * 92 / 1000);
  }
  // No self-calibration: no interior tests.
  CHECK(resection::assess(
            testdata::exercise_problem(),
            resection::solve(testdata::exercise_problem(), testdata::exercise_approximation()))
            .interior.empty());
}

TEST_CASE("self-calibration of f over flat ground seen vertically is refused",
          "[self_calibration]") {
  auto s = testdata::near_vertical(20, 5, 0.005, Eigen::Vector3d(3000, 5000, 400), 1500, 0.0);
  s.truth.omega = s.truth.phi = 0;
  // Re-project vertically so that f and Z0 are exactly one.
  const resection::Collinearity<double> cam(s.truth, s.problem.interior);
  for (auto& c : s.problem.points) c.image = cam(c.ground);
  s.problem.estimate[resection::kF] = true;
  const auto r = resection::solve(s.problem, s.truth);
  CHECK(r.status == Status::undetermined_parameters);
  CHECK_THAT(r.message, Catch::Matchers::Contains("f") && Catch::Matchers::Contains("Z0"));
  CHECK_FALSE(r.usable());
}
