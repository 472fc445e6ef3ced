// rotation.hpp: M = R(κ)R(φ)R(ω) entry by entry as the seed writes it, orthonormality, and the
// derivatives against central differences and automatic differentiation.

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
  // The seed's matrix at ω = 10°, φ = 20°, κ = 30°, every entry from its printed formula.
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
