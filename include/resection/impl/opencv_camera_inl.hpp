#pragma once
/// \file impl/opencv_camera_inl.hpp
/// The definition of from_opencv() (opencv_camera.hpp): OpenCV's model fitted by the library's
/// Brown–Conrady correction over a grid of the image.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "../distortion.hpp"
#include "../opencv_camera.hpp"

namespace resection {

RESECTION_INLINE CameraConversion from_opencv(const OpenCvCamera& cv, int width, int height,
                                              double pixel_size, int grid) {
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
