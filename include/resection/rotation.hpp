#pragma once
/// \file rotation.hpp
/// The ω-φ-κ rotation matrix, its partial derivatives and its angles.
///
/// Convention (stated once, used everywhere): M = R(κ)·R(φ)·R(ω) rotates a vector given in the
/// object (ground, local geodetic) frame into the image frame, with the elementary rotations
///
///          | 1    0    0 |          | cφ  0  −sφ |          |  cκ  sκ  0 |
///   R(ω) = | 0   cω   sω |,  R(φ) = | 0   1   0  |,  R(κ) = | −sκ  cκ  0 |,
///          | 0  −sω   cω |          | sφ  0   cφ |          |  0   0   1 |
///
/// so that, written out (M_κφω),
///
///       |  cφcκ    cωsκ + sωsφcκ    sωsκ − cωsφcκ |
///   M = | −cφsκ    cωcκ − sωsφsκ    sωcκ + cωsφsκ |
///       |  sφ     −sωcφ             cωcφ          |
///
/// Angles are in radians. All functions are templated on the scalar so that float, double and
/// automatic-differentiation scalars pass through (hence `using std::sin`).

#include <Eigen/Core>
#include <cmath>

namespace resection {

template <typename Scalar>
using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
template <typename Scalar>
using Vector3 = Eigen::Matrix<Scalar, 3, 1>;

namespace detail {
/// M from the sines and cosines of ω, φ, κ (shared by rotation_matrix and the derivatives).
template <typename Scalar>
Matrix3<Scalar> rotation_from_sincos(const Scalar& so, const Scalar& co, const Scalar& sp,
                                     const Scalar& cp, const Scalar& sk, const Scalar& ck) {
  Matrix3<Scalar> M;
  M(0, 0) = cp * ck;
  M(0, 1) = co * sk + so * sp * ck;
  M(0, 2) = so * sk - co * sp * ck;
  M(1, 0) = -cp * sk;
  M(1, 1) = co * ck - so * sp * sk;
  M(1, 2) = so * ck + co * sp * sk;
  M(2, 0) = sp;
  M(2, 1) = -so * cp;
  M(2, 2) = co * cp;
  return M;
}
}  // namespace detail

/// M(ω, φ, κ) = R(κ)·R(φ)·R(ω), object frame → image frame; ω, φ, κ in radians.
template <typename Scalar>
Matrix3<Scalar> rotation_matrix(const Scalar& omega, const Scalar& phi, const Scalar& kappa) {
  using std::cos;
  using std::sin;
  return detail::rotation_from_sincos<Scalar>(sin(omega), cos(omega), sin(phi), cos(phi),
                                              sin(kappa), cos(kappa));
}

/// The partial derivatives ∂M/∂ω, ∂M/∂φ, ∂M/∂κ of M = R(κ)R(φ)R(ω) (radians⁻¹), together with M.
template <typename Scalar>
struct RotationWithDerivatives {
  Matrix3<Scalar> M;          ///< R(κ)R(φ)R(ω), object → image
  Matrix3<Scalar> dM_domega;  ///< ∂M/∂ω: columns (0, −m_{·3}, m_{·2})
  Matrix3<Scalar> dM_dphi;    ///< ∂M/∂φ = R(κ)·(dR(φ)/dφ)·R(ω)
  Matrix3<Scalar> dM_dkappa;  ///< ∂M/∂κ: rows (m_{2·}, −m_{1·}, 0)
};

/// M and its three partial derivatives, sharing the six sines and cosines.
///
/// ∂M/∂ω = M·G with G = [[0,0,0],[0,0,1],[0,−1,0]] = R(ω)ᵀ·R'(ω), i.e. its columns are
/// (0, −m_{·3}, m_{·2}); ∂M/∂κ has rows (m_{2·}, −m_{1·}, 0); ∂M/∂φ is written out as the
/// derivative of the φ terms: rows cκ·r, −sκ·r and (cφ, sωsφ, −cωsφ) with r = (−sφ, sωcφ, −cωcφ).
template <typename Scalar>
RotationWithDerivatives<Scalar> rotation_with_derivatives(const Scalar& omega, const Scalar& phi,
                                                          const Scalar& kappa) {
  using std::cos;
  using std::sin;
  const Scalar so = sin(omega), co = cos(omega);
  const Scalar sp = sin(phi), cp = cos(phi);
  const Scalar sk = sin(kappa), ck = cos(kappa);
  RotationWithDerivatives<Scalar> r;
  r.M = detail::rotation_from_sincos(so, co, sp, cp, sk, ck);
  const Matrix3<Scalar>& M = r.M;
  const Scalar zero(0);
  r.dM_domega << zero, -M(0, 2), M(0, 1),  //
      zero, -M(1, 2), M(1, 1),             //
      zero, -M(2, 2), M(2, 1);
  const Scalar r0 = -sp, r1 = so * cp, r2 = -co * cp;
  r.dM_dphi << ck * r0, ck * r1, ck * r2,  //
      -sk * r0, -sk * r1, -sk * r2,        //
      cp, so * sp, -co * sp;
  r.dM_dkappa << M(1, 0), M(1, 1), M(1, 2),  //
      -M(0, 0), -M(0, 1), -M(0, 2),          //
      zero, zero, zero;
  return r;
}

/// ω, φ, κ [rad] of a rotation M = R(κ)R(φ)R(ω): φ = asin m31 ∈ [−π/2, π/2],
/// ω = atan2(−m32, m33), κ = atan2(−m21, m11). At φ = ±90° only ω ± κ is determined.
template <typename Scalar>
void angles_from_rotation(const Matrix3<Scalar>& M, Scalar& omega, Scalar& phi, Scalar& kappa) {
  using std::asin;
  using std::atan2;
  const Scalar s = M(2, 0) > Scalar(1) ? Scalar(1) : (M(2, 0) < Scalar(-1) ? Scalar(-1) : M(2, 0));
  phi = asin(s);
  omega = atan2(-M(2, 1), M(2, 2));
  kappa = atan2(-M(1, 0), M(0, 0));
}

}  // namespace resection
