// collinearity.hpp: the projection against an independent formulation, and the analytic 2×6
// Jacobian against automatic differentiation and central differences, for float and double, in
// three regimes (all angles zero, φ near ±90°, random orientations).

#include <catch2/catch.hpp>
#include <random>
#include <resection/collinearity.hpp>
#include <unsupported/Eigen/AutoDiff>

#include "support/eigen_matchers.hpp"
#include "support/reference_solver.hpp"

using resection::ExteriorOrientation;
using resection::InteriorOrientation;

namespace {

// A ground point in front of the camera: Q = (a, b, −depth) in the image frame, X = C + Mᵀ·Q.
Eigen::Vector3d point_in_front(const ExteriorOrientation<double>& eo, double a, double b,
                               double depth) {
  const Eigen::Matrix3d M = resection::rotation_matrix(eo.omega, eo.phi, eo.kappa);
  return eo.position + M.transpose() * Eigen::Vector3d(a, b, -depth);
}

template <typename T>
void check_jacobian(const ExteriorOrientation<double>& eo_d, const Eigen::Vector3d& X_d,
                    double rel_tol) {
  const InteriorOrientation<T> io{T(153.01), T(0.02), T(-0.03)};
  const ExteriorOrientation<T> eo = eo_d.template cast<T>();
  const resection::Vector3<T> X = X_d.template cast<T>();
  resection::Matrix26<T> J;
  T depth;
  const auto xy = resection::Collinearity<T>(eo, io).project(X, J, &depth);
  CHECK(double(depth) < 0);  // in front of the camera: Qz < 0
  CHECK_THAT(testdata::dense(xy), testdata::IsApprox(resection::project(eo, io, X),
                                                     std::is_same<T, float>::value ? 1e-4 : 1e-12));

  // Automatic differentiation through the templated projection.
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<T, 6, 1>>;
  ExteriorOrientation<AD> ead;
  for (int i = 0; i < 3; ++i) ead.position(i) = AD(eo.position(i), 6, i);
  ead.omega = AD(eo.omega, 6, 3);
  ead.phi = AD(eo.phi, 6, 4);
  ead.kappa = AD(eo.kappa, 6, 5);
  const InteriorOrientation<AD> ioad{AD(io.f), AD(io.x0), AD(io.y0)};
  const resection::Vector3<AD> Xad = X.template cast<AD>();
  const auto xyad = resection::project(ead, ioad, Xad);
  resection::Matrix26<T> Jad;
  Jad.row(0) = xyad(0).derivatives().transpose();
  Jad.row(1) = xyad(1).derivatives().transpose();
  const double scale = 1.0 + double(Jad.cwiseAbs().maxCoeff());
  CHECK_THAT(testdata::dense(J), testdata::IsApprox(Jad, rel_tol * scale));

  // Central differences in double on the independent projection of the test support.
  reference::Vec6 p = eo_d.to_vector();
  Eigen::Matrix<double, 2, 6> Jn;
  for (int j = 0; j < 6; ++j) {
    const double h = j < 3 ? 1e-4 : 1e-8;
    reference::Vec6 pp = p, pm = p;
    pp(j) += h;
    pm(j) -= h;
    Jn.col(j) = (reference::project(pp, 153.01, 0.02, -0.03, X_d) -
                 reference::project(pm, 153.01, 0.02, -0.03, X_d)) /
                (2 * h);
  }
  CHECK_THAT(testdata::dense(J), testdata::IsApprox(Jn, std::max(rel_tol, 1e-6) * scale));
}

template <typename T>
void check_regimes(double rel_tol) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  SECTION("all angles zero") {
    ExteriorOrientation<double> eo;
    eo.position << 2400.0, 4200.0, 2800.0;
    for (int i = 0; i < 20; ++i)
      check_jacobian<T>(eo, point_in_front(eo, 800 * U(rng), 800 * U(rng), 1900 + 50 * U(rng)),
                        rel_tol);
  }
  SECTION("phi near +-90 degrees") {
    for (double phi : {M_PI / 2 - 1e-3, -M_PI / 2 + 1e-3, M_PI / 2 - 1e-6}) {
      const auto eo = ExteriorOrientation<double>::from_vector(
          (reference::Vec6() << 100.0, -250.0, 12.0, 0.3, phi, -2.0).finished());
      for (int i = 0; i < 10; ++i)
        check_jacobian<T>(eo, point_in_front(eo, 20 * U(rng), 20 * U(rng), 40 + 10 * U(rng)),
                          rel_tol);
    }
  }
  SECTION("random orientations") {
    for (int i = 0; i < 50; ++i) {
      const auto eo = ExteriorOrientation<double>::from_vector(
          (reference::Vec6() << 5e3 * U(rng), 5e3 * U(rng), 1e3 * U(rng), 3.1 * U(rng),
           1.5 * U(rng), 3.1 * U(rng))
              .finished());
      check_jacobian<T>(eo, point_in_front(eo, 300 * U(rng), 300 * U(rng), 500 + 400 * U(rng)),
                        rel_tol);
    }
  }
}

}  // namespace

TEST_CASE("projection equals the independent formula, principal point included", "[collinearity]") {
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    reference::Vec6 p;
    p << 1e3 * U(rng), 1e3 * U(rng), 2e3, 0.2 * U(rng), 0.2 * U(rng), 3 * U(rng);
    const auto eo = ExteriorOrientation<double>::from_vector(p);
    const Eigen::Vector3d X = point_in_front(eo, 500 * U(rng), 500 * U(rng), 1500);
    const InteriorOrientation<double> io{120.5, 0.7, -0.4};
    CHECK_THAT(testdata::dense(resection::project(eo, io, X)),
               testdata::IsApprox(reference::project(p, 120.5, 0.7, -0.4, X), 1e-11));
  }
}

TEST_CASE("a point straight below a nadir camera images at the principal point", "[collinearity]") {
  ExteriorOrientation<double> eo;
  eo.position << 10.0, 20.0, 1000.0;
  const InteriorOrientation<double> io{150.0, 0.5, -0.25};
  const auto xy = resection::project(eo, io, Eigen::Vector3d(10, 20, 0));
  CHECK(xy(0) == Approx(0.5).margin(1e-15));
  CHECK(xy(1) == Approx(-0.25).margin(1e-15));
  // x grows with X and y with Y for a nadir image with κ = 0 (the library's axes): scale f/H.
  const auto east = resection::project(eo, io, Eigen::Vector3d(110, 20, 0));
  CHECK(east(0) == Approx(0.5 + 150.0 * 100 / 1000).epsilon(1e-14));
  const auto north = resection::project(eo, io, Eigen::Vector3d(10, 120, 0));
  CHECK(north(1) == Approx(-0.25 + 150.0 * 100 / 1000).epsilon(1e-14));
}

TEST_CASE("analytic Jacobian, double", "[collinearity]") {
  check_regimes<double>(1e-12);
}
TEST_CASE("analytic Jacobian, float", "[collinearity]") {
  check_regimes<float>(2e-5);
}

// Every member compiles for each scalar type.
template class resection::Collinearity<float>;
template class resection::Collinearity<double>;
template class resection::Collinearity<Eigen::AutoDiffScalar<Eigen::Matrix<double, 6, 1>>>;
