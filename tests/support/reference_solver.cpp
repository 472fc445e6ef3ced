// The independent resection of reference_solver.hpp, compiled once for all the tests.

#include "reference_solver.hpp"

#include <Eigen/Dense>

namespace reference {

Result solve(const std::vector<Point>& pts, double f, double x0, double y0,
             const Eigen::Vector2d& sigma, Vec6 x, int iterations) {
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
