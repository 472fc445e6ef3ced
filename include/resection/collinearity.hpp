#pragma once
/// \file collinearity.hpp
/// The collinearity equations and their analytic 2×6 Jacobian.
///
/// With d = (X − X0, Y − Y0, Z − Z0) the ground point relative to the projection centre (ground
/// frame, m) and Q = M·d (image frame, m), the functional model La = F(Xa) is
///
///   x − x0 = −f·Qx/Qz,    y − y0 = −f·Qy/Qz            (x, y, x0, y0, f in mm)
///
/// A point in front of the camera has Qz < 0. The Jacobian follows the quotient rule,
///
///   ∂x/∂p = −f·(Qz·∂Qx/∂p − Qx·∂Qz/∂p)/Qz²,   ∂y/∂p = −f·(Qz·∂Qy/∂p − Qy·∂Qz/∂p)/Qz²,
///
/// with ∂Q/∂(X0, Y0, Z0) = −M, ∂Q/∂ω = ∂M/∂ω·d = (−m13·dY + m12·dZ, −m23·dY + m22·dZ,
/// −m33·dY + m32·dZ), ∂Q/∂φ = ∂M/∂φ·d (the φ terms written out) and ∂Q/∂κ = (Qy, −Qx, 0).
/// Units of the Jacobian: mm/m for the position columns, mm/rad for the angle columns.
///
/// With lens distortion (InteriorOrientation, distortion.hpp) the photo point is x0 + u with
/// u + Δ(u) = −f·(Qx, Qy)/Qz, and the Jacobian is (I + ∂Δ/∂u)⁻¹ times the one above; with the
/// forward distortion of a camera model of computer vision, u is that distortion of the ideal
/// point and the Jacobian is its ∂u/∂p times the one above.

#include <Eigen/Core>
#include <Eigen/LU>

#include "detail/small_products.hpp"
#include "distortion.hpp"
#include "orientation.hpp"
#include "rotation.hpp"

namespace resection {

template <typename Scalar>
using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
template <typename Scalar>
using Matrix2 = Eigen::Matrix<Scalar, 2, 2>;
template <typename Scalar>
using Matrix26 = Eigen::Matrix<Scalar, 2, 6>;

/// The collinearity projection for one exterior and interior orientation.
///
/// Construction computes M and ∂M/∂φ once (the trigonometry); each call then costs a few dozen
/// flops per point, so an adjuster builds one per iteration and applies it to every point.
template <typename Scalar>
class Collinearity {
 public:
  Collinearity(const ExteriorOrientation<Scalar>& eo, const InteriorOrientation<Scalar>& io)
      : Collinearity(rotation_with_derivatives(eo.omega, eo.phi, eo.kappa), eo.position, io) {}

  /// Q = M·(X − X0): the ground point in the image frame [m]; Q(2) < 0 in front of the camera.
  Vector3<Scalar> image_frame(const Vector3<Scalar>& ground) const {
    return M_ * (ground - centre_);
  }

  /// Photo coordinates (x, y) [mm] of a ground point (X, Y, Z) [m].
  Vector2<Scalar> operator()(const Vector3<Scalar>& ground) const {
    const Vector3<Scalar> Q = image_frame(ground);
    const Scalar s = -io_.f / Q(2);
    if (!distorted_) return Vector2<Scalar>(io_.x0 + s * Q(0), io_.y0 + s * Q(1));
    Vector2<Scalar> u;
    distort(io_, Vector2<Scalar>(s * Q(0), s * Q(1)), u);
    return Vector2<Scalar>(io_.x0 + u(0), io_.y0 + u(1));
  }

  /// Photo coordinates (x, y) [mm] and, in J_xy_eop, ∂(x, y)/∂(X0, Y0, Z0, ω, φ, κ)
  /// [mm/m, mm/rad]. Also returns Qz [m] in *depth when depth is not null.
  Vector2<Scalar> project(const Vector3<Scalar>& ground, Matrix26<Scalar>& J_xy_eop,
                          Scalar* depth = nullptr) const {
    const Matrix3<Scalar>& M = M_;
    const Vector3<Scalar> d = ground - centre_;
    const Vector3<Scalar> Q = M * d;
    if (depth != nullptr) *depth = Q(2);
    const Scalar iqz = Scalar(1) / Q(2);
    const Scalar s = -io_.f * iqz;  // −f/Qz
    const Scalar u = Q(0) * iqz;    // Qx/Qz
    const Scalar w = Q(1) * iqz;    // Qy/Qz
    // ∂x/∂p = s·(∂Qx/∂p − u·∂Qz/∂p), ∂y/∂p = s·(∂Qy/∂p − w·∂Qz/∂p).
    // Position: ∂Q/∂X0 = −M·e_j.
    for (int j = 0; j < 3; ++j) {
      J_xy_eop(0, j) = s * (u * M(2, j) - M(0, j));
      J_xy_eop(1, j) = s * (w * M(2, j) - M(1, j));
    }
    // ω: ∂Q/∂ω = (−m13·dY + m12·dZ, −m23·dY + m22·dZ, −m33·dY + m32·dZ).
    const Scalar dQx_dw = -M(0, 2) * d(1) + M(0, 1) * d(2);
    const Scalar dQy_dw = -M(1, 2) * d(1) + M(1, 1) * d(2);
    const Scalar dQz_dw = -M(2, 2) * d(1) + M(2, 1) * d(2);
    J_xy_eop(0, 3) = s * (dQx_dw - u * dQz_dw);
    J_xy_eop(1, 3) = s * (dQy_dw - w * dQz_dw);
    // φ: ∂Q/∂φ = ∂M/∂φ·d.
    const Vector3<Scalar> dQ_dp = dM_dphi_ * d;
    J_xy_eop(0, 4) = s * (dQ_dp(0) - u * dQ_dp(2));
    J_xy_eop(1, 4) = s * (dQ_dp(1) - w * dQ_dp(2));
    // κ: ∂Q/∂κ = (Qy, −Qx, 0).
    J_xy_eop(0, 5) = s * Q(1);
    J_xy_eop(1, 5) = -s * Q(0);
    if (!distorted_) return Vector2<Scalar>(io_.x0 + s * Q(0), io_.y0 + s * Q(1));
    Vector2<Scalar> uv;
    Matrix2<Scalar> du_dp;
    distort(io_, Vector2<Scalar>(s * Q(0), s * Q(1)), uv, &du_dp);
    const Matrix26<Scalar> J_pinhole = J_xy_eop;
    detail::multiply(du_dp, J_pinhole, J_xy_eop);
    return Vector2<Scalar>(io_.x0 + uv(0), io_.y0 + uv(1));
  }

  /// M = R(κ)R(φ)R(ω) of this orientation (object → image).
  const Matrix3<Scalar>& rotation() const { return M_; }

 private:
  Collinearity(const RotationWithDerivatives<Scalar>& r, const Vector3<Scalar>& centre,
               const InteriorOrientation<Scalar>& io)
      : M_(r.M), dM_dphi_(r.dM_dphi), centre_(centre), io_(io), distorted_(io.distorted()) {}

  Matrix3<Scalar> M_;        // object → image
  Matrix3<Scalar> dM_dphi_;  // ∂M/∂φ (∂M/∂ω and ∂M/∂κ are written with M's entries)
  Vector3<Scalar> centre_;   // X0 Y0 Z0 [m]
  InteriorOrientation<Scalar> io_;
  bool distorted_;  // any distortion coefficient ≠ 0
};

/// Photo coordinates (x, y) [mm] of a ground point [m]: one-off form of Collinearity.
template <typename Scalar>
Vector2<Scalar> project(const ExteriorOrientation<Scalar>& eo,
                        const InteriorOrientation<Scalar>& io, const Vector3<Scalar>& ground) {
  return Collinearity<Scalar>(eo, io)(ground);
}

/// ∂(x, y)/∂(X0, Y0, Z0, ω, φ, κ) [mm/m, mm/rad] at a ground point [m]: one-off form.
template <typename Scalar>
Matrix26<Scalar> collinearity_jacobian(const ExteriorOrientation<Scalar>& eo,
                                       const InteriorOrientation<Scalar>& io,
                                       const Vector3<Scalar>& ground) {
  Matrix26<Scalar> J;
  Collinearity<Scalar>(eo, io).project(ground, J);
  return J;
}

}  // namespace resection
