#pragma once
// The benchmark's reference solution: Gauss–Newton in long double (x87, 64-bit mantissa), with
// the rotation matrix M = R(κ)R(φ)R(ω) written out again, a central-difference Jacobian and the
// normal equations summed point by point; iterated until the correction stops shrinking.
// Independent of the library's solver (it shares only the problem's data), so every solver's
// answer, resection's included, is compared with it.

#include <Eigen/Core>
#include <Eigen/Dense>
#include <cmath>
#include <resection/observations.hpp>

namespace bench {

using LD = long double;
using Vec6L = Eigen::Matrix<LD, 6, 1>;

struct Pose {
  Eigen::Vector3d centre = Eigen::Vector3d::Constant(NAN);  // X0 Y0 Z0 [m]
  Eigen::Vector3d angles = Eigen::Vector3d::Constant(NAN);  // ω φ κ [rad]
  bool ok = false;
};

// x = x0 − f·(M(X − C))₁/(M(X − C))₃ with M = R(κ)R(φ)R(ω), in long double.
inline Eigen::Matrix<LD, 2, 1> project_ld(const Vec6L& p, LD f, LD x0, LD y0,
                                          const Eigen::Matrix<LD, 3, 1>& X) {
  const LD so = std::sin(p(3)), co = std::cos(p(3)), sp = std::sin(p(4)), cp = std::cos(p(4)),
           sk = std::sin(p(5)), ck = std::cos(p(5));
  Eigen::Matrix<LD, 3, 3> M;
  M << cp * ck, co * sk + so * sp * ck, so * sk - co * sp * ck,  //
      -cp * sk, co * ck - so * sp * sk, so * ck + co * sp * sk,  //
      sp, -so * cp, co * cp;
  const Eigen::Matrix<LD, 3, 1> q = M * (X - p.head<3>());
  return {x0 - f * q(0) / q(2), y0 - f * q(1) / q(2)};
}

// The least-squares exterior orientation of `problem` from `start`, in long double.
inline Pose reference_solution(const resection::Problem<double>& problem,
                               const resection::ExteriorOrientation<double>& start) {
  const auto& pts = problem.points;
  Eigen::Matrix<LD, 3, 1> g = Eigen::Matrix<LD, 3, 1>::Zero();
  for (const auto& p : pts) g += p.ground.cast<LD>();
  g /= LD(pts.size());
  const LD f = problem.interior.f, x0 = problem.interior.x0, y0 = problem.interior.y0;
  const LD wx = 1 / (LD(problem.image_sigma(0)) * problem.image_sigma(0));
  const LD wy = 1 / (LD(problem.image_sigma(1)) * problem.image_sigma(1));
  Vec6L x = start.to_vector().cast<LD>();
  x.head<3>() -= g;
  LD last = INFINITY;
  for (int it = 0; it < 60; ++it) {
    Eigen::Matrix<LD, 6, 6> N = Eigen::Matrix<LD, 6, 6>::Zero();
    Vec6L b = Vec6L::Zero();
    for (const auto& p : pts) {
      const Eigen::Matrix<LD, 3, 1> X = p.ground.cast<LD>() - g;
      const Eigen::Matrix<LD, 2, 1> r = project_ld(x, f, x0, y0, X) - p.image.cast<LD>();
      Eigen::Matrix<LD, 2, 6> J;
      for (int j = 0; j < 6; ++j) {
        const LD h = j < 3 ? 1e-5L : 1e-8L;
        Vec6L xp = x, xm = x;
        xp(j) += h;
        xm(j) -= h;
        J.col(j) = (project_ld(xp, f, x0, y0, X) - project_ld(xm, f, x0, y0, X)) / (2 * h);
      }
      const Eigen::Matrix<LD, 2, 2> W = Eigen::Matrix<LD, 2, 1>(wx, wy).asDiagonal();
      N += J.transpose() * W * J;
      b += J.transpose() * W * r;
    }
    const Vec6L dx = -N.ldlt().solve(b);
    x += dx;
    const LD size = dx.head<3>().cwiseAbs().maxCoeff() + 1e3L * dx.tail<3>().cwiseAbs().maxCoeff();
    if (!(size == size)) return {};
    if (size < 1e-13L || (it > 3 && size >= last)) break;  // at the limit of long double
    last = size;
  }
  Pose out;
  out.centre = (x.head<3>() + g).cast<double>();
  out.angles = x.tail<3>().cast<double>();
  for (int k = 0; k < 3; ++k) out.angles(k) = std::remainder(out.angles(k), 2 * M_PI);
  out.ok = true;
  return out;
}

// Largest difference of position [m] and of angle [deg] between two poses.
inline void difference(const Pose& a, const Pose& ref, double& dm, double& ddeg) {
  if (!a.ok || !ref.ok) {
    dm = ddeg = INFINITY;
    return;
  }
  dm = (a.centre - ref.centre).cwiseAbs().maxCoeff();
  ddeg = 0;
  for (int k = 0; k < 3; ++k)
    ddeg = std::max(ddeg, std::abs(std::remainder(a.angles(k) - ref.angles(k), 2 * M_PI)));
  ddeg *= 180 / M_PI;
}

}  // namespace bench
