#pragma once
// An independent resection for cross-checks: the rotation built from Eigen's AngleAxis (not
// resection's rotation.hpp), the projection written out again, a central-difference Jacobian,
// and a dense 2n×6 design matrix solved by QR. Slow and simple on purpose; tests only.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace reference {

using Vec6 = Eigen::Matrix<double, 6, 1>;

// M = R(κ)R(φ)R(ω) with R(θ) about an axis the *passive* rotation, i.e. AngleAxis(−θ).
inline Eigen::Matrix3d rotation(double omega, double phi, double kappa) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  return (AngleAxisd(-kappa, Vector3d::UnitZ()) * AngleAxisd(-phi, Vector3d::UnitY()) *
          AngleAxisd(-omega, Vector3d::UnitX()))
      .toRotationMatrix();
}

struct Point {
  Eigen::Vector2d xy;   // mm
  Eigen::Vector3d XYZ;  // m
};

// x = x0 − f·(M(X − C))_1/(M(X − C))_3, y likewise.
inline Eigen::Vector2d project(const Vec6& p, double f, double x0, double y0,
                               const Eigen::Vector3d& X) {
  const Eigen::Vector3d q = rotation(p(3), p(4), p(5)) * (X - p.head<3>());
  return {x0 - f * q.x() / q.z(), y0 - f * q.y() / q.z()};
}

struct Result {
  Vec6 x;
  double vtpv = 0;
  Eigen::Matrix<double, 6, 6> Qxx;  // N⁻¹
  int iterations = 0;
};

// Gauss–Newton with a numerical Jacobian; P = diag(1/σx², 1/σy²). Compiled once, in
// reference_solver.cpp (its dense QR and inverse cost every test file seconds to instantiate).
Result solve(const std::vector<Point>& pts, double f, double x0, double y0,
             const Eigen::Vector2d& sigma, Vec6 x, int iterations = 30);

}  // namespace reference
