#pragma once
/// \file models/plain_model.hpp
/// The collinearity model without distortion, for gauss_newton(): the parametric method's
/// La = F(Xa) for one image with the six exterior-orientation parameters as the unknowns, fixed
/// ground points and one σx, σy for every photo coordinate (ModelKind::plain).
///
/// Parameters x = (X0 − gX, Y0 − gY, Z0 − gZ [m], ω, φ, κ [rad]), with g the centroid of the
/// ground points (UTM-sized coordinates lose no digits). Per point i, with
/// Q = M(ω, φ, κ)·((X_i − g) − x_{0:3}) in the image frame [m],
///
///   r_i = F_i(x) − Lb_i = (x0 − f·Qx/Qz − x_i, y0 − f·Qy/Qz − y_i) [mm],
///   P_i = weight_i·diag(1/σx², 1/σy²) [mm⁻²],
///
/// and linearize() adds N = Σ J_iᵀP_iJ_i, g = Σ J_iᵀP_ir_i and vᵀPv = Σ r_iᵀP_ir_i, J_i the
/// collinearity Jacobian (collinearity.hpp). The passes over the points are kernels
/// (detail/kernels/: the normal equations in the image frame, the residual pass two points at a
/// time, the sines and cosines by angle addition), each beside its plain reference.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "../collinearity.hpp"
#include "../detail/kernels/image_frame_sums.hpp"
#include "../detail/kernels/point_pass.hpp"
#include "../detail/kernels/residual_pass.hpp"
#include "../detail/kernels/sincos.hpp"
#include "../observations.hpp"
#include "../orientation.hpp"

namespace resection::detail {

/// The plain collinearity model (see the file comment); one object serves one adjustment on
/// one thread (it keeps the last sines and cosines, residuals and point behind the camera).
template <typename ScalarT>
class PlainModel {
 public:
  using Scalar = ScalarT;
  static constexpr int kNumParams = kNumEop;
  using Vector = Vector6<Scalar>;

  /// `centroid`: g [m]; step > 1: the model of the subsample of every step-th point (0, step,
  /// 2·step, …).
  PlainModel(const Problem<Scalar>& problem, const Vector3<Scalar>& centroid, std::size_t step = 1)
      : problem_(problem),
        centroid_(centroid),
        w_(problem.image_sigma.cwiseAbs2().cwiseInverse()),
        step_(step > 0 ? step : 1) {}

  int num_params() const { return kNumParams; }

  /// N = AᵀPA, g = AᵀPr and vᵀPv at x, added to acc (kernels::normal_equations()).
  template <class Acc>
  Eigen::Index linearize(const Vector& x, Acc& acc) const {
    const auto& t = sin_cos_(x);
    const auto pass = pass_at(x, t);
    Matrix6<Scalar> N;
    Vector6<Scalar> g;
    Scalar e(0);
    kernels::normal_equations(pass, t.s[2], t.c[2], N, g, e);
    acc.add_normal(N, g, e);
    return -1;
  }

  /// vᵀPv at x. Being the adjuster's last pass over the points on convergence, it also records
  /// at x the residuals v = F(x) − Lb [mm] (into the vector given to record_residuals(), if
  /// any) and the first point with Qz ≥ 0, on or behind the camera (first_behind()).
  Scalar vtpv(const Vector& x) const {
    const auto pass = pass_at(x, sin_cos_(x));
    const auto r = kernels::residual_pass(pass, residuals_);
    first_behind_ = r.first_behind;
    return r.vtpv;
  }

  /// Where vtpv() writes the residuals (nullptr: nowhere).
  void record_residuals(std::vector<Vector2<Scalar>>* out) { residuals_ = out; }
  /// The first point with Qz ≥ 0 at the x of the last vtpv() call, or −1.
  std::ptrdiff_t first_behind() const { return first_behind_; }

  /// Index of the first point whose photo coordinates or Jacobian are not finite at x, else −1.
  std::ptrdiff_t first_non_finite(const Vector& x) const {
    const Collinearity<Scalar> cam(ExteriorOrientation<Scalar>::from_vector(x), problem_.interior);
    Matrix26<Scalar> J;
    for (std::size_t i = 0; i < problem_.points.size(); ++i) {
      const auto F = cam.project(problem_.points[i].ground - centroid_, J);
      if (!F.allFinite() || !J.allFinite()) return static_cast<std::ptrdiff_t>(i);
    }
    return -1;
  }

 private:
  /// The pass over the points at x, with the sines and cosines t of its angles.
  kernels::PointPass<Scalar, ControlPoint<Scalar>> pass_at(const Vector& x,
                                                           const kernels::SinCos<Scalar>& t) const {
    kernels::PointPass<Scalar, ControlPoint<Scalar>> pass;
    pass.points = problem_.points.data();
    pass.n = problem_.points.size();
    pass.step = step_;
    pass.M = detail::rotation_from_sincos(t.s[0], t.c[0], t.s[1], t.c[1], t.s[2], t.c[2]);
    pass.angles = x.template tail<3>();
    pass.f = problem_.interior.f;
    pass.x0 = problem_.interior.x0;
    pass.y0 = problem_.interior.y0;
    pass.g0 = centroid_;  // d = (X − g) − (X0 − g)
    pass.c = x.template head<3>();
    pass.wx = w_(0);
    pass.wy = w_(1);
    return pass;
  }

  const Problem<Scalar>& problem_;
  Vector3<Scalar> centroid_;
  Vector2<Scalar> w_;     // diagonal of P = diag(1/σx², 1/σy²)
  std::size_t step_ = 1;  // every step_-th point (a subsample when > 1)
  std::vector<Vector2<Scalar>>* residuals_ = nullptr;  // not with step_ > 1
  mutable std::ptrdiff_t first_behind_ = -1;
  mutable kernels::AngleSinCos<Scalar> sin_cos_;  // of the last linearize() or vtpv()
};

}  // namespace resection::detail
