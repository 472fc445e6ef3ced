// solve.hpp: the seven-point exercise against the independent 40-digit answer and against a second
// solver, synthetic truths, invariances (permutation, UTM-sized translation) and one test per
// status.

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <random>
#include <resection/batch.hpp>
#include <resection/solve.hpp>
#include <stdexcept>

#include "support/eigen_matchers.hpp"
#include "support/exercise.hpp"
#include "support/reference_solver.hpp"
#include "support/sanitizer.hpp"
#include "support/scenes.hpp"

using resection::deg_to_rad;
using resection::rad_to_deg;
using resection::Status;
using testdata::Reference;

namespace {

std::vector<reference::Point> reference_points(const resection::Problem<double>& p) {
  std::vector<reference::Point> pts;
  for (const auto& c : p.points) pts.push_back({c.image, c.ground});
  return pts;
}

reference::Result reference_solve(const resection::Problem<double>& p,
                                  const resection::ExteriorOrientation<double>& approx) {
  return reference::solve(reference_points(p), p.interior.f, p.interior.x0, p.interior.y0,
                          p.image_sigma, approx.to_vector());
}

}  // namespace

TEST_CASE("the seven-point exercise matches the independent 40-digit answer", "[solve][exercise]") {
  const auto problem = testdata::exercise_problem();
  const auto r = resection::solve(problem, testdata::exercise_approximation());
  REQUIRE(r.status == Status::converged);
  REQUIRE(r.usable());
  const auto& e = r.estimate;
  CHECK_THAT(e.position.x(), Catch::Matchers::WithinAbs(Reference::X0, 1e-5));
  CHECK_THAT(e.position.y(), Catch::Matchers::WithinAbs(Reference::Y0, 1e-5));
  CHECK_THAT(e.position.z(), Catch::Matchers::WithinAbs(Reference::Z0, 1e-5));
  CHECK_THAT(rad_to_deg(e.omega), Catch::Matchers::WithinAbs(Reference::omega_deg, 1e-7));
  CHECK_THAT(rad_to_deg(e.phi), Catch::Matchers::WithinAbs(Reference::phi_deg, 1e-7));
  CHECK_THAT(rad_to_deg(e.kappa), Catch::Matchers::WithinAbs(Reference::kappa_deg, 1e-7));
  const auto& p = r.precision;
  CHECK(p.redundancy == Reference::redundancy);
  CHECK_THAT(p.sigma0_squared, Catch::Matchers::WithinAbs(Reference::sigma0_squared, 1e-6));
  CHECK_THAT(p.vtpv, Catch::Matchers::WithinAbs(Reference::vtpv, 1e-6));
  for (int i = 0; i < 6; ++i) {
    const double post = i < 3 ? p.std_dev(i) : rad_to_deg(p.std_dev(i));
    const double prior = i < 3 ? p.std_dev_apriori(i) : rad_to_deg(p.std_dev_apriori(i));
    CHECK_THAT(post, Catch::Matchers::WithinRel(Reference::std_post[i], 1e-5));
    CHECK_THAT(prior, Catch::Matchers::WithinRel(Reference::std_prior[i], 1e-5));
  }
  CHECK_THAT(p.correlation(resection::kX0, resection::kPhi),
             Catch::Matchers::WithinAbs(Reference::rho_X0_phi, 1e-6));
  REQUIRE(r.residuals.size() == 7);
  CHECK_THAT(r.residuals[3](0), Catch::Matchers::WithinAbs(Reference::vx_point4, 1e-6));
  CHECK_THAT(r.adjusted_observation(problem, 3)(0),
             Catch::Matchers::WithinAbs(-14.876 + Reference::vx_point4, 1e-6));
  // Both covariances, labelled: a posteriori = σ̂0²·(a priori).
  CHECK_THAT(testdata::dense(p.covariance),
             testdata::IsApprox(p.sigma0_squared * p.covariance_apriori, 1e-12));
  CHECK(r.history.size() == std::size_t(r.iterations));
  CHECK(r.history.front().vtpv_before > r.history.back().vtpv_after);
}

TEST_CASE("the exercise answer is a minimum: A^T P v vanishes, a second solver agrees",
          "[solve][exercise]") {
  const auto problem = testdata::exercise_problem();
  const auto r = resection::solve(problem, testdata::exercise_approximation());
  REQUIRE(r.usable());
  // Gradient with the test's own numerical Jacobian of the independent projection.
  const auto pts = reference_points(problem);
  const reference::Vec6 x = r.estimate.to_vector();
  reference::Vec6 gradient = reference::Vec6::Zero();
  double vtpv = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector2d v = reference::project(x, 153.010, 0, 0, pts[i].XYZ) - pts[i].xy;
    CHECK_THAT(testdata::dense(v), testdata::IsApprox(r.residuals[i], 1e-9));
    vtpv += v.squaredNorm() / 0.16;
    for (int j = 0; j < 6; ++j) {
      const double h = j < 3 ? 1e-4 : 1e-8;
      reference::Vec6 xp = x, xm = x;
      xp(j) += h;
      xm(j) -= h;
      const Eigen::Vector2d dj = (reference::project(xp, 153.010, 0, 0, pts[i].XYZ) -
                                  reference::project(xm, 153.010, 0, 0, pts[i].XYZ)) /
                                 (2 * h);
      gradient(j) += dj.dot(v) / 0.16;
    }
  }
  CHECK(vtpv == Approx(r.precision.vtpv).epsilon(1e-9));
  // |AᵀPv| relative to the size of its terms (|A|·|Pv|): positions in mm/m, angles in mm/rad.
  CHECK(std::abs(gradient(0)) < 1e-7);
  CHECK(std::abs(gradient(1)) < 1e-7);
  CHECK(std::abs(gradient(2)) < 1e-7);
  CHECK(std::abs(gradient(3)) < 1e-4);
  CHECK(std::abs(gradient(4)) < 1e-4);
  CHECK(std::abs(gradient(5)) < 1e-4);

  const auto ref = reference_solve(problem, testdata::exercise_approximation());
  CHECK_THAT(testdata::dense(r.estimate.position), testdata::IsApprox(ref.x.head<3>(), 1e-6));
  CHECK_THAT(testdata::dense(r.estimate.to_vector().tail<3>()),
             testdata::IsApprox(ref.x.tail<3>(), 1e-10));
  CHECK(r.precision.vtpv == Approx(ref.vtpv).epsilon(1e-9));
  CHECK_THAT(testdata::dense(r.precision.covariance_apriori),
             testdata::IsApprox(ref.Qxx, 1e-6 * ref.Qxx.cwiseAbs().maxCoeff()));
}

TEST_CASE("noise-free synthetic scenes recover the truth with sigma0 near 0", "[solve]") {
  for (unsigned seed : {1u, 2u, 3u, 4u, 5u}) {
    const auto s = testdata::near_vertical(12, seed, 0.0);
    const auto r = resection::solve(s.problem, s.approximation);
    INFO("seed " << seed << ": " << r.message);
    REQUIRE(r.status == Status::converged);
    CHECK_THAT(testdata::dense(r.estimate.position), testdata::IsApprox(s.truth.position, 1e-6));
    CHECK_THAT(r.estimate.omega, Catch::Matchers::WithinAbs(s.truth.omega, 1e-10));
    CHECK_THAT(r.estimate.phi, Catch::Matchers::WithinAbs(s.truth.phi, 1e-10));
    CHECK_THAT(r.estimate.kappa, Catch::Matchers::WithinAbs(s.truth.kappa, 1e-10));
    CHECK(std::sqrt(r.precision.sigma0_squared) < 1e-6);
  }
}

TEST_CASE("seeded noisy scenes: truth within the predicted precision, sigma0 near 1", "[solve]") {
  double sum_s02 = 0;
  int count = 0, outside = 0;
  for (unsigned seed = 100; seed < 100 + 40 / testdata::kSeedShare; ++seed) {
    const auto s = testdata::near_vertical(30, seed, 0.005);
    const auto r = resection::solve(s.problem, s.approximation);
    REQUIRE(r.status == Status::converged);
    const reference::Vec6 err = r.estimate.to_vector() - s.truth.to_vector();
    for (int i = 0; i < 6; ++i)
      if (std::abs(err(i)) > 4.0 * r.precision.std_dev_apriori(i)) ++outside;
    sum_s02 += r.precision.sigma0_squared;
    ++count;
    const auto ref = reference_solve(s.problem, s.approximation);
    CHECK_THAT(testdata::dense(r.estimate.to_vector()), testdata::IsApprox(ref.x, 1e-6));
  }
  CHECK(outside == 0);  // 4σ over 240 parameters: P(any) ≈ 1.5 %, and the seeds are fixed
  // Mean of 40 σ̂0² with 54 degrees of freedom each: std dev √(2/54/40) ≈ 0.03 (all 40 seeds
  // only outside ASan).
  if (testdata::kSeedShare == 1) CHECK(sum_s02 / count == Approx(1.0).margin(0.12));
}

TEST_CASE("permuting the points changes nothing", "[solve]") {
  auto problem = testdata::exercise_problem();
  const auto a = resection::solve(problem, testdata::exercise_approximation());
  std::mt19937 rng(7);
  std::shuffle(problem.points.begin(), problem.points.end(), rng);
  const auto b = resection::solve(problem, testdata::exercise_approximation());
  REQUIRE(b.usable());
  CHECK_THAT(testdata::dense(b.estimate.to_vector()),
             testdata::IsApprox(a.estimate.to_vector(), 1e-9));
  CHECK(b.precision.vtpv == Approx(a.precision.vtpv).epsilon(1e-12));
  CHECK_THAT(testdata::dense(b.precision.std_dev), testdata::IsApprox(a.precision.std_dev, 1e-9));
  // Residuals follow their points.
  for (std::size_t i = 0; i < problem.points.size(); ++i) {
    const std::size_t k = std::size_t(std::stoi(problem.points[i].id) - 1);
    CHECK_THAT(testdata::dense(b.residuals[i]), testdata::IsApprox(a.residuals[k], 1e-9));
  }
}

TEST_CASE("UTM-sized ground coordinates give the same answer, shifted", "[solve]") {
  const Eigen::Vector3d shift(500000.0, 7000000.0, 0.0);
  const auto problem = testdata::exercise_problem();
  auto shifted = problem;
  for (auto& p : shifted.points) p.ground += shift;
  auto approx = testdata::exercise_approximation();
  const auto a = resection::solve(problem, approx);
  approx.position += shift;
  const auto b = resection::solve(shifted, approx);
  REQUIRE(a.usable());
  REQUIRE(b.usable());
  CHECK_THAT(testdata::dense(b.estimate.position - shift),
             testdata::IsApprox(a.estimate.position, 1e-6));
  CHECK_THAT(b.estimate.omega, Catch::Matchers::WithinAbs(a.estimate.omega, 1e-9));
  CHECK_THAT(b.estimate.phi, Catch::Matchers::WithinAbs(a.estimate.phi, 1e-9));
  CHECK_THAT(b.estimate.kappa, Catch::Matchers::WithinAbs(a.estimate.kappa, 1e-9));
  for (int i = 0; i < 6; ++i) {
    CHECK_THAT(b.precision.std_dev(i), Catch::Matchers::WithinRel(a.precision.std_dev(i), 1e-9));
    CHECK_THAT(b.precision.std_dev_apriori(i),
               Catch::Matchers::WithinRel(a.precision.std_dev_apriori(i), 1e-9));
  }
  // And the answer is the 40-digit one, shifted.
  CHECK_THAT(b.estimate.position.x(), Catch::Matchers::WithinAbs(Reference::X0 + 500000.0, 1e-5));
  CHECK_THAT(b.estimate.position.y(), Catch::Matchers::WithinAbs(Reference::Y0 + 7000000.0, 1e-5));
}

TEST_CASE("the angles of the answer are wrapped into -180..180 degrees", "[solve]") {
  auto approx = testdata::exercise_approximation();
  approx.kappa += deg_to_rad(360.0);
  approx.omega -= deg_to_rad(720.0);
  const auto r = resection::solve(testdata::exercise_problem(), approx);
  REQUIRE(r.usable());
  CHECK_THAT(rad_to_deg(r.estimate.kappa), Catch::Matchers::WithinAbs(Reference::kappa_deg, 1e-7));
  CHECK_THAT(rad_to_deg(r.estimate.omega), Catch::Matchers::WithinAbs(Reference::omega_deg, 1e-7));
  CHECK(resection::wrap_angle(resection::pi<double>()) == resection::pi<double>());
  CHECK(resection::wrap_angle(-resection::pi<double>()) == resection::pi<double>());
  CHECK_THAT(resection::wrap_angle(deg_to_rad(-190.0)),
             Catch::Matchers::WithinAbs(deg_to_rad(170.0), 1e-15));
}

TEST_CASE("unit weights: the precision is relative", "[solve]") {
  auto problem = testdata::exercise_problem();
  problem.image_sigma << 1.0, 1.0;
  problem.sigma_given = false;
  const auto r = resection::solve(problem, testdata::exercise_approximation());
  REQUIRE(r.usable());
  CHECK(r.relative_precision);
  // σ̂0² scales with 1/σ² of the weights; the a-posteriori covariance does not change.
  CHECK_THAT(r.precision.sigma0_squared,
             Catch::Matchers::WithinRel(Reference::sigma0_squared * 0.16, 1e-5));
  CHECK_THAT(r.precision.std_dev(0), Catch::Matchers::WithinRel(Reference::std_post[0], 1e-5));
}

// ---- one test per status ----------------------------------------------------------------------

TEST_CASE("status converged", "[solve][status]") {
  const auto r = resection::solve(testdata::exercise_problem(), testdata::exercise_approximation());
  CHECK(r.status == Status::converged);
  CHECK(std::string(resection::to_string(r.status)) == "converged");
  CHECK(r.message.find("converged") != std::string::npos);
}

TEST_CASE("status max_iterations", "[solve][status]") {
  resection::Options<double> o;
  o.gauss_newton.max_iterations = 2;
  o.closed_form_fallback = false;  // the status of the adjustment from the given start
  const auto r =
      resection::solve(testdata::exercise_problem(), testdata::exercise_approximation(), o);
  CHECK(r.status == Status::max_iterations);
  CHECK_FALSE(r.usable());
  CHECK(r.iterations == 2);
  CHECK(r.message.find("did not converge in 2 iterations") != std::string::npos);
}

TEST_CASE("status diverged", "[solve][status]") {
  // The camera guessed below the terrain and looking up: Gauss–Newton runs away.
  auto approx = testdata::exercise_approximation();
  approx.position.z() = 0.0;
  approx.omega = deg_to_rad(170.0);
  resection::Options<double> o;
  o.gauss_newton.divergence_increases = 1;
  o.closed_form_fallback = false;
  const auto r = resection::solve(testdata::exercise_problem(), approx, o);
  INFO(r.message);
  CHECK(r.status == Status::diverged);
  CHECK_FALSE(r.usable());
  CHECK(r.message.find("vᵀPv grew in 1 consecutive iteration (to ") == 0);  // not "diverged: " twice
  // With the fallback (the default) the closed-form start rescues it.
  o.closed_form_fallback = true;
  const auto rescued = resection::solve(testdata::exercise_problem(), approx, o);
  REQUIRE(rescued.usable());
  CHECK(rescued.approximation_source ==
        resection::ApproximationSource::closed_form_after_given_failed);
  CHECK_THAT(rescued.estimate.position.x(), Catch::Matchers::WithinAbs(Reference::X0, 1e-5));
  REQUIRE(rescued.notes.size() == 1);
  CHECK(rescued.notes[0].find("closed-form start was used") != std::string::npos);
}

TEST_CASE("status singular_normal_matrix", "[solve][status]") {
  // Three points (redundancy 0) on a circle and the camera on the danger cylinder through them:
  // the 6×6 Jacobian of the collinearity equations is singular there.
  resection::Problem<double> p;
  p.interior.f = 100.0;
  p.image_sigma << 0.01, 0.01;
  p.sigma_given = true;
  resection::ExteriorOrientation<double> truth;
  truth.position << 1000.0, 0.0, 800.0;  // x² + y² = R²: on the cylinder of radius 1000 m
  const resection::Collinearity<double> cam(truth, p.interior);
  for (int i = 0; i < 3; ++i) {
    const double t = 0.3 + 1.9 * i;
    resection::ControlPoint<double> c;
    c.id = std::to_string(i);
    c.ground << 1000.0 * std::cos(t), 1000.0 * std::sin(t), 0.0;
    c.image = cam(c.ground);
    p.points.push_back(c);
  }
  resection::Options<double> o;
  o.gauss_newton.min_rcond = 1e-6;
  const auto r = resection::solve(p, truth, o);
  INFO(r.message << " rcond " << r.rcond);
  CHECK(r.status == Status::singular_normal_matrix);
  CHECK(r.rcond < 1e-6);
  CHECK(r.message.find("danger cylinder") != std::string::npos);
  // Off the cylinder the same points are fine.
  truth.position << 300.0, 200.0, 800.0;
  const resection::Collinearity<double> cam2(truth, p.interior);
  for (auto& c : p.points) c.image = cam2(c.ground);
  CHECK(resection::solve(p, truth, o).status == Status::converged);
}

TEST_CASE("status collinear_points", "[solve][status]") {
  auto p = testdata::exercise_problem();
  for (std::size_t i = 0; i < p.points.size(); ++i)
    p.points[i].ground << 1000.0 + 100.0 * double(i), 4000.0 + 50.0 * double(i), 900.0;
  const auto r = resection::solve(p, testdata::exercise_approximation());
  CHECK(r.status == Status::collinear_points);
  CHECK(r.message.find("collinear") != std::string::npos);
  for (auto& c : p.points) c.ground << 2000.0, 4000.0, 900.0;  // coincident
  CHECK(resection::solve(p, testdata::exercise_approximation()).status == Status::collinear_points);
}

TEST_CASE("status numerical_failure", "[solve][status]") {
  auto p = testdata::exercise_problem();
  p.points[4].ground.z() = 2800.0;  // the height of the approximate projection centre: Qz = 0
  p.points[4].line = 12;
  resection::Options<double> o;
  o.closed_form_fallback = false;  // the status of the adjustment from the given start
  const auto r = resection::solve(p, testdata::exercise_approximation(), o);
  CHECK(r.status == Status::numerical_failure);
  CHECK(r.point == 4);
  CHECK(r.message.find("point 5 (line 12)") != std::string::npos);
}

TEST_CASE("status point_behind_camera", "[solve][status]") {
  auto s = testdata::near_vertical(10, 9, 0.0);
  // A point above the camera: its photo coordinates exist (the projection is a line through
  // the centre) but it is behind the camera.
  resection::ControlPoint<double> above;
  above.id = "high";
  above.line = 40;
  above.ground = s.truth.position + Eigen::Vector3d(50.0, -30.0, 400.0);
  above.image = resection::project(s.truth, s.problem.interior, above.ground);
  s.problem.points.push_back(above);
  resection::Options<double> o;
  o.closed_form_fallback = false;  // the status of the adjustment from the given start
  const auto r = resection::solve(s.problem, s.approximation, o);
  CHECK(r.status == Status::point_behind_camera);
  CHECK(r.point == 10);
  CHECK(r.message.find("point high (line 40) is behind the camera") != std::string::npos);
  CHECK_FALSE(r.usable());
}

TEST_CASE("status camera_below_control: swapped E and N, or x and y, are not an answer",
          "[solve][status]") {
  // Swapping two ground axes (or two image axes) mirrors the scene; a camera below the points
  // looking up mirrors it back (the two reflections are a half turn), so over nearly flat
  // terrain the swapped data fit that camera almost as well as the truth fits the data.
  int cases = 0, usable = 0, below = 0;
  for (unsigned seed = 1; seed <= 40 / testdata::kSeedShare; ++seed)
    for (const bool swap_ground : {true, false}) {
      auto s = testdata::near_vertical(12, seed, 0.005);
      for (auto& p : s.problem.points)
        if (swap_ground)
          std::swap(p.ground.x(), p.ground.y());
        else
          std::swap(p.image.x(), p.image.y());
      for (const auto& r : {resection::solve(s.problem), resection::solve(s.problem, s.truth)}) {
        ++cases;
        INFO("seed " << seed << (swap_ground ? " E/N" : " x/y") << ": " << r.message);
        CHECK_FALSE(r.usable());
        usable += r.usable();
        below += r.status == Status::camera_below_control;
      }
    }
  INFO(below << " of " << cases << " named camera_below_control");
  CHECK(usable == 0);
  CHECK(below >= cases * 9 / 10);
}

TEST_CASE("an upward-looking camera is allowed when the options say so", "[solve][status]") {
  // A camera 10 m below a ceiling of control points, looking straight up (ω = 180°).
  auto s = testdata::near_vertical(12, 5, 0.0, Eigen::Vector3d(100, 200, 0), 10, 0.5);
  resection::ExteriorOrientation<double> truth = s.truth;
  truth.position.z() = -10;  // the points are at Z = ±0.5 m
  truth.omega = resection::deg_to_rad(180.0) - truth.omega;
  for (auto& p : s.problem.points)
    p.image = resection::project(truth, s.problem.interior, p.ground);
  const auto refused = resection::solve(s.problem);
  CHECK(refused.status == Status::camera_below_control);
  CHECK(refused.message.find("m below the lowest control point, looking up") != std::string::npos);
  // the batch's fast path (solve_compact(), solve_batch()) refuses it too
  CHECK(resection::solve_compact(s.problem, truth).status == Status::camera_below_control);
  CHECK(refused.has_estimate());  // the numbers of the converged adjustment stay in the report
  // A facade photographed from the street, below all its points and tilted up 20°, is a
  // terrestrial photo, not a mirror pose: accepted.
  auto facade = s;
  resection::ExteriorOrientation<double> street = truth;
  street.omega = resection::deg_to_rad(110.0);  // axis Z component −cos ω: 20° above the horizon
  street.phi = street.kappa = 0;
  const Eigen::Matrix3d M = resection::rotation_matrix(street.omega, street.phi, street.kappa);
  facade.problem.points.clear();
  for (int i = 0; i < 12; ++i) {
    resection::ControlPoint<double> c;
    c.id = std::to_string(i + 1);
    // rays within the field of view, 15–25 m away, all above the camera
    const Eigen::Vector3d ray =
        M.transpose() * Eigen::Vector3d(0.4 * (i % 4 - 1.5), 0.3 * (i / 4 - 1), -1).normalized();
    c.ground = street.position + (15.0 + (i % 5) * 2.5) * ray;
    c.image = resection::project(street, facade.problem.interior, c.ground);
    facade.problem.points.push_back(c);
  }
  double lowest = 1e9;
  for (const auto& c : facade.problem.points) lowest = std::min(lowest, c.ground.z());
  REQUIRE(lowest > street.position.z());  // the camera is below every point
  const auto up20 = resection::solve(facade.problem);
  INFO(up20.message);
  CHECK(up20.status == Status::converged);
  CHECK_THAT(testdata::dense(up20.estimate.position), testdata::IsApprox(street.position, 1e-6));
  resection::Options<double> o;
  o.allow_upward_view = true;
  const auto r = resection::solve(s.problem, o);
  REQUIRE(r.status == Status::converged);
  CHECK_THAT(testdata::dense(r.estimate.position), testdata::IsApprox(truth.position, 1e-6));
  CHECK_THAT(r.estimate.omega,
             Catch::Matchers::WithinAbs(resection::wrap_angle(truth.omega), 1e-9));
}

namespace {
// 12 exact photo points of `eo` (f = 153 mm, rays within ±40 mm × ±30 mm of the principal
// point), each on the plane through P with normal n (metres, ground frame).
resection::Problem<double> field_on_plane(const resection::ExteriorOrientation<double>& eo,
                                          const Eigen::Vector3d& P, const Eigen::Vector3d& n) {
  resection::Problem<double> pb;
  pb.interior.f = 153;
  const Eigen::Matrix3d M = resection::rotation_matrix(eo.omega, eo.phi, eo.kappa);
  for (int i = 0; i < 12; ++i) {
    resection::ControlPoint<double> c;
    c.id = std::to_string(i + 1);
    const Eigen::Vector3d ray =
        M.transpose() * Eigen::Vector3d(40.0 * (i % 4 - 1.5) / 1.5, 30.0 * (i / 4 - 1), -153);
    c.ground = eo.position + ((P - eo.position).dot(n) / ray.dot(n)) * ray;
    c.image = resection::project(eo, pb.interior, c.ground);
    pb.points.push_back(c);
  }
  return pb;
}

// A camera at (0, 0, 1.6) m looking up `elevation` degrees (φ = κ = 0), and the horizontal
// direction it looks in (unit).
resection::ExteriorOrientation<double> looking_up(double elevation, Eigen::Vector3d* ahead) {
  resection::ExteriorOrientation<double> eo;
  eo.position << 0, 0, 1.6;
  eo.omega = resection::deg_to_rad(90.0 + elevation);
  const Eigen::Vector3d axis =
      -resection::rotation_matrix(eo.omega, eo.phi, eo.kappa).row(2).transpose();
  *ahead = Eigen::Vector3d(axis.x(), axis.y(), 0).normalized();
  return eo;
}
}  // namespace

TEST_CASE("a camera below a flat field, looking up at its underside, is camera_below_control",
          "[solve][status]") {
  // The mirror pose of swapped columns over terrain can look up less than 45°: a camera 50 m
  // below a horizontal field, looking up 30° (ω = 120°), is refused all the same.
  resection::ExteriorOrientation<double> under;
  under.position << 100, 200, -50;
  under.omega = resection::deg_to_rad(120.0);
  const auto ceiling = field_on_plane(under, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d::UnitZ());
  const auto refused = resection::solve(ceiling, under);
  INFO(refused.message);
  CHECK(refused.status == Status::camera_below_control);
  CHECK(refused.message.find("looking up at the underside of their nearly horizontal field") !=
        std::string::npos);
  // A hillside sloping up 30° away from a camera in the valley, below all its points and
  // looking up 15°: the camera is on the side the slope faces, a terrestrial photo: accepted.
  Eigen::Vector3d ahead;
  const auto valley = looking_up(15, &ahead);
  const double slope = resection::deg_to_rad(30.0);
  const Eigen::Vector3d normal =
      -std::sin(slope) * ahead + std::cos(slope) * Eigen::Vector3d::UnitZ();
  const auto hill =
      field_on_plane(valley, valley.position + 200 * ahead + Eigen::Vector3d(0, 0, 10), normal);
  double lowest = 1e9;
  for (const auto& c : hill.points) lowest = std::min(lowest, c.ground.z());
  REQUIRE(lowest > valley.position.z());  // the camera is below every point
  const auto accepted = resection::solve(hill, valley);
  INFO(accepted.message);
  CHECK(accepted.status == Status::converged);
  CHECK_THAT(testdata::dense(accepted.estimate.position),
             testdata::IsApprox(valley.position, 1e-6));
  // A tower's wall 20 m away photographed looking up 55° (ω = 145°): steeper than 45°, but the
  // mirror image of a wall lies behind it, not below: accepted.
  Eigen::Vector3d level;
  const auto street = looking_up(55, &level);
  const auto tower = field_on_plane(street, street.position + 20 * level, level);
  const auto up55 = resection::solve(tower, street);
  INFO(up55.message);
  CHECK(up55.status == Status::converged);
}

TEST_CASE("point_behind_camera names the first point behind, wherever it lies in the pass",
          "[solve][status]") {
  // The last pass over the points takes them two at a time: the first point behind may be the
  // first or the second of a pair, or the last one of an odd count; a second one behind, later,
  // must not replace it.
  for (int n : {10, 11}) {
    for (int k = 0; k <= n; ++k) {
      auto s = testdata::near_vertical(n, 9, 0.0);
      resection::ControlPoint<double> above;
      above.id = "high";
      above.ground = s.truth.position + Eigen::Vector3d(50.0, -30.0, 400.0);
      above.image = resection::project(s.truth, s.problem.interior, above.ground);
      auto& pts = s.problem.points;
      pts.insert(pts.begin() + k, above);
      if (k + 3 <= n) {  // a second point behind, three places later
        resection::ControlPoint<double> second = above;
        second.id = "high2";
        second.ground = s.truth.position + Eigen::Vector3d(-40.0, 20.0, 300.0);
        second.image = resection::project(s.truth, s.problem.interior, second.ground);
        pts.insert(pts.begin() + k + 3, second);
      }
      resection::Options<double> o;
      o.closed_form_fallback = false;
      const auto r = resection::solve(s.problem, s.approximation, o);
      INFO("n = " << n << ", the point behind at " << k);
      CHECK(r.status == Status::point_behind_camera);
      CHECK(r.point == k);
    }
  }
}

TEST_CASE("status invalid_input", "[solve][status]") {
  const auto approx = testdata::exercise_approximation();
  auto check = [&](const resection::Problem<double>& p, const char* words) {
    const auto r = resection::solve(p, approx);
    INFO(r.message);
    CHECK(r.status == Status::invalid_input);
    CHECK(r.message.find(words) != std::string::npos);
    CHECK_FALSE(r.usable());
  };
  auto p = testdata::exercise_problem();
  p.interior.f = 0;
  check(p, "principal distance");
  p = testdata::exercise_problem();
  p.interior.f = std::nan("");
  check(p, "principal distance");
  p = testdata::exercise_problem();
  p.image_sigma(1) = -0.4;
  check(p, "standard deviations");
  p = testdata::exercise_problem();
  p.points[2].image(1) = std::numeric_limits<double>::infinity();
  check(p, "point 3 has a coordinate");
  auto bad = approx;
  bad.kappa = std::nan("");
  const auto r = resection::solve(testdata::exercise_problem(), bad);
  CHECK(r.status == Status::invalid_input);
  CHECK(r.message.find("approximation") != std::string::npos);
}

TEST_CASE("status too_few_points", "[solve][status]") {
  auto p = testdata::exercise_problem();
  p.points.resize(2);
  const auto r = resection::solve(p, testdata::exercise_approximation());
  CHECK(r.status == Status::too_few_points);
  CHECK(r.message.find("at least 3") != std::string::npos);
  CHECK(resection::solve(p).status == Status::too_few_points);
}

TEST_CASE("a default Report is not usable and says so", "[solve]") {
  const resection::Report<double> r;
  CHECK_FALSE(r.usable());
  CHECK(std::isnan(r.estimate.position.x()));
  CHECK(std::isnan(r.precision.covariance(0, 0)));
  CHECK(std::isnan(r.rcond));
}

// ---- the subsample start, solve_compact, solve_batch

TEST_CASE("the subsampled first iterations give the answer of the adjustment on all points",
          "[solve][subsample]") {
  const auto scene = testdata::near_vertical(30000, 31, 0.005);
  resection::Options<double> all;
  all.subsample_min_points = 0;
  resection::Options<double> sub;  // defaults: subsample from 20 000 points
  REQUIRE(scene.problem.points.size() >= std::size_t(sub.subsample_min_points));
  const auto a = resection::solve(scene.problem, scene.approximation, all);
  const auto s = resection::solve(scene.problem, scene.approximation, sub);
  REQUIRE(a.usable());
  REQUIRE(s.usable());
  CHECK(s.iterations < a.iterations);  // the subsample did the first corrections
  CHECK((s.estimate.position - a.estimate.position).cwiseAbs().maxCoeff() < 1e-6);
  CHECK((s.estimate.to_vector() - a.estimate.to_vector()).tail<3>().cwiseAbs().maxCoeff() < 1e-10);
  CHECK(s.precision.vtpv == Approx(a.precision.vtpv).epsilon(1e-9));
  for (int j = 0; j < 6; ++j)
    CHECK(s.precision.std_dev_apriori(j) == Approx(a.precision.std_dev_apriori(j)).epsilon(1e-6));
  // Against the truth: the answer is the adjustment's, not the subsample's.
  CHECK((s.estimate.position - scene.truth.position).norm() <
        5 * s.precision.std_dev.head<3>().norm());
}

namespace {
void check_same_solution(const resection::Solution<double>& c, const resection::Report<double>& r) {
  CHECK(c.status == r.status);
  CHECK(c.iterations == r.iterations);
  CHECK(c.point == r.point);
  CHECK(c.approximation_source == r.approximation_source);
  CHECK(c.num_observations == r.num_observations);
  CHECK(c.num_points == r.num_points);
  CHECK(c.num_parameters == r.num_parameters);
  CHECK(c.relative_precision == r.relative_precision);
  CHECK(c.precision.redundancy == r.precision.redundancy);
  if (!r.usable()) return;
  CHECK((c.estimate.to_vector() - r.estimate.to_vector()).cwiseAbs().maxCoeff() == 0.0);
  CHECK((c.approximation.to_vector() - r.approximation.to_vector()).cwiseAbs().maxCoeff() == 0.0);
  CHECK(c.rcond == r.rcond);
  CHECK((c.precision.covariance - r.precision.covariance).cwiseAbs().maxCoeff() == 0.0);
  CHECK((c.precision.covariance_apriori - r.precision.covariance_apriori).cwiseAbs().maxCoeff() ==
        0.0);
  CHECK((c.precision.correlation - r.precision.correlation).cwiseAbs().maxCoeff() == 0.0);
  CHECK((c.precision.std_dev - r.precision.std_dev).cwiseAbs().maxCoeff() == 0.0);
  CHECK((c.precision.std_dev_apriori - r.precision.std_dev_apriori).cwiseAbs().maxCoeff() == 0.0);
  CHECK(c.precision.vtpv == r.precision.vtpv);
  CHECK(c.precision.sigma0_squared == r.precision.sigma0_squared);
}
}  // namespace

TEST_CASE("solve_compact() returns solve()'s answer, on its fast path and off it",
          "[batch][solve_compact]") {
  const auto exercise = testdata::exercise_problem();
  const auto approx = testdata::exercise_approximation();
  check_same_solution(resection::solve_compact(exercise, approx),
                      resection::solve(exercise, approx));
  // Off the fast path: weighted ground (another model), a start that needs the closed form
  // (κ + 180°), a point behind the camera, too few points.
  auto ground = exercise;
  ground.ground_sigma << 0.5, 0.5, 0.5;
  check_same_solution(resection::solve_compact(ground, approx), resection::solve(ground, approx));
  auto flipped = approx;
  flipped.kappa += deg_to_rad(180.0);
  const auto cf = resection::solve_compact(exercise, flipped);
  CHECK(cf.approximation_source == resection::ApproximationSource::closed_form_after_given_failed);
  check_same_solution(cf, resection::solve(exercise, flipped));
  auto few = exercise;
  few.points.resize(2);
  const auto f = resection::solve_compact(few, approx);
  CHECK(f.status == Status::too_few_points);
  check_same_solution(f, resection::solve(few, approx));
}

TEST_CASE("solve_batch() keeps the input order and gives the same answers on any thread count",
          "[batch]") {
  std::vector<resection::Problem<double>> problems;
  std::vector<resection::ExteriorOrientation<double>> approximations;
  for (unsigned i = 0; i < 300; ++i) {
    auto s = testdata::near_vertical(7 + int(i % 14), 900 + i, 0.005);
    problems.push_back(s.problem);
    approximations.push_back(s.approximation);
  }
  approximations[17].omega = std::numeric_limits<double>::quiet_NaN();  // none: closed form
  problems[42].points.resize(2);                                        // too few points
  const auto one = resection::solve_batch(problems, approximations, {}, 1);
  std::vector<resection::Solution<double>> two;
  resection::solve_batch(problems, approximations, two, {}, 2);
  const auto all = resection::solve_batch(problems, approximations, {}, 0);
  REQUIRE(one.size() == problems.size());
  REQUIRE(two.size() == problems.size());
  REQUIRE(all.size() == problems.size());
  for (std::size_t i = 0; i < problems.size(); ++i) {
    INFO("problem " << i);
    const auto ref =
        i == 17 ? resection::solve(problems[i]) : resection::solve(problems[i], approximations[i]);
    check_same_solution(one[i], ref);
    check_same_solution(two[i], ref);
    check_same_solution(all[i], ref);
  }
  CHECK(one[17].approximation_source == resection::ApproximationSource::closed_form);
  CHECK(one[17].usable());
  CHECK(one[42].status == Status::too_few_points);
  // The output vector kept for another batch (the problems in reverse order, so that each record
  // held another problem's answer, usable or not): every field replaced.
  const std::vector<resection::Problem<double>> reversed(problems.rbegin(), problems.rend());
  const std::vector<resection::ExteriorOrientation<double>> reversed_approx(approximations.rbegin(),
                                                                            approximations.rend());
  resection::solve_batch(reversed, reversed_approx, two, {}, 2);
  REQUIRE(two.size() == problems.size());
  for (std::size_t i = 0; i < problems.size(); ++i) {
    INFO("reused record " << i);
    check_same_solution(two[i], problems.size() - 1 - i == 17
                                    ? resection::solve(reversed[i])
                                    : resection::solve(reversed[i], reversed_approx[i]));
  }
  // Mismatched sizes: every result says invalid_input.
  approximations.pop_back();
  for (const auto& s : resection::solve_batch(problems, approximations, {}, 2))
    CHECK(s.status == Status::invalid_input);
}

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define RESECTION_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define RESECTION_TEST_SANITIZED 1
#endif
#endif

TEST_CASE("parallel_for() runs on the threads it can create, never terminates", "[batch]") {
#ifdef RESECTION_TEST_SANITIZED
  WARN("skipped: a sanitizer's shadow memory does not fit under an address-space limit");
#else
  // In a child process whose address space allows about ten more 8 MiB thread stacks:
  // asking for 1000 threads makes std::thread's constructor throw std::system_error after a
  // few. Before the fix parallel_for() then destroyed joinable threads (std::terminate).
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    long pages = 0;
    std::FILE* statm = std::fopen("/proc/self/statm", "r");
    if (statm == nullptr || std::fscanf(statm, "%ld", &pages) != 1) _exit(2);
    std::fclose(statm);
    const rlim_t limit = rlim_t(pages) * rlim_t(sysconf(_SC_PAGESIZE)) + (rlim_t(96) << 20);
    const rlimit rl{limit, limit};
    if (setrlimit(RLIMIT_AS, &rl) != 0) _exit(3);
    std::vector<std::atomic<int>> calls(5000);
    for (auto& c : calls) c = 0;
    resection::parallel_for(calls.size(), 1000, [&](std::size_t i) { ++calls[i]; });
    const bool once =
        std::all_of(calls.begin(), calls.end(), [](const std::atomic<int>& c) { return c == 1; });
    _exit(once ? 0 : 1);
  }
  int status = 0;
  REQUIRE(waitpid(child, &status, 0) == child);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
#endif
}

TEST_CASE("parallel_for() calls every index once and passes an exception on", "[batch]") {
  // Counts below, at and far above the number of threads and of the smallest chunk (guided
  // chunks: a quarter of each worker's share of what is left, at least count/(256·workers)).
  for (std::size_t count :
       {std::size_t(1), std::size_t(2), std::size_t(7), std::size_t(1000), std::size_t(100003)})
    for (int threads : {1, 2, 3, 8}) {
      std::vector<std::atomic<int>> calls(count);
      for (auto& c : calls) c = 0;
      resection::parallel_for(count, threads, [&](std::size_t i) { ++calls[i]; });
      CHECK(std::all_of(calls.begin(), calls.end(),
                        [](const std::atomic<int>& c) { return c == 1; }));
    }
  CHECK_THROWS_AS(resection::parallel_for(100, 2,
                                          [](std::size_t i) {
                                            if (i == 57) throw std::runtime_error("57");
                                          }),
                  std::runtime_error);
}
