#pragma once
/// \file opencv_camera.hpp
/// OpenCV's pin-hole camera with its distortion coefficients k1 k2 p1 p2 k3 (pixels, normalised
/// coordinates, a model from ideal to distorted points), and its conversion into this library's
/// photogrammetric interior orientation (distortion.hpp: millimetres, a correction of the
/// observed point), fitted over the image since the two models map in opposite directions.

#include <Eigen/Core>

#include "config.hpp"
#include "orientation.hpp"

namespace resection {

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
RESECTION_INLINE CameraConversion from_opencv(const OpenCvCamera& cv, int width, int height,
                                              double pixel_size, int grid = 41);

}  // namespace resection

#ifndef RESECTION_PRECOMPILED
#include "impl/opencv_camera_inl.hpp"
#endif
