#pragma once
/// \file distortion.hpp
/// Lens distortion (Brown–Conrady in the photogrammetric form of Fraser 1997, as used by
/// Australis and PhotoModeler) and the conversion from OpenCV's camera model.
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
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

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

/// OpenCV's pin-hole camera with distortion (cv::calibrateCamera, 5 coefficients), in pixels.
/// Camera frame x right, y down, z forward; normalised (a, b) = (Xc/Zc, Yc/Zc), ρ² = a² + b²,
///   a' = a(1 + k1ρ² + k2ρ⁴ + k3ρ⁶) + 2p1·ab + p2(ρ² + 2a²)
///   b' = b(1 + k1ρ² + k2ρ⁴ + k3ρ⁶) + p1(ρ² + 2b²) + 2p2·ab
///   u = fx·a' + cx,  v = fy·b' + cy  [px, integer values at pixel centres]
struct OpenCvCamera {
  double fx = 0, fy = 0;                          ///< focal lengths [px]
  double cx = 0, cy = 0;                          ///< principal point [px]
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;  ///< distortion, in OpenCV's order

  /// The distorted pixel (u, v) of the normalised ideal point (a, b).
  Eigen::Vector2d pixel(double a, double b) const {
    const double r2 = a * a + b * b;
    const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double ad = a * radial + 2 * p1 * a * b + p2 * (r2 + 2 * a * a);
    const double bd = b * radial + p1 * (r2 + 2 * b * b) + 2 * p2 * a * b;
    return {fx * ad + cx, fy * bd + cy};
  }
};

/// The result of converting a camera model: the interior orientation and how well it fits.
struct CameraConversion {
  InteriorOrientation<double> interior;  ///< f x0 y0 [mm] and the distortion of this library
  double rms_px = 0;                     ///< RMS of the fit over the sample grid [px]
  double max_px = 0;                     ///< largest misfit over the sample grid [px]
};

/// OpenCV's k1 k2 p1 p2 k3 (pixels, normalised coordinates, a model from ideal to distorted
/// points) into this library's Brown–Conrady correction (mm, from observed to ideal points), for
/// an image of width × height pixels of pixel_size mm (see PixelGrid in observations.hpp for the
/// photo frame). The two models map in opposite directions, so no closed form is exact: f = fy ·
/// pixel_size, the principal point follows from (cx, cy) + ½ px (OpenCV's pixel centres) and the
/// seven coefficients are the linear least-squares fit, over a grid of grid × grid points
/// covering the image, of Δ(u) = p − u (linear in them). The fit's misfit is returned: check it.
template <typename Lazy = void>  // a template only so that it is compiled where it is called
CameraConversion from_opencv(const OpenCvCamera& cv, int width, int height, double pixel_size,
                             int grid = 41) {
  CameraConversion out;
  auto& io = out.interior;
  io.f = cv.fy * pixel_size;
  io.x0 = (cv.cx + 0.5 - 0.5 * width) * pixel_size;
  io.y0 = (0.5 * height - cv.cy - 0.5) * pixel_size;
  // Normal equations of the 7 coefficients, from ideal points whose distorted image lies on a
  // grid (the ideal point of a grid pixel found by inverting OpenCV's model with Newton).
  Eigen::Matrix<double, 7, 7> N = Eigen::Matrix<double, 7, 7>::Zero();
  Eigen::Matrix<double, 7, 1> b = Eigen::Matrix<double, 7, 1>::Zero();
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> samples;  // (u observed, p ideal)
  for (int i = 0; i < grid; ++i)
    for (int j = 0; j < grid; ++j) {
      const Eigen::Vector2d target(width * (0.5 + i) / grid - 0.5, height * (0.5 + j) / grid - 0.5);
      Eigen::Vector2d ab((target(0) - cv.cx) / cv.fx, (target(1) - cv.cy) / cv.fy);
      for (int k = 0; k < 30; ++k) {  // Newton with a numerical 2×2 Jacobian
        const Eigen::Vector2d e = cv.pixel(ab(0), ab(1)) - target;
        const double h = 1e-7;
        Eigen::Matrix2d J;
        J.col(0) = (cv.pixel(ab(0) + h, ab(1)) - cv.pixel(ab(0) - h, ab(1))) / (2 * h);
        J.col(1) = (cv.pixel(ab(0), ab(1) + h) - cv.pixel(ab(0), ab(1) - h)) / (2 * h);
        const Eigen::Vector2d step = J.inverse() * e;
        ab -= step;
        if (step.norm() < 1e-15) break;
      }
      // Photo frame: x right, y up; the ideal point p = (f·a, −f·b) with f = fy·ps (fx ≠ fy
      // becomes the affinity B1).
      const Eigen::Vector2d u((target(0) + 0.5 - 0.5 * width) * pixel_size - io.x0,
                              (0.5 * height - target(1) - 0.5) * pixel_size - io.y0);
      const Eigen::Vector2d p(io.f * ab(0), -io.f * ab(1));
      const Eigen::Matrix<double, 2, 7> A = distortion_dk(u);
      N += A.transpose() * A;
      b += A.transpose() * (p - u);
      samples.emplace_back(u, p);
    }
  // Scale the columns (they span r to r⁷) before solving.
  const Eigen::Matrix<double, 7, 1> d = N.diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::Matrix<double, 7, 1> k =
      d.asDiagonal() * (d.asDiagonal() * N * d.asDiagonal()).ldlt().solve(d.asDiagonal() * b);
  io.K1 = k(0), io.K2 = k(1), io.K3 = k(2), io.P1 = k(3), io.P2 = k(4), io.B1 = k(5), io.B2 = k(6);
  double sum = 0;
  for (const auto& [u, p] : samples) {
    const double e = (u + distortion(io, u) - p).norm() / pixel_size;
    sum += e * e;
    out.max_px = std::max(out.max_px, e);
  }
  out.rms_px = std::sqrt(sum / double(samples.size()));
  return out;
}

}  // namespace resection
