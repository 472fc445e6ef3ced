#pragma once
// An independent resection for cross-checks: the rotation built from Eigen's AngleAxis (not
// resection's rotation.hpp), the projection written out again, a central-difference Jacobian,
// and a dense 2n×6 design matrix solved by QR. Slow and simple on purpose; tests only.

#include <Eigen/Dense>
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

// Gauss–Newton with a numerical Jacobian; P = diag(1/σx², 1/σy²).
inline Result solve(const std::vector<Point>& pts, double f, double x0, double y0,
                    const Eigen::Vector2d& sigma, Vec6 x, int iterations = 30) {
  const int n = static_cast<int>(pts.size());
  Eigen::MatrixXd A(2 * n, 6);
  Eigen::VectorXd l(2 * n), w(2 * n);
  auto residuals = [&](const Vec6& p) {
    Eigen::VectorXd r(2 * n);
    for (int i = 0; i < n; ++i) r.segment<2>(2 * i) = project(p, f, x0, y0, pts[i].XYZ) - pts[i].xy;
    return r;
  };
  Result out;
  for (int i = 0; i < n; ++i) w.segment<2>(2 * i) = sigma.cwiseAbs2().cwiseInverse();
  const Eigen::VectorXd sw = w.cwiseSqrt();
  for (int it = 0; it < iterations; ++it) {
    l = residuals(x);
    for (int j = 0; j < 6; ++j) {
      const double h = j < 3 ? 1e-4 : 1e-7;
      Vec6 xp = x, xm = x;
      xp(j) += h;
      xm(j) -= h;
      A.col(j) = (residuals(xp) - residuals(xm)) / (2 * h);
    }
    const Eigen::MatrixXd As = sw.asDiagonal() * A;
    const Vec6 dx = As.colPivHouseholderQr().solve(-(sw.asDiagonal() * l));
    x += dx;
    ++out.iterations;
    if (dx.head<3>().cwiseAbs().maxCoeff() < 1e-9 && dx.tail<3>().cwiseAbs().maxCoeff() < 1e-13)
      break;
  }
  l = residuals(x);
  out.x = x;
  out.vtpv = l.dot(w.cwiseProduct(l));
  const Eigen::MatrixXd N = A.transpose() * w.asDiagonal() * A;
  out.Qxx = N.inverse();
  return out;
}

}  // namespace reference
