#pragma once
/// \file detail/kernels/residual_pass.hpp
/// Kernel: the last pass of the plain collinearity model over its points at the converged
/// estimate — vᵀPv, the residuals v = F(x) − Lb and the first point on or behind the camera —
/// two points at a time. residual_pass_reference() is the same pass written with the
/// collinearity projection of collinearity.hpp, one point at a time.

#include <Eigen/Core>
#include <cstddef>
#include <type_traits>
#include <vector>

#include "../../collinearity.hpp"
#include "lanes.hpp"
#include "point_pass.hpp"
#include "switches.hpp"

namespace resection::detail::kernels {

/// What a residual pass finds.
template <typename Scalar>
struct ResidualPass {
  Scalar vtpv = Scalar(0);           ///< vᵀPv = Σ weight·(wx·vx² + wy·vy²)
  std::ptrdiff_t first_behind = -1;  ///< the first point with Qz ≥ 0 (or NaN), else −1
};

/// Point p's residual v = F − (x, y) [mm] (written to *v) and its term of vᵀPv; *behind when
/// its Qz is not < 0.
template <typename Scalar, typename Point>
Scalar residual_of(const PointPass<Scalar, Point>& pass, const Point& p,
                   Eigen::Matrix<Scalar, 2, 1>* v, bool* behind) {
  const Eigen::Matrix<Scalar, 3, 1> Q = pass.M * (p.ground - pass.g0 - pass.c);
  const Scalar s = -pass.f / Q(2);
  *v =
      Eigen::Matrix<Scalar, 2, 1>(pass.x0 + s * Q(0) - p.image(0), pass.y0 + s * Q(1) - p.image(1));
  *behind = !(Q(2) < Scalar(0));
  return p.weight * (pass.wx * (*v)(0) * (*v)(0) + pass.wy * (*v)(1) * (*v)(1));
}

/// The reference of residual_pass(): every point's residual v = F(x) − (x, y) from the
/// collinearity projection (collinearity.hpp, from the pass's angles), vᵀPv = Σ weight·(wx·vx²
/// + wy·vy²) summed in order, and the first point with Qz ≥ 0.
template <typename Scalar, typename Point>
ResidualPass<Scalar> residual_pass_reference(const PointPass<Scalar, Point>& pass,
                                             std::vector<Eigen::Matrix<Scalar, 2, 1>>* out) {
  const Collinearity<Scalar> camera = pass_camera(pass);
  ResidualPass<Scalar> r;
  if (out != nullptr) out->resize(pass.n);
  for (std::size_t i = 0; i < pass.n; i += pass.step) {
    const Point& p = pass.points[i];
    const Eigen::Matrix<Scalar, 2, 1> v = camera(p.ground - pass.g0) - p.image;
    r.vtpv += p.weight * (pass.wx * v(0) * v(0) + pass.wy * v(1) * v(1));
    if (r.first_behind < 0 && !(camera.image_frame(p.ground - pass.g0)(2) < Scalar(0)))
      r.first_behind = std::ptrdiff_t(i);
    if (out != nullptr) (*out)[i] = v;
  }
  return r;
}

#if RESECTION_HAVE_LANES
/// The points of the pass two at a time (Lanes), from index 0 while a pair is left; returns
/// the index of the first point not taken. Adds their terms to *sum.
template <typename Point>
std::size_t residual_pairs(const PointPass<double, Point>& pass,
                           std::vector<Eigen::Matrix<double, 2, 1>>* out, ResidualPass<double>& r,
                           Lanes* sum) {
  const Point* points = pass.points;
  const std::size_t n = pass.n, step = pass.step;
  const Eigen::Matrix<double, 3, 3>& M = pass.M;
  const Lanes gX = splat(pass.g0(0)), gY = splat(pass.g0(1)), gZ = splat(pass.g0(2));
  const Lanes cX = splat(pass.c(0)), cY = splat(pass.c(1)), cZ = splat(pass.c(2));
  const Lanes mf = splat(-pass.f), px = splat(pass.x0), py = splat(pass.y0);
  const Lanes wx = splat(pass.wx), wy = splat(pass.wy);
  std::size_t i = 0;
  for (; i + step < n; i += 2 * step) {
    const auto& p = points[i];
    const auto& q = points[i + step];
    const Lanes dX = (Lanes{p.ground(0), q.ground(0)} - gX) - cX;
    const Lanes dY = (Lanes{p.ground(1), q.ground(1)} - gY) - cY;
    const Lanes dZ = (Lanes{p.ground(2), q.ground(2)} - gZ) - cZ;
    const Lanes Qx = M(0, 0) * dX + M(0, 1) * dY + M(0, 2) * dZ;
    const Lanes Qy = M(1, 0) * dX + M(1, 1) * dY + M(1, 2) * dZ;
    const Lanes Qz = M(2, 0) * dX + M(2, 1) * dY + M(2, 2) * dZ;
    const Lanes s = mf / Qz;
    const Lanes vx = (px + s * Qx) - Lanes{p.image(0), q.image(0)};
    const Lanes vy = (py + s * Qy) - Lanes{p.image(1), q.image(1)};
    *sum += Lanes{p.weight, q.weight} * (wx * vx * vx + wy * vy * vy);
    if (r.first_behind < 0 && !(Qz[0] < 0.0 && Qz[1] < 0.0))  // Qz ≥ 0 or NaN
      r.first_behind = std::ptrdiff_t(!(Qz[0] < 0.0) ? i : i + step);
    if (out != nullptr) {
      (*out)[i] = Eigen::Matrix<double, 2, 1>(vx[0], vy[0]);
      (*out)[i + step] = Eigen::Matrix<double, 2, 1>(vx[1], vy[1]);
    }
  }
  return i;
}
#endif

/// The residual pass: vᵀPv and the first point behind the camera; the residuals into *out
/// (resized to the number of points) when it is not null. In double two points at a time, the
/// last one of an odd count alone; with the kernel switched off, the reference.
template <typename Scalar, typename Point>
ResidualPass<Scalar> residual_pass(const PointPass<Scalar, Point>& pass,
                                   std::vector<Eigen::Matrix<Scalar, 2, 1>>* out) {
  if constexpr (kSwitchable) {
    if (!switches().residual_lanes) return residual_pass_reference(pass, out);
  }
  ResidualPass<Scalar> r;
  if (out != nullptr) out->resize(pass.n);
  std::size_t i = 0;
  Scalar pairs(0);
#if RESECTION_HAVE_LANES
  if constexpr (std::is_same<Scalar, double>::value) {
    Lanes sum = splat(0.0);
    if (pass.step < pass.n) i = residual_pairs(pass, out, r, &sum);
    pairs = sum[0] + sum[1];
  }
#endif
  Scalar rest(0);
  Eigen::Matrix<Scalar, 2, 1> v;
  for (; i < pass.n; i += pass.step) {
    bool behind = false;
    rest += residual_of(pass, pass.points[i], &v, &behind);
    if (behind && r.first_behind < 0) r.first_behind = std::ptrdiff_t(i);
    if (out != nullptr) (*out)[i] = v;
  }
  r.vtpv = pairs + rest;
  return r;
}

}  // namespace resection::detail::kernels
