#pragma once
/// \file detail/kernels/point_pass.hpp
/// The input of one pass of the plain collinearity model over its points, shared by the
/// kernels that make it (image_frame_sums.hpp, residual_pass.hpp) and their references.

#include <Eigen/Core>
#include <cstddef>

#include "../../collinearity.hpp"
#include "../../point_arrays.hpp"

namespace resection::detail::kernels {

/// What a pass reads of one point: ground coordinates [m], photo coordinates [mm], weight factor.
template <typename Scalar>
struct PassPoint {
  Eigen::Matrix<Scalar, 3, 1> ground;
  Eigen::Matrix<Scalar, 2, 1> image;
  Scalar weight;
};

/// The points i = 0, step, 2·step, … < n of the arrays (ground [m], image [mm], weight:
/// point_arrays.hpp, records or the caller's), d = (X − g0) − c [m] (X − g0 first: exact for
/// UTM-sized X near g0, c the projection centre reduced to g0), the rotation M (object → image) and
/// its angles, f and x0, y0 [mm], and the weights (wx, wy) = (1/σx², 1/σy²) [mm⁻²].
template <typename Scalar>
struct PointPass {
  StridedRows<Scalar, 3> ground;
  StridedRows<Scalar, 2> image;
  StridedRows<Scalar, 1> weight;
  std::size_t n = 0;
  std::size_t step = 1;
  Eigen::Matrix<Scalar, 3, 3> M = Eigen::Matrix<Scalar, 3, 3>::Identity();
  Eigen::Matrix<Scalar, 3, 1> angles = Eigen::Matrix<Scalar, 3, 1>::Zero();  ///< ω φ κ of M [rad]
  Scalar f = Scalar(0), x0 = Scalar(0), y0 = Scalar(0);
  Eigen::Matrix<Scalar, 3, 1> g0 = Eigen::Matrix<Scalar, 3, 1>::Zero(),
                              c = Eigen::Matrix<Scalar, 3, 1>::Zero();
  Scalar wx = Scalar(0), wy = Scalar(0);

  /// Point i.
  PassPoint<Scalar> point(std::size_t i) const { return {ground[i], image[i], weight(i)}; }
};

/// The collinearity projection of a pass (collinearity.hpp): its angles (their sines and
/// cosines anew), centre and f, x0, y0, for the references of the kernels.
template <typename Scalar>
Collinearity<Scalar> pass_camera(const PointPass<Scalar>& pass) {
  ExteriorOrientation<Scalar> eo;
  eo.position = pass.c;
  eo.omega = pass.angles(0), eo.phi = pass.angles(1), eo.kappa = pass.angles(2);
  InteriorOrientation<Scalar> io;
  io.f = pass.f, io.x0 = pass.x0, io.y0 = pass.y0;
  return Collinearity<Scalar>(eo, io);
}

}  // namespace resection::detail::kernels
