#pragma once
/// \file distortion.hpp
/// Lens distortion (Brown–Conrady in the photogrammetric form of Fraser 1997, as used by
/// Australis and PhotoModeler), and the place of a camera model of computer vision
/// (camera_models.hpp: a forward distortion) in the same photo frame.
///
/// With u = (x̄, ȳ) = (x − x0, y − y0) the observed photo coordinates reduced to the principal
/// point [mm] and r² = x̄² + ȳ² (see InteriorOrientation for the formula of Δ and its signs),
///
///   u + Δ(u) = p,   p = −f·(Qx, Qy)/Qz   (the ideal, pin-hole photo point)
///
/// Δ is a correction of the observations: given the observed u it is explicit (undistort()),
/// given the orientation the observed point solves the equation above (distort(), Newton). The
/// adjustment uses the second form, F(X) = (x0, y0) + u(p(X)), so that residuals stay
/// v = F(Xa) − Lb in the observed coordinates; by the implicit-function theorem
///
///   ∂u/∂p = (I + ∂Δ/∂u)⁻¹,   ∂u/∂k = −(I + ∂Δ/∂u)⁻¹·∂Δ/∂k   (k = K1 K2 K3 P1 P2 B1 B2).
///
/// A camera model of computer vision (InteriorOrientation::forward_distortion) maps the other
/// way, and explicitly: with the photo frame's y up and the camera frame's y down,
///   (a, b) = (p_x, −p_y)/f,  (a', b') = its distortion (forward_distortion.hpp),
///   u = (f·a', −aspect·f·b'),
/// so that with f = fx·(pixel size) the observed pixel is (fx·a' + cx, fy·b' + cy); undistort()
/// then inverts it by Newton.

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <limits>

#include "orientation.hpp"
#include "rotation.hpp"

namespace resection {

/// The distortion correction Δ(u) [mm] at the reduced observed point u = (x̄, ȳ) [mm].
template <typename Scalar>
Eigen::Matrix<Scalar, 2, 1> distortion(const InteriorOrientation<Scalar>& io,
                                       const Eigen::Matrix<Scalar, 2, 1>& u) {
  const Scalar x = u(0), y = u(1);
  const Scalar r2 = x * x + y * y;
  const Scalar radial = r2 * (io.K1 + r2 * (io.K2 + r2 * io.K3));
  return Eigen::Matrix<Scalar, 2, 1>(
      x * radial + io.P1 * (r2 + Scalar(2) * x * x) + Scalar(2) * io.P2 * x * y + io.B1 * x +
          io.B2 * y,
      y * radial + io.P2 * (r2 + Scalar(2) * y * y) + Scalar(2) * io.P1 * x * y);
}

/// ∂Δ/∂u (2×2, unitless) at the reduced observed point u [mm].
template <typename Scalar>
Eigen::Matrix<Scalar, 2, 2> distortion_du(const InteriorOrientation<Scalar>& io,
                                          const Eigen::Matrix<Scalar, 2, 1>& u) {
  const Scalar x = u(0), y = u(1);
  const Scalar r2 = x * x + y * y;
  const Scalar R = r2 * (io.K1 + r2 * (io.K2 + r2 * io.K3));
  const Scalar dR = io.K1 + r2 * (Scalar(2) * io.K2 + Scalar(3) * r2 * io.K3);  // dR/d(r²)
  Eigen::Matrix<Scalar, 2, 2> J;
  J(0, 0) = R + Scalar(2) * x * x * dR + Scalar(6) * io.P1 * x + Scalar(2) * io.P2 * y + io.B1;
  J(0, 1) = Scalar(2) * x * y * dR + Scalar(2) * io.P1 * y + Scalar(2) * io.P2 * x + io.B2;
  J(1, 0) = Scalar(2) * x * y * dR + Scalar(2) * io.P2 * x + Scalar(2) * io.P1 * y;
  J(1, 1) = R + Scalar(2) * y * y * dR + Scalar(6) * io.P2 * y + Scalar(2) * io.P1 * x;
  return J;
}

/// ∂Δ/∂(K1 K2 K3 P1 P2 B1 B2) (2×7) at the reduced observed point u [mm]; Δ is linear in them.
template <typename Scalar>
Eigen::Matrix<Scalar, 2, 7> distortion_dk(const Eigen::Matrix<Scalar, 2, 1>& u) {
  const Scalar x = u(0), y = u(1);
  const Scalar r2 = x * x + y * y;
  const Scalar r4 = r2 * r2;
  Eigen::Matrix<Scalar, 2, 7> J;
  J << x * r2, x * r4, x * r4 * r2, r2 + Scalar(2) * x * x, Scalar(2) * x * y, x, y,  //
      y * r2, y * r4, y * r4 * r2, Scalar(2) * x * y, r2 + Scalar(2) * y * y, Scalar(0), Scalar(0);
  return J;
}

/// The observed reduced point u [mm] of the ideal one p [mm] under a forward distortion (the
/// file comment), ∂u/∂p in *du_dp and ∂u/∂(fy/fx, k1 … s4, ω) in *du_dc when not null:
///   ∂u/∂(fy/fx) = (0, −f·b'),  ∂u/∂c = diag(f, −aspect·f)·∂(a', b')/∂c.
/// False when it is not finite.
template <typename Scalar>
bool distort_forward(const InteriorOrientation<Scalar>& io, const Eigen::Matrix<Scalar, 2, 1>& p,
                     Eigen::Matrix<Scalar, 2, 1>& u, Eigen::Matrix<Scalar, 2, 2>* du_dp = nullptr,
                     Eigen::Matrix<Scalar, 2, kNumForwardIop>* du_dc = nullptr) {
  const auto& fd = io.forward_distortion;
  Eigen::Matrix<Scalar, 2, 2> J;
  typename ForwardDistortion<Scalar>::CoefficientJacobian Jc;
  const Eigen::Matrix<Scalar, 2, 1> d =
      fd.apply(Eigen::Matrix<Scalar, 2, 1>(p(0) / io.f, -p(1) / io.f), du_dp ? &J : nullptr,
               du_dc ? &Jc : nullptr);
  u << io.f * d(0), -fd.aspect * io.f * d(1);
  if (du_dp != nullptr)  // diag(f, −aspect·f)·J·diag(1/f, −1/f)
    *du_dp << J(0, 0), -J(0, 1), -fd.aspect * J(1, 0), fd.aspect * J(1, 1);
  if (du_dc != nullptr) {
    du_dc->col(0) << Scalar(0), -io.f * d(1);
    du_dc->template rightCols<kNumForwardIop - 1>() << io.f * Jc.row(0),
        -fd.aspect * io.f * Jc.row(1);
  }
  using std::abs;
  return abs(u(0)) + abs(u(1)) < Scalar(std::numeric_limits<double>::infinity());
}

/// The ideal (pin-hole) reduced photo point p [mm] of an observed point (x, y) [mm]: p = u + Δ(u)
/// with u = (x − x0, y − y0), or under a forward distortion its inverse by Newton (NaN where
/// that does not converge).
template <typename Scalar>
Eigen::Matrix<Scalar, 2, 1> undistort(const InteriorOrientation<Scalar>& io,
                                      const Eigen::Matrix<Scalar, 2, 1>& observed) {
  const Eigen::Matrix<Scalar, 2, 1> u(observed(0) - io.x0, observed(1) - io.y0);
  const auto& fd = io.forward_distortion;
  if (!fd.enabled) return u + distortion(io, u);
  Eigen::Matrix<Scalar, 2, 1> ab;
  if (!fd.remove(Eigen::Matrix<Scalar, 2, 1>(u(0) / io.f, -u(1) / (fd.aspect * io.f)), ab))
    return Eigen::Matrix<Scalar, 2, 1>::Constant(std::numeric_limits<Scalar>::quiet_NaN());
  return Eigen::Matrix<Scalar, 2, 1>(io.f * ab(0), -io.f * ab(1));
}

/// The reduced observed point u [mm] of the ideal one p [mm]: solves u + Δ(u) = p (Newton from
/// u = p; at most max_iterations steps, stopping when a step is below 1e-13·(1 + |p|) mm), or
/// applies the forward distortion (distort_forward()). False when it does not converge (a
/// distortion so strong that the mapping folds over; u is then the last iterate) or u is not
/// finite. *du_dp receives ∂u/∂p at u when not null ((I + ∂Δ/∂u)⁻¹).
template <typename Scalar>
bool distort(const InteriorOrientation<Scalar>& io, const Eigen::Matrix<Scalar, 2, 1>& p,
             Eigen::Matrix<Scalar, 2, 1>& u, Eigen::Matrix<Scalar, 2, 2>* du_dp = nullptr,
             int max_iterations = 20) {
  using std::abs;
  if (io.forward_distortion.enabled) return distort_forward(io, p, u, du_dp);
  u = p;
  const Scalar tol = Scalar(1e-13) * (Scalar(1) + abs(p(0)) + abs(p(1)));
  bool converged = false;
  Eigen::Matrix<Scalar, 2, 2> A = Eigen::Matrix<Scalar, 2, 2>::Identity() + distortion_du(io, u);
  for (int k = 0; k < max_iterations; ++k) {
    const Eigen::Matrix<Scalar, 2, 1> e = u + distortion(io, u) - p;
    const Scalar det = A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0);
    const Eigen::Matrix<Scalar, 2, 1> step((A(1, 1) * e(0) - A(0, 1) * e(1)) / det,
                                           (A(0, 0) * e(1) - A(1, 0) * e(0)) / det);
    u -= step;
    A = Eigen::Matrix<Scalar, 2, 2>::Identity() + distortion_du(io, u);
    if (abs(step(0)) + abs(step(1)) <= tol) {
      converged = true;
      break;
    }
  }
  if (du_dp != nullptr) *du_dp = A.inverse();
  // Finite (false for NaN and ±∞), written with a comparison so that autodiff types pass.
  return converged && abs(u(0)) + abs(u(1)) < Scalar(std::numeric_limits<double>::infinity());
}

}  // namespace resection
