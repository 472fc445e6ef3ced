// p3p.hpp and closed_form.hpp, and solve() without approximations: the quartic and P3P
// solvers, 10 000 random scenes of every kind, 30 % gross outliers, the exercise without its
// approximation, κ + 180°, three points, and the degeneracy diagnostics.

#include <Eigen/Cholesky>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <resection/closed_form.hpp>
#include <resection/p3p.hpp>
#include <resection/solve.hpp>
#include <resection/statistics.hpp>

#include "support/exercise.hpp"
#include "support/sanitizer.hpp"
#include "support/scenes.hpp"

using resection::deg_to_rad;
using resection::ExteriorOrientation;
using resection::Status;

TEST_CASE("the quartic solver finds known real roots", "[closed_form]") {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> U(-5, 5);
  for (int t = 0; t < 2000; ++t) {
    const double r[4] = {U(rng), U(rng), U(rng), U(rng)};
    const double lead = 0.5 + std::abs(U(rng));
    // lead·Π(x − r_i), ascending coefficients.
    double c[5] = {1, 0, 0, 0, 0};
    int deg = 0;
    for (double ri : r) {
      for (int k = deg + 1; k >= 1; --k) c[k] = c[k - 1] - ri * c[k];
      c[0] = -ri * c[0];
      ++deg;
    }
    for (double& ci : c) ci *= lead;
    double roots[4];
    const int n = resection::detail::solve_quartic(c, roots);
    REQUIRE(n == 4);
    for (double ri : r) {
      double best = 1e300;
      for (int k = 0; k < n; ++k) best = std::min(best, std::abs(roots[k] - ri));
      CHECK(best < 1e-6 * (1 + std::abs(ri)));
    }
  }
  // x⁴ + 1 has no real root; (x² + 1)(x − 2)(x + 3) has two.
  const double none[5] = {1, 0, 0, 0, 1};
  double roots[4];
  CHECK(resection::detail::solve_quartic(none, roots) == 0);
  const double two[5] = {-6, 1, -5, 1, 1};
  REQUIRE(resection::detail::solve_quartic(two, roots) == 2);
}

TEST_CASE("P3P recovers the pose among its solutions", "[closed_form]") {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> U(-1, 1);
  const resection::InteriorOrientation<double> io{150.0, 0.1, -0.2};
  int exact = 0;
  const int trials = 5000;
  for (int t = 0; t < trials; ++t) {
    ExteriorOrientation<double> eo;
    eo.position << 1000 * U(rng), 1000 * U(rng), 500 * U(rng);
    eo.omega = 3.1 * U(rng);
    eo.phi = 1.5 * U(rng);
    eo.kappa = 3.1 * U(rng);
    const Eigen::Matrix3d M = resection::rotation_matrix(eo.omega, eo.phi, eo.kappa);
    std::array<Eigen::Vector3d, 3> P, f;
    for (int k = 0; k < 3; ++k) {
      P[std::size_t(k)] = eo.position + M.transpose() * Eigen::Vector3d(300 * U(rng), 300 * U(rng),
                                                                        -(400 + 300 * U(rng)));
      f[std::size_t(k)] = resection::bearing(io, resection::project(eo, io, P[std::size_t(k)]));
    }
    std::array<ExteriorOrientation<double>, 4> sols;
    const int n = resection::p3p(f, P, sols);
    double best = 1e300;
    for (int s = 0; s < n; ++s) {
      best = std::min(best, (sols[std::size_t(s)].position - eo.position).norm());
      // Every solution images the three points exactly, in front of the camera.
      const resection::Collinearity<double> cam(sols[std::size_t(s)], io);
      for (int k = 0; k < 3; ++k) {
        CHECK(cam.image_frame(P[std::size_t(k)]).z() < 0);
        CHECK((cam(P[std::size_t(k)]) - resection::project(eo, io, P[std::size_t(k)])).norm() <
              1e-3);
      }
    }
    if (best < 1e-5) ++exact;
  }
  // Near-degenerate triples (a double root of the quartic) lose digits: ≥ 99.8 % to 10 µm.
  CHECK(exact >= trials * 998 / 1000);
}

TEST_CASE("angles from the rotation matrix round-trip", "[closed_form]") {
  std::mt19937 rng(43);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int t = 0; t < 1000; ++t) {
    const double w = 3.1 * U(rng), p = 1.5 * U(rng), k = 3.1 * U(rng);
    double w2, p2, k2;
    resection::angles_from_rotation(resection::rotation_matrix(w, p, k), w2, p2, k2);
    CHECK(w2 == Approx(w).margin(1e-12));
    CHECK(p2 == Approx(p).margin(1e-12));
    CHECK(k2 == Approx(k).margin(1e-12));
  }
}

namespace {

bool same_answer(const resection::Report<double>& a, const resection::Report<double>& b) {
  return a.usable() && b.usable() &&
         (a.estimate.position - b.estimate.position).norm() <=
             1e-6 * (1 + b.estimate.position.norm()) &&
         std::abs(a.precision.vtpv - b.precision.vtpv) <= 1e-6 * (1 + b.precision.vtpv);
}

}  // namespace

TEST_CASE("without approximations: 10 000 random scenes end at the optimum",
          "[closed_form][monte_carlo]") {
  std::mt19937 rng(44);
  int total = 0, good = 0;
  // under ASan a twentieth of the scenes (the release build of the same CI runs them all)
  const int count = 10000 / testdata::kSceneShare;
  for (int t = 0; t < count; ++t) {
    const int kind = t % 3;
    const auto s = testdata::random_scene(kind, 4 + int(rng() % 30), rng);
    resection::Options<double> o = s.options;
    o.closed_form_fallback = false;
    const auto from_truth = resection::solve(s.problem, s.truth, o);
    if (!from_truth.usable()) continue;  // e.g. an ill-conditioned draw: not this test's subject
    ++total;
    const auto r = resection::solve(s.problem, s.options);
    if (same_answer(r, from_truth))
      ++good;
    else
      UNSCOPED_INFO("kind " << kind << ", n " << s.problem.points.size() << ": "
                            << resection::to_string(r.status) << " " << r.message);
  }
  INFO(good << " of " << total);
  CHECK(total >= count * 99 / 100);
  CHECK(good >= total * 999 / 1000);
}

TEST_CASE("with 30 percent gross outliers RANSAC still finds the optimum",
          "[closed_form][monte_carlo]") {
  std::mt19937 rng(45);
  std::uniform_real_distribution<double> U(-1, 1);
  int total = 0, good = 0, clean_start = 0;
  for (int t = 0; t < 1000; ++t) {
    auto s = testdata::random_scene(t % 3, 20, rng);
    std::vector<bool> outlier(20, false);
    for (int k = 0; k < 6; ++k) {  // 30 %: photo coordinates moved by 1–10 mm
      std::size_t i;
      do i = rng() % 20;
      while (outlier[i]);
      outlier[i] = true;
      s.problem.points[i].image +=
          (1 + 9 * std::abs(U(rng))) * Eigen::Vector2d(U(rng), U(rng)).normalized();
    }
    resection::Options<double> o = s.options;
    o.closed_form_fallback = false;
    const auto from_truth = resection::solve(s.problem, s.truth, o);
    const auto cf = resection::closed_form_start(s.problem);
    // The start keeps the blunders out: none of them is an inlier of the best hypothesis.
    bool blunders_out = cf.ok;
    for (std::size_t i = 0; cf.ok && i < 20; ++i)
      blunders_out = blunders_out && !(outlier[i] && cf.inlier[i]);
    clean_start += blunders_out;
    if (!from_truth.usable()) continue;
    ++total;
    good += same_answer(resection::solve(s.problem, s.options), from_truth);
  }
  INFO("optimum " << good << " of " << total << "; blunders kept out " << clean_start
                  << " of 1000");
  CHECK(good >= total * 99 / 100);
  CHECK(clean_start >= 990);
}

TEST_CASE("the exercise without approx gives the same answer as with it", "[closed_form]") {
  const auto p = testdata::exercise_problem();
  const auto with = resection::solve(p, testdata::exercise_approximation());
  const auto without = resection::solve(p);
  REQUIRE(without.usable());
  CHECK(without.approximation_source == resection::ApproximationSource::closed_form);
  CHECK(same_answer(without, with));
  CHECK_THAT(without.estimate.position.x(),
             Catch::Matchers::WithinAbs(testdata::Reference::X0, 1e-5));
  CHECK(without.alternatives.empty());
}

TEST_CASE("an approximation with kappa + 180 degrees gives the same answer", "[closed_form]") {
  const auto p = testdata::exercise_problem();
  auto approx = testdata::exercise_approximation();
  const auto right = resection::solve(p, approx);
  approx.kappa += deg_to_rad(180.0);
  const auto r = resection::solve(p, approx);
  REQUIRE(r.usable());
  CHECK(same_answer(r, right));
  CHECK(r.approximation_source == resection::ApproximationSource::closed_form_after_given_failed);
}

TEST_CASE("three points give their exact solutions", "[closed_form]") {
  auto p = testdata::exercise_problem();
  p.points.resize(3);
  const auto r = resection::solve(p);
  REQUIRE(r.usable());
  CHECK(r.precision.redundancy == 0);
  CHECK(std::isnan(r.precision.sigma0_squared));
  CHECK(std::isnan(r.precision.covariance(0, 0)));
  CHECK(r.residuals[0].norm() < 1e-9);
  REQUIRE(r.alternatives.size() >= 1);
  // Every alternative images the three points exactly and differs from the answer.
  for (const auto& alt : r.alternatives) {
    const resection::Collinearity<double> cam(alt.eop, p.interior);
    for (const auto& pt : p.points) CHECK((cam(pt.ground) - pt.image).norm() < 1e-8);
    CHECK((alt.eop.position - r.estimate.position).norm() > 1.0);
  }
  // The most plausible one is the near-vertical image (the exercise's camera is tilted 0.2°).
  CHECK(std::abs(r.estimate.omega) < deg_to_rad(5.0));
  CHECK(std::abs(r.estimate.phi) < deg_to_rad(5.0));
  // With an approximation, the solution nearest it.
  const auto alt = r.alternatives.front().eop;
  const auto near_alt = resection::solve(p, alt);
  REQUIRE(near_alt.usable());
  CHECK((near_alt.estimate.position - alt.position).norm() < 1e-6);
  REQUIRE(near_alt.alternatives.size() >= 1);
}

TEST_CASE("status coincident_image_points", "[closed_form][status]") {
  auto p = testdata::exercise_problem();
  for (auto& pt : p.points) pt.image << 12.5, -3.25;
  const auto r = resection::solve(p);
  CHECK(r.status == Status::coincident_image_points);
  CHECK(r.message.find("one place") != std::string::npos);
  CHECK(resection::solve(p, testdata::exercise_approximation()).status ==
        Status::coincident_image_points);
}

TEST_CASE("status ill_conditioned near the danger cylinder", "[closed_form][status]") {
  // Three points on a circle of radius 1000 m in the plane Z = 0; the camera 0.5 m off the
  // cylinder through them: the resection is nearly indeterminate.
  resection::Problem<double> p;
  p.interior.f = 100.0;
  p.image_sigma << 0.01, 0.01;
  p.sigma_given = true;
  ExteriorOrientation<double> truth;
  truth.position << 1000.5, 0.0, 800.0;
  truth.phi = deg_to_rad(-20.0);
  for (int i = 0; i < 3; ++i) {
    const double t = 0.3 + 1.9 * i;
    resection::ControlPoint<double> c;
    c.id = std::to_string(i + 1);
    c.ground << 1000.0 * std::cos(t), 1000.0 * std::sin(t), 0.0;
    c.image = resection::project(truth, p.interior, c.ground);
    p.points.push_back(c);
  }
  const auto r = resection::solve(p, truth);
  INFO(r.message << " rcond " << r.rcond);
  CHECK((r.status == Status::ill_conditioned || r.status == Status::singular_normal_matrix));
  CHECK(r.message.find("danger cylinder") != std::string::npos);
  CHECK_FALSE(r.usable());
  // Far from the cylinder the same points are well determined.
  truth.position << 200.0, 100.0, 800.0;
  truth.phi = 0;
  for (auto& c : p.points) c.image = resection::project(truth, p.interior, c.ground);
  CHECK(resection::solve(p, truth).status == Status::converged);
}

TEST_CASE("status no_solution, or an unconfirmed start that the adjustment settles",
          "[closed_form][status]") {
  auto p = testdata::exercise_problem();
  // Photo coordinates that no camera produces for these ground points: a random jumble, and a
  // threshold no fourth point can meet, so no hypothesis is confirmed.
  std::mt19937 rng(46);
  std::uniform_real_distribution<double> U(-100, 100);
  resection::Options<double> o;
  o.closed_form.inlier_threshold = 0.001;
  for (auto& pt : p.points) pt.image << U(rng), U(rng);
  const auto cf = resection::closed_form_start(p, o.closed_form);
  CHECK_FALSE(cf.ok);
  const auto r = resection::solve(p, o);
  INFO(r.message);
  CHECK(r.approximation_source == resection::ApproximationSource::closed_form);
  if (r.usable()) {
    REQUIRE_FALSE(r.notes.empty());
    CHECK(r.notes.back().find("not confirmed") != std::string::npos);
  } else {
    CHECK(r.status == Status::no_solution);
    CHECK(r.message.find("no closed-form start is confirmed") != std::string::npos);
  }
}

namespace {

// The planar two-fold ambiguity's scenes: a flat (or nearly flat: relief up to 0.5 % of the
// extent) field seen obliquely (tilt 20°–70°) through a narrow bundle (a square of half-angle
// 2°–25°, beyond Options::mirror_max_bundle at the corners)
// from 300–3000 m, with n points and noise σ.
testdata::Scene planar_oblique(std::mt19937& rng, int n, double sigma) {
  std::uniform_real_distribution<double> U(-1, 1), P(0, 1);
  testdata::Scene s;
  auto& pb = s.problem;
  pb.interior = {150.0, 0.0, 0.0};
  pb.image_sigma << sigma, sigma;
  pb.sigma_given = true;
  auto& eo = s.truth;
  eo.omega = resection::deg_to_rad(20 + 50 * P(rng)) * (U(rng) < 0 ? -1 : 1);
  eo.phi = resection::deg_to_rad(10 * U(rng));
  eo.kappa = resection::deg_to_rad(180 * U(rng));
  const double distance = 300 + 2700 * P(rng);
  const double half = std::tan(resection::deg_to_rad(2 + 23 * P(rng)));
  const double relief = P(rng) < 0.5 ? 0.0 : 0.005 * P(rng);
  const Eigen::Matrix3d M = resection::rotation_matrix(eo.omega, eo.phi, eo.kappa);
  const Eigen::Vector3d axis = -M.row(2).transpose();  // the optical axis in the ground frame
  eo.position = Eigen::Vector3d(5000, 8000, 200) - distance * axis;
  std::normal_distribution<double> G;
  while (int(pb.points.size()) < n) {
    const Eigen::Vector3d ray =
        M.transpose() * Eigen::Vector3d(half * U(rng), half * U(rng), -1).normalized();
    if (ray.z() > -1e-3) continue;
    const double extent = 2 * half * distance;
    const double z = 200 + relief * extent * U(rng);
    resection::ControlPoint<double> c;
    c.id = std::to_string(pb.points.size() + 1);
    c.ground = eo.position + (z - eo.position.z()) / ray.z() * ray;
    c.image =
        resection::project(eo, pb.interior, c.ground) + sigma * Eigen::Vector2d(G(rng), G(rng));
    pb.points.push_back(c);
  }
  return s;
}

// An independent least-squares solver for the test (damped: started at the mirror pose, which
// is right only to first order, the undamped Gauss–Newton of support/reference_solver.hpp may
// diverge): Levenberg–Marquardt with central
// differences on the collinearity equations written here from the elementary rotations
// (M = R(κ)·R(φ)·R(ω) multiplied out by Eigen, not the library's expanded matrix), the position
// reduced to the centroid. Returns vᵀPv at its minimum and the pose in *out.
struct Reference {
  const resection::Problem<double>& pb;
  Eigen::Vector3d g = Eigen::Vector3d::Zero();

  explicit Reference(const resection::Problem<double>& problem) : pb(problem) {
    for (const auto& p : pb.points) g += p.ground;
    g /= double(pb.points.size());
  }
  static Eigen::Matrix3d R(int axis, double a) {
    const double c = std::cos(a), s = std::sin(a);
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    const int i = (axis + 1) % 3, j = (axis + 2) % 3;
    r(i, i) = c, r(i, j) = s, r(j, i) = -s, r(j, j) = c;
    return r;
  }
  Eigen::VectorXd residuals(const Eigen::Matrix<double, 6, 1>& x) const {
    // R(ω) about X, R(φ) about Y (its sine sign as in the source document), R(κ) about Z
    const Eigen::Matrix3d M = R(2, x(5)) * R(1, x(4)).transpose() * R(0, x(3));
    Eigen::VectorXd v(2 * pb.points.size());
    for (std::size_t i = 0; i < pb.points.size(); ++i) {
      const Eigen::Vector3d q = M * (pb.points[i].ground - g - x.head<3>());
      const double s = -pb.interior.f / q.z();
      v(2 * i) = (s * q.x() - pb.points[i].image.x()) / pb.image_sigma.x();
      v(2 * i + 1) = (s * q.y() - pb.points[i].image.y()) / pb.image_sigma.y();
      if (!(q.z() < 0)) v(2 * i) = v(2 * i + 1) = 1e6;  // behind the camera
    }
    return v;
  }
  double minimise(const resection::ExteriorOrientation<double>& start,
                  resection::ExteriorOrientation<double>* out) const {
    Eigen::Matrix<double, 6, 1> x;
    x << start.position - g, start.omega, start.phi, start.kappa;
    Eigen::VectorXd v = residuals(x);
    double cost = v.squaredNorm(), lambda = 1e-3;
    for (int it = 0; it < 200 && lambda < 1e12; ++it) {
      Eigen::MatrixXd J(v.size(), 6);
      for (int k = 0; k < 6; ++k) {
        const double h = k < 3 ? 1e-4 : 1e-8;
        Eigen::Matrix<double, 6, 1> a = x, b = x;
        a(k) += h, b(k) -= h;
        J.col(k) = (residuals(a) - residuals(b)) / (2 * h);
      }
      const Eigen::Matrix<double, 6, 6> N = J.transpose() * J;
      const Eigen::Matrix<double, 6, 1> grad = J.transpose() * v;
      Eigen::Matrix<double, 6, 6> A = N;
      A.diagonal() *= 1 + lambda;
      const Eigen::Matrix<double, 6, 1> dx = -A.ldlt().solve(grad);
      const Eigen::VectorXd vn = residuals(x + dx);
      const double cn = vn.squaredNorm();
      if (cn < cost) {
        const bool done = cost - cn <= 1e-13 * cost;
        x += dx, v = vn, cost = cn, lambda *= 0.1;
        if (done) break;
      } else {
        lambda *= 10;
      }
    }
    out->position = x.head<3>() + g;
    out->omega = x(3), out->phi = x(4), out->kappa = x(5);
    return cost;
  }
};

}  // namespace

TEST_CASE("planar oblique scenes: the least-squares optimum every time, the mirror listed",
          "[closed_form][monte_carlo][planar]") {
  std::mt19937 rng(2026);
  const double sigmas[] = {0.005, 0.05, 0.15};
  int missed = 0, unlisted = 0, total = 0, other_minima = 0;
  for (int t = 0; t < 3000 / testdata::kSceneShare; ++t) {
    const int n = 4 + int(rng() % 47);
    const auto s = planar_oblique(rng, n, sigmas[t % 3]);
    const auto r = resection::solve(s.problem);
    const Reference ref(s.problem);
    resection::ExteriorOrientation<double> at_truth, at_answer;
    const double from_truth = ref.minimise(s.truth, &at_truth);
    ++total;
    if (!r.usable()) {
      ++missed;
      UNSCOPED_INFO("scene " << t << " (n " << n << "): " << r.message);
      continue;
    }
    const double from_answer = ref.minimise(r.estimate, &at_answer);
    // The other minimum of the ambiguity, from the truth's mirror pose: the scene reflected in
    // the plane through the points' centroid P0 perpendicular to the line of sight v, then in
    // the field's plane (normal n = Z, by construction): G = (I − 2vvᵀ)(I − 2nnᵀ), the camera
    // moved by G⁻¹.
    Eigen::Vector3d P0 = Eigen::Vector3d::Zero();
    for (const auto& p : s.problem.points) P0 += p.ground;
    P0 /= double(n);
    const Eigen::Vector3d v = (P0 - s.truth.position).normalized(), nz = Eigen::Vector3d::UnitZ();
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d G = (I - 2 * v * v.transpose()) * (I - 2 * nz * nz.transpose());
    resection::ExteriorOrientation<double> mirror, at_mirror;
    mirror.position = P0 + G.transpose() * (s.truth.position - P0);
    resection::angles_from_rotation(
        Eigen::Matrix3d(resection::rotation_matrix(s.truth.omega, s.truth.phi, s.truth.kappa) * G),
        mirror.omega, mirror.phi, mirror.kappa);
    const double from_mirror = ref.minimise(mirror, &at_mirror);
    const double best = std::min({from_truth, from_answer, from_mirror});
    if (r.precision.vtpv > best * (1 + 1e-6) + 1e-9) {
      ++missed;
      UNSCOPED_INFO("scene " << t << " (n " << n << ", sigma " << sigmas[t % 3] << "): vtpv "
                             << r.precision.vtpv << " against " << best << " at X0 "
                             << at_truth.position.transpose() << ", resect at "
                             << r.estimate.position.transpose());
      continue;
    }
    // The minima near the truth and its mirror, when another one than the answer and not
    // clearly worse (within the ratio 4 of the alternatives, or passing the global test at
    // 99.9 %), must be listed among the alternatives.
    const int red = r.precision.redundancy;
    const double scale = (s.truth.position - P0).norm();
    for (const auto& [at, cost] :
         {std::make_pair(at_truth, from_truth), std::make_pair(at_mirror, from_mirror)}) {
      auto near = [&, at = at](const resection::ExteriorOrientation<double>& e) {
        return (e.position - at.position).norm() <= 1e-5 * scale;
      };
      if (near(r.estimate) ||
          !(cost <= 4 * r.precision.vtpv || cost <= resection::stats::chi2_quantile(0.999, red)))
        continue;
      ++other_minima;
      bool listed = false;
      for (const auto& a : r.alternatives) listed = listed || near(a.eop);
      if (!listed) {
        ++unlisted;
        UNSCOPED_INFO("scene " << t << " (n " << n << "): the minimum at "
                               << at.position.transpose() << " (vtpv " << cost
                               << ") is not listed; resect at " << r.estimate.position.transpose()
                               << " (vtpv " << r.precision.vtpv << ")");
      }
    }
  }
  INFO(missed << " of " << total << " scenes missed the optimum; " << unlisted << " of "
              << other_minima << " other minima worth listing were not listed");
  CHECK(missed == 0);
  CHECK(unlisted == 0);
  // the ambiguity is what these scenes test (75 with seed 2026 in 3000)
  CHECK(other_minima >= 50 / testdata::kSceneShare);
}
