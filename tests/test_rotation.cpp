// rotation.hpp: M = R(κ)R(φ)R(ω) entry by entry as the source document writes it, orthonormality,
// and the derivatives against central differences and automatic differentiation.

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <resection/rotation.hpp>
#include <unsupported/Eigen/AutoDiff>

#include "support/eigen_matchers.hpp"

using resection::Matrix3;

namespace {
// The elementary rotations exactly as printed in rotation.hpp's header, built from Eigen's
// AngleAxis (passive: AngleAxis(−θ)), independent of resection's code.
Eigen::Matrix3d reference_M(double w, double p, double k) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  return (AngleAxisd(-k, Vector3d::UnitZ()) * AngleAxisd(-p, Vector3d::UnitY()) *
          AngleAxisd(-w, Vector3d::UnitX()))
      .toRotationMatrix();
}
}  // namespace

TEMPLATE_TEST_CASE("M is orthonormal with determinant 1", "[rotation]", float, double) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-3.14, 3.14);
  const double tol = std::is_same<TestType, float>::value ? 1e-5 : 1e-14;
  for (int i = 0; i < 200; ++i) {
    const auto M = resection::rotation_matrix<TestType>(TestType(U(rng)), TestType(U(rng) / 2),
                                                        TestType(U(rng)));
    CHECK_THAT(testdata::dense(M * M.transpose()),
               testdata::IsApprox(Eigen::Matrix3d::Identity(), tol));
    CHECK(double(M.determinant()) == Approx(1.0).margin(tol));
  }
}

TEST_CASE("M equals R(kappa) R(phi) R(omega), entry by entry", "[rotation]") {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> U(-3.14, 3.14);
  for (int i = 0; i < 100; ++i) {
    const double w = U(rng), p = U(rng) / 2, k = U(rng);
    CHECK_THAT(testdata::dense(resection::rotation_matrix(w, p, k)),
               testdata::IsApprox(reference_M(w, p, k), 1e-14));
  }
}

TEST_CASE("M at written-out angles", "[rotation]") {
  // ω = φ = 0, κ = 30°: M = [[cos 30°, sin 30°, 0], [−sin 30°, cos 30°, 0], [0, 0, 1]].
  const double c = std::sqrt(3.0) / 2, s = 0.5;
  Eigen::Matrix3d expected;
  expected << c, s, 0, -s, c, 0, 0, 0, 1;
  CHECK_THAT(testdata::dense(resection::rotation_matrix(0.0, 0.0, M_PI / 6)),
             testdata::IsApprox(expected, 1e-15));
  // ω = 90°: R(ω) maps Y to −Z... m32 = −sin ω cos φ = −1, m23 = sin ω cos κ = 1.
  Eigen::Matrix3d w90;
  w90 << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  CHECK_THAT(testdata::dense(resection::rotation_matrix(M_PI / 2, 0.0, 0.0)),
             testdata::IsApprox(w90, 1e-15));
  // φ = 90°: m13 = −cos ω sin φ cos κ = −1, m31 = sin φ = 1.
  Eigen::Matrix3d p90;
  p90 << 0, 0, -1, 0, 1, 0, 1, 0, 0;
  CHECK_THAT(testdata::dense(resection::rotation_matrix(0.0, M_PI / 2, 0.0)),
             testdata::IsApprox(p90, 1e-15));
  // The matrix at ω = 10°, φ = 20°, κ = 30°, every entry from its printed formula.
  const double w = 10 * M_PI / 180, p = 20 * M_PI / 180, k = 30 * M_PI / 180;
  const double sw = std::sin(w), cw = std::cos(w), sp = std::sin(p), cp = std::cos(p),
               sk = std::sin(k), ck = std::cos(k);
  Eigen::Matrix3d seed;
  seed << cp * ck, cw * sk + sw * sp * ck, sw * sk - cw * sp * ck,  //
      -cp * sk, cw * ck - sw * sp * sk, sw * ck + cw * sp * sk,     //
      sp, -sw * cp, cw * cp;
  CHECK_THAT(testdata::dense(resection::rotation_matrix(w, p, k)), testdata::IsApprox(seed, 1e-15));
}

namespace {
template <typename T>
void check_derivatives(T w, T p, T k, double tol) {
  const auto r = resection::rotation_with_derivatives<T>(w, p, k);
  CHECK_THAT(testdata::dense(r.M), testdata::IsApprox(resection::rotation_matrix<T>(w, p, k), 0.0));
  // Automatic differentiation.
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<T, 3, 1>>;
  const AD aw(w, 3, 0), ap(p, 3, 1), ak(k, 3, 2);
  const auto Mad = resection::rotation_matrix<AD>(aw, ap, ak);
  Eigen::Matrix<T, 3, 3> dw, dp, dk;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      dw(i, j) = Mad(i, j).derivatives()(0);
      dp(i, j) = Mad(i, j).derivatives()(1);
      dk(i, j) = Mad(i, j).derivatives()(2);
    }
  CHECK_THAT(testdata::dense(r.dM_domega), testdata::IsApprox(dw, tol));
  CHECK_THAT(testdata::dense(r.dM_dphi), testdata::IsApprox(dp, tol));
  CHECK_THAT(testdata::dense(r.dM_dkappa), testdata::IsApprox(dk, tol));
  // Central differences in double.
  const double h = 1e-6, W = double(w), P = double(p), K = double(k);
  auto M = [](double a, double b, double c) { return resection::rotation_matrix(a, b, c); };
  const Eigen::Matrix3d nw = (M(W + h, P, K) - M(W - h, P, K)) / (2 * h);
  const Eigen::Matrix3d np = (M(W, P + h, K) - M(W, P - h, K)) / (2 * h);
  const Eigen::Matrix3d nk = (M(W, P, K + h) - M(W, P, K - h)) / (2 * h);
  const double ntol = std::max(tol, 1e-9);
  CHECK_THAT(testdata::dense(r.dM_domega), testdata::IsApprox(nw, ntol));
  CHECK_THAT(testdata::dense(r.dM_dphi), testdata::IsApprox(np, ntol));
  CHECK_THAT(testdata::dense(r.dM_dkappa), testdata::IsApprox(nk, ntol));
}
}  // namespace

TEMPLATE_TEST_CASE("dM/d(omega, phi, kappa) against autodiff and central differences", "[rotation]",
                   float, double) {
  const double tol = std::is_same<TestType, float>::value ? 1e-6 : 1e-15;
  using T = TestType;
  SECTION("all angles zero") {
    check_derivatives<T>(T(0), T(0), T(0), tol);
  }
  SECTION("phi near +-90 degrees") {
    check_derivatives<T>(T(0.3), T(M_PI / 2 - 1e-4), T(-1.1), tol);
    check_derivatives<T>(T(-0.7), T(-M_PI / 2 + 1e-4), T(2.9), tol);
  }
  SECTION("random orientations") {
    std::mt19937 rng(13);
    std::uniform_real_distribution<double> U(-3.14, 3.14);
    for (int i = 0; i < 50; ++i) check_derivatives<T>(T(U(rng)), T(U(rng) / 2), T(U(rng)), tol);
  }
}

// ---- conventions.hpp: quaternion and OpenCV's rvec/tvec, with their covariances

#include <resection/conventions.hpp>

TEST_CASE("conventions: quaternion and OpenCV rvec/tvec round trips", "[conventions]") {
  using resection::ExteriorOrientation;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int t = 0; t < 1000; ++t) {
    auto eo = ExteriorOrientation<double>::from_degrees(1000 * U(rng), 2000 * U(rng), 500 * U(rng),
                                                        179 * U(rng), 89 * U(rng), 179 * U(rng));
    const Eigen::Matrix3d M = resection::rotation_matrix(eo.omega, eo.phi, eo.kappa);
    const auto q = resection::quaternion_of(eo);
    CHECK(q.w() >= 0);
    CHECK(std::abs(q.norm() - 1) < 1e-14);
    CHECK((q.toRotationMatrix() - M).cwiseAbs().maxCoeff() < 1e-12);
    const auto cv = resection::to_opencv(eo);
    CHECK(cv.rvec.norm() <= resection::pi<double>() + 1e-12);
    const auto back = resection::from_opencv_pose(cv);
    CHECK((back.position - eo.position).norm() < 1e-9);
    const Eigen::Matrix3d M2 = resection::rotation_matrix(back.omega, back.phi, back.kappa);
    CHECK((M2 - M).cwiseAbs().maxCoeff() < 1e-12);
    // A ground point in front of the camera is in front (z > 0) in OpenCV's frame.
    const Eigen::Vector3d X = eo.position + M.transpose() * Eigen::Vector3d(0.1, -0.2, -1.0);
    const Eigen::Vector3d Xc =
        Eigen::AngleAxisd(cv.rvec.norm(), cv.rvec.normalized()).toRotationMatrix() * X + cv.tvec;
    CHECK(Xc.z() == Approx(1.0).epsilon(1e-9));
    CHECK(Xc.x() == Approx(0.1).epsilon(1e-9));
    CHECK(Xc.y() == Approx(0.2).epsilon(1e-9));  // y down
  }
}

TEST_CASE("conventions: OpenCV numbers written out by hand", "[conventions]") {
  // ω = 190°, φ = κ = 0: R(ω) = [[1,0,0],[0,c,s],[0,−s,c]] with c = −cos 10°, s = −sin 10°, so
  // R_cv = diag(1,−1,−1)·R(ω) = [[1,0,0],[0,cos 10°,sin 10°],[0,−sin 10°,cos 10°]], a rotation
  // by −10° about x: rvec = (−0.17453292519943295, 0, 0); tvec = −R_cv·C.
  const auto eo = resection::ExteriorOrientation<double>::from_degrees(100, 200, 300, 190, 0, 0);
  const auto cv = resection::to_opencv(eo);
  CHECK(cv.rvec(0) == Approx(-0.17453292519943295).epsilon(1e-14));
  CHECK(std::abs(cv.rvec(1)) < 1e-15);
  CHECK(std::abs(cv.rvec(2)) < 1e-15);
  const double c10 = std::cos(resection::deg_to_rad(10.0)),
               s10 = std::sin(resection::deg_to_rad(10.0));
  CHECK(cv.tvec(0) == Approx(-100).epsilon(1e-14));
  CHECK(cv.tvec(1) == Approx(-(200 * c10 + 300 * s10)).epsilon(1e-14));
  CHECK(cv.tvec(2) == Approx(-(-200 * s10 + 300 * c10)).epsilon(1e-14));
  // The covariance: ∂tvec/∂C = −R_cv keeps an isotropic position covariance (angles exact);
  // with the position exact, ∂rvec_x/∂ω = −1: σ(rvec_x) = σω.
  Eigen::Matrix<double, 6, 6> S = Eigen::Matrix<double, 6, 6>::Zero();
  S.diagonal() << 0.04, 0.04, 0.04, 0, 0, 0;
  const auto Cp = resection::opencv_covariance(eo, S);
  for (int k = 3; k < 6; ++k) CHECK(Cp(k, k) == Approx(0.04).epsilon(1e-6));
  CHECK(std::abs(Cp(3, 4)) < 1e-9);
  CHECK(Cp.topLeftCorner<3, 3>().cwiseAbs().maxCoeff() == 0);
  S.diagonal() << 0, 0, 0, 1e-8, 4e-8, 9e-8;
  const auto Ca = resection::opencv_covariance(eo, S);
  CHECK(Ca(0, 0) == Approx(1e-8).epsilon(1e-6));
  // R(ω) turns by −ω about x in the usual right-handed sense: M = R_x(−190°) =
  // R_x(170°), whose quaternion is (cos 85°, sin 85°, 0, 0).
  const auto q = resection::quaternion_of(eo);
  CHECK(q.w() == Approx(std::cos(resection::deg_to_rad(85.0))).epsilon(1e-12));
  CHECK(q.x() == Approx(std::sin(resection::deg_to_rad(85.0))).epsilon(1e-12));
  // σ of the quaternion: ∂(w, x)/∂ω = ±(x, −w)/2 ⇒ var(w) = x²σω²/4, var(x) = w²σω²/4.
  const auto Cq = resection::quaternion_covariance(eo, S);
  CHECK(Cq(0, 0) == Approx(q.x() * q.x() * 1e-8 / 4).epsilon(1e-6));
  CHECK(Cq(1, 1) == Approx(q.w() * q.w() * 1e-8 / 4).epsilon(1e-6));
}

TEST_CASE("conventions: heading, pitch, roll round trips and hand-derived values",
          "[conventions]") {
  using resection::ExteriorOrientation;
  using resection::rad_to_deg;
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int t = 0; t < 1000; ++t) {
    const auto eo =
        ExteriorOrientation<double>::from_degrees(0, 0, 0, 179 * U(rng), 89 * U(rng), 179 * U(rng));
    const auto h = resection::heading_pitch_roll(eo);
    CHECK(h.heading >= 0);
    CHECK(h.heading < 2 * resection::pi<double>());
    CHECK(std::abs(h.pitch) <= resection::pi<double>() / 2);
    double o = 0, p = 0, k = 0;
    resection::angles_from_heading_pitch_roll(h, o, p, k);
    const Eigen::Matrix3d M = resection::rotation_matrix(eo.omega, eo.phi, eo.kappa);
    CHECK((resection::rotation_matrix(o, p, k) - M).cwiseAbs().maxCoeff() < 1e-12);
    CHECK(std::abs(o - eo.omega) < 1e-12);  // |φ| < 90°: the same angles come back
    CHECK(std::abs(p - eo.phi) < 1e-12);
    CHECK(std::abs(k - eo.kappa) < 1e-12);
  }
  // Written out from R_nb = P·Mᵀ·P (conventions.hpp): M = R(κ) alone gives R_nb = R_z(−κ), so
  // κ = 30° is heading 330° (the image's +y axis, row 2 of M = (−sin 30°, cos 30°, 0) in
  // east-north-up, points 30° west of north); M = R(ω) gives R_nb = R_y(ω): ω = 10° is pitch
  // +10°; M = R(φ) gives R_x(φ): φ = 10° is roll +10°.
  auto hpr_deg = [&](double om, double ph, double ka) {
    const auto h = resection::heading_pitch_roll(
        ExteriorOrientation<double>::from_degrees(0, 0, 0, om, ph, ka));
    return Eigen::Vector3d(rad_to_deg(h.heading), rad_to_deg(h.pitch), rad_to_deg(h.roll));
  };
  CHECK((hpr_deg(0, 0, 30) - Eigen::Vector3d(330, 0, 0)).norm() < 1e-12);
  CHECK((hpr_deg(10, 0, 0) - Eigen::Vector3d(0, 10, 0)).norm() < 1e-12);
  CHECK((hpr_deg(0, 10, 0) - Eigen::Vector3d(0, 0, 10)).norm() < 1e-12);
  CHECK((hpr_deg(0, 0, -90) - Eigen::Vector3d(90, 0, 0)).norm() < 1e-12);
  CHECK(hpr_deg(0, 0, 0).norm() == 0);
  // Covariance: R_nb = R_y(ω)·R_x(φ)·R_z(−κ), so at ω = φ = 0 a small (dω, dφ, dκ) is the rotation
  // vector (dφ, dω, −dκ) in NED, and (dρ, dθ) = R_z(ψ)ᵀ(dφ, dω), dψ = −dκ. With ψ = 330°:
  // var θ = sin²ψ σφ² + cos²ψ σω², var ρ = cos²ψ σφ² + sin²ψ σω², var ψ = σκ²; position exact.
  const auto eo = ExteriorOrientation<double>::from_degrees(500, 600, 700, 0, 0, 30);
  Eigen::Matrix<double, 6, 6> S = Eigen::Matrix<double, 6, 6>::Zero();
  S.diagonal() << 4, 4, 4, 1e-8, 4e-8, 9e-8;
  const Eigen::Matrix3d C = resection::heading_pitch_roll_covariance(eo, S);
  CHECK(C(0, 0) == Approx(9e-8).epsilon(1e-6));
  CHECK(C(1, 1) == Approx(0.25 * 4e-8 + 0.75 * 1e-8).epsilon(1e-6));
  CHECK(C(2, 2) == Approx(0.75 * 4e-8 + 0.25 * 1e-8).epsilon(1e-6));
  // cov(θ, ρ) = sψ·cψ·(σω² − σφ²), from θ = −sψ·dφ + cψ·dω and ρ = cψ·dφ + sψ·dω.
  const double s = std::sin(resection::deg_to_rad(330.0)),
               c = std::cos(resection::deg_to_rad(330.0));
  CHECK(C(1, 2) == Approx(-s * c * 4e-8 + c * s * 1e-8).epsilon(1e-6));
  CHECK(std::abs(C(0, 1)) < 1e-15);
  // No jump at heading 0 = 360°: the covariance at κ = 0 is σκ² too.
  const auto C0 = resection::heading_pitch_roll_covariance(
      ExteriorOrientation<double>::from_degrees(0, 0, 0, 0, 0, 0), S);
  CHECK(C0(0, 0) == Approx(9e-8).epsilon(1e-6));
}
