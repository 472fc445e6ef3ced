#pragma once
/// \file distortion.hpp
/// Lens distortion (Brown–Conrady in the photogrammetric form of Fraser 1997, as used by
/// Australis and PhotoModeler); opencv_camera.hpp converts OpenCV's camera model into it.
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

#include <Eigen/Core>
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

/// The ideal (pin-hole) reduced photo point p = u + Δ(u) [mm] of an observed point (x, y) [mm].
template <typename Scalar>
Eigen::Matrix<Scalar, 2, 1> undistort(const InteriorOrientation<Scalar>& io,
                                      const Eigen::Matrix<Scalar, 2, 1>& observed) {
  const Eigen::Matrix<Scalar, 2, 1> u(observed(0) - io.x0, observed(1) - io.y0);
  return u + distortion(io, u);
}

/// Solves u + Δ(u) = p for the reduced observed point u [mm] (Newton from u = p; at most
/// max_iterations steps, stopping when a step is below 1e-13·(1 + |p|) mm). False when it does
/// not converge (a distortion so strong that the mapping folds over); u is then the last
/// iterate. *D receives I + ∂Δ/∂u at u when not null.
template <typename Scalar>
bool distort(const InteriorOrientation<Scalar>& io, const Eigen::Matrix<Scalar, 2, 1>& p,
             Eigen::Matrix<Scalar, 2, 1>& u, Eigen::Matrix<Scalar, 2, 2>* D = nullptr,
             int max_iterations = 20) {
  using std::abs;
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
  if (D != nullptr) *D = A;
  // Finite (false for NaN and ±∞), written with a comparison so that autodiff types pass.
  return converged && abs(u(0)) + abs(u(1)) < Scalar(std::numeric_limits<double>::infinity());
}

}  // namespace resection
