#pragma once
/// \file conventions.hpp
/// The exterior orientation in other conventions: the unit quaternion of M, and OpenCV's
/// rvec/tvec; each with its covariance carried over from that of X0 Y0 Z0 ω φ κ by the Jacobian
/// of the conversion, Σ_y = J·Σ·Jᵀ.
///
/// Conventions (the seed's, rotation.hpp): M = R(κ)R(φ)R(ω) rotates object (ground) vectors into
/// the image frame, whose z axis points from the image towards the projection centre (a point in
/// front has Qz < 0), with the projection centre C = (X0, Y0, Z0) [m].
///  - quaternion q = (w, x, y, z) of M itself (object → image), unit, with w ≥ 0 (Hamilton
///    convention, as Eigen::Quaternion: M = q.toRotationMatrix()).
///  - OpenCV: its camera frame has x right, y down, z forward (into the scene), which is the
///    image frame turned by 180° about x: R_cv = diag(1, −1, −1)·M (world → camera),
///    tvec = −R_cv·C [m], rvec = θ·a the axis-angle (Rodrigues) vector of R_cv [rad], |rvec| ≤ π.
///    Then X_cam = R_cv·X + tvec, as cv::solvePnP and cv::projectPoints use them (with
///    fx = fy = f / pixel size and cx, cy the principal point in pixels; image y grows downwards).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "orientation.hpp"
#include "p3p.hpp"
#include "rotation.hpp"

namespace resection {

/// The unit quaternion (w, x, y, z) of M(ω, φ, κ) (object → image), w ≥ 0.
template <typename Scalar>
Eigen::Quaternion<Scalar> quaternion_of(const ExteriorOrientation<Scalar>& eo) {
  Eigen::Quaternion<Scalar> q(rotation_matrix(eo.omega, eo.phi, eo.kappa));
  q.normalize();
  if (q.w() < Scalar(0)) q.coeffs() = -q.coeffs();
  return q;
}

/// OpenCV's pose of the camera: rvec [rad], tvec [m] (see the file comment).
template <typename Scalar>
struct OpenCvPose {
  Vector3<Scalar> rvec = Vector3<Scalar>::Zero();  ///< axis-angle of R_cv = diag(1,−1,−1)·M
  Vector3<Scalar> tvec = Vector3<Scalar>::Zero();  ///< −R_cv·C [m]
};

/// R_cv = diag(1, −1, −1)·M: world → OpenCV camera frame.
template <typename Scalar>
Matrix3<Scalar> opencv_rotation(const ExteriorOrientation<Scalar>& eo) {
  Matrix3<Scalar> R = rotation_matrix(eo.omega, eo.phi, eo.kappa);
  R.row(1) = -R.row(1);
  R.row(2) = -R.row(2);
  return R;
}

/// The exterior orientation as OpenCV's rvec and tvec.
template <typename Scalar>
OpenCvPose<Scalar> to_opencv(const ExteriorOrientation<Scalar>& eo) {
  const Matrix3<Scalar> R = opencv_rotation(eo);
  const Eigen::AngleAxis<Scalar> aa(R);
  OpenCvPose<Scalar> p;
  p.rvec = aa.angle() * aa.axis();
  p.tvec = -R * eo.position;
  return p;
}

/// The exterior orientation of OpenCV's rvec and tvec (angles wrapped as angles_from_rotation()
/// gives them: φ ∈ [−π/2, π/2]).
template <typename Scalar>
ExteriorOrientation<Scalar> from_opencv_pose(const OpenCvPose<Scalar>& p) {
  using std::sqrt;
  const Scalar theta = p.rvec.norm();
  Matrix3<Scalar> R = theta > Scalar(0)
                          ? Eigen::AngleAxis<Scalar>(theta, p.rvec / theta).toRotationMatrix()
                          : Matrix3<Scalar>::Identity();
  ExteriorOrientation<Scalar> eo;
  eo.position = -R.transpose() * p.tvec;
  R.row(1) = -R.row(1);  // M = diag(1, −1, −1)·R_cv
  R.row(2) = -R.row(2);
  angles_from_rotation(R, eo.omega, eo.phi, eo.kappa);
  return eo;
}

/// J·Σ·Jᵀ for a conversion y = g(X0 Y0 Z0 ω φ κ) of `eo`, J by central differences (steps of
/// 1e-6 m and 1e-7 rad, which keep the truncation and the rounding error below 1e-9 relative
/// for the conversions here); Σ in m, rad.
template <int N, typename Scalar, class Conversion>
Eigen::Matrix<Scalar, N, N> propagate(const ExteriorOrientation<Scalar>& eo,
                                      const Matrix6<Scalar>& covariance, Conversion&& g) {
  Eigen::Matrix<Scalar, N, 6> J;
  const Vector6<Scalar> x = eo.to_vector();
  for (int j = 0; j < 6; ++j) {
    const Scalar h =
        j < 3 ? Scalar(1e-6) * (Scalar(1) + std::abs(x(j)) * Scalar(1e-3)) : Scalar(1e-7);
    Vector6<Scalar> a = x, b = x;
    a(j) += h;
    b(j) -= h;
    J.col(j) = (g(ExteriorOrientation<Scalar>::from_vector(a)) -
                g(ExteriorOrientation<Scalar>::from_vector(b))) /
               (Scalar(2) * h);
  }
  return J * covariance * J.transpose();
}

/// The covariance of the quaternion (w, x, y, z) [1] from that of the orientation (m, rad).
template <typename Scalar>
Eigen::Matrix<Scalar, 4, 4> quaternion_covariance(const ExteriorOrientation<Scalar>& eo,
                                                  const Matrix6<Scalar>& covariance) {
  const Eigen::Quaternion<Scalar> q0 = quaternion_of(eo);
  return propagate<4>(eo, covariance, [&](const ExteriorOrientation<Scalar>& e) {
    Eigen::Quaternion<Scalar> q = quaternion_of(e);
    if (q.coeffs().dot(q0.coeffs()) < Scalar(0)) q.coeffs() = -q.coeffs();  // the same branch
    return Eigen::Matrix<Scalar, 4, 1>(q.w(), q.x(), q.y(), q.z());
  });
}

/// The covariance of (rvec [rad], tvec [m]) from that of the orientation (m, rad). Near
/// |rvec| = π the axis-angle vector jumps (rvec and −rvec give the same rotation): there the
/// differences are taken on the branch of the estimate.
template <typename Scalar>
Matrix6<Scalar> opencv_covariance(const ExteriorOrientation<Scalar>& eo,
                                  const Matrix6<Scalar>& covariance) {
  const OpenCvPose<Scalar> p0 = to_opencv(eo);
  return propagate<6>(eo, covariance, [&](const ExteriorOrientation<Scalar>& e) {
    OpenCvPose<Scalar> p = to_opencv(e);
    const Scalar theta = p.rvec.norm();
    if (theta > Scalar(0) && p.rvec.dot(p0.rvec) < Scalar(0))
      p.rvec -= (Scalar(2) * pi<Scalar>() / theta) * p.rvec;  // the equivalent vector
    Vector6<Scalar> y;
    y << p.rvec, p.tvec;
    return y;
  });
}

}  // namespace resection
