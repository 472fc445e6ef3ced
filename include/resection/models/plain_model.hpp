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
/// collinearity Jacobian (collinearity.hpp). The normal equations are summed by a kernel
/// (detail/kernels/image_frame_sums.hpp: the same sums taken in the image frame), beside its
/// plain reference; vtpv() is the last pass over the points, written here.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "../collinearity.hpp"
#include "../detail/kernels/image_frame_sums.hpp"
#include "../detail/kernels/point_pass.hpp"
#include "../observations.hpp"
#include "../orientation.hpp"

namespace resection::detail {

/// The plain collinearity model (see the file comment); one object serves one adjustment on
/// one thread (it keeps the residuals and the point behind the camera of the last vtpv()).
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
        points_(points_of(problem)),
        centroid_(centroid),
        w_(problem.image_sigma.cwiseAbs2().cwiseInverse()),
        step_(step > 0 ? step : 1) {}

  int num_params() const { return kNumParams; }

  /// N = AᵀPA, g = AᵀPr and vᵀPv at x, added to acc (kernels::normal_equations()).
  template <class Acc>
  Eigen::Index linearize(const Vector& x, Acc& acc) const {
    const auto pass = pass_at(x);
    Matrix6<Scalar> N;
    Vector6<Scalar> g;
    Scalar e(0);
    using std::cos;
    using std::sin;
    kernels::normal_equations(pass, sin(x(kKappa)), cos(x(kKappa)), N, g, e);
    acc.add_normal(N, g, e);
    return -1;
  }

  /// vᵀPv = Σ weight·(vx²/σx² + vy²/σy²) at x. Being the adjuster's last pass over the points
  /// on convergence, it also records at x the residuals v = F(x) − Lb [mm] (into the vector
  /// given to record_residuals(), if any) and the first point with Qz ≥ 0, on or behind the
  /// camera (first_behind()).
  Scalar vtpv(const Vector& x) const {
    const auto pass = pass_at(x);
    std::vector<Vector2<Scalar>>* out = residuals_;
    if (out != nullptr) out->resize(pass.n);
    first_behind_ = -1;
    Scalar sum(0);
    for (std::size_t i = 0; i < pass.n; i += pass.step) {
      const auto p = pass.point(i);
      const Vector3<Scalar> Q = pass.M * (p.ground - pass.g0 - pass.c);
      const Scalar s = -pass.f / Q(2);
      const Vector2<Scalar> v(pass.x0 + s * Q(0) - p.image(0), pass.y0 + s * Q(1) - p.image(1));
      sum += p.weight * (pass.wx * v(0) * v(0) + pass.wy * v(1) * v(1));
      if (first_behind_ < 0 && !(Q(2) < Scalar(0))) first_behind_ = std::ptrdiff_t(i);
      if (out != nullptr) (*out)[i] = v;
    }
    return sum;
  }

  /// Where vtpv() writes the residuals (nullptr: nowhere).
  void record_residuals(std::vector<Vector2<Scalar>>* out) { residuals_ = out; }
  /// The first point with Qz ≥ 0 at the x of the last vtpv() call, or −1.
  std::ptrdiff_t first_behind() const { return first_behind_; }

  /// Index of the first point whose photo coordinates or Jacobian are not finite at x, else −1.
  std::ptrdiff_t first_non_finite(const Vector& x) const {
    const Collinearity<Scalar> cam(ExteriorOrientation<Scalar>::from_vector(x), problem_.interior);
    Matrix26<Scalar> J;
    for (std::size_t i = 0; i < points_.size(); ++i) {
      const auto F = cam.project(Vector3<Scalar>(points_.ground[i] - centroid_), J);
      if (!F.allFinite() || !J.allFinite()) return static_cast<std::ptrdiff_t>(i);
    }
    return -1;
  }

 private:
  /// The pass over the points at x.
  kernels::PointPass<Scalar> pass_at(const Vector& x) const {
    kernels::PointPass<Scalar> pass;
    pass.ground = points_.ground;
    pass.image = points_.image;
    pass.weight = points_.weight;
    pass.n = points_.size();
    pass.step = step_;
    pass.angles = x.template tail<3>();
    pass.M = rotation_matrix(x(kOmega), x(kPhi), x(kKappa));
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
  PointArrays<Scalar> points_;  // points_of(problem_)
  Vector3<Scalar> centroid_;
  Vector2<Scalar> w_;     // diagonal of P = diag(1/σx², 1/σy²)
  std::size_t step_ = 1;  // every step_-th point (a subsample when > 1)
  std::vector<Vector2<Scalar>>* residuals_ = nullptr;  // not with step_ > 1
  mutable std::ptrdiff_t first_behind_ = -1;
};

}  // namespace resection::detail
