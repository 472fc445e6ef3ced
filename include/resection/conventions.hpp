#pragma once
/// \file conventions.hpp
/// The exterior orientation in other conventions: the unit quaternion of M, OpenCV's rvec/tvec,
/// COLMAP's qvec/tvec and heading/pitch/roll; each with its covariance carried over from that of X0
/// Y0 Z0 ω φ κ by the Jacobian of the conversion, Σ_y = J·Σ·Jᵀ.
///
/// Conventions (rotation.hpp): M = R(κ)R(φ)R(ω) rotates object (ground) vectors into
/// the image frame, whose z axis points from the image towards the projection centre (a point in
/// front has Qz < 0), with the projection centre C = (X0, Y0, Z0) [m].
///  - quaternion q = (w, x, y, z) of M itself (object → image), unit, with w ≥ 0 (Hamilton
///    convention, as Eigen::Quaternion: M = q.toRotationMatrix()).
///  - OpenCV: its camera frame has x right, y down, z forward (into the scene), which is the
///    image frame turned by 180° about x: R_cv = diag(1, −1, −1)·M (world → camera),
///    tvec = −R_cv·C [m], rvec = θ·a the axis-angle (Rodrigues) vector of R_cv [rad], |rvec| ≤ π.
///    Then X_cam = R_cv·X + tvec, as cv::solvePnP and cv::projectPoints use them (with
///    fx = fy = f / pixel size and cx, cy the principal point in pixels; image y grows downwards).
///  - heading, pitch, roll (yaw-pitch-roll, aerospace z-y-x order) of the camera as a vehicle:
///    its body frame b has x forward = the image's +y axis (the flight direction of an aerial
///    photo), y right = the image's +x axis, z down = the viewing direction (the image's −z);
///    the navigation frame n is north-east-down, taking the ground frame as a local east-north-up
///    system (X east, Y north, Z up; with map-projection coordinates such as UTM the heading is
///    grid heading: the meridian convergence is not applied). With P = [[0,1,0],[1,0,0],[0,0,−1]]
///    (which maps both frames' axes: ENU ↔ NED and image ↔ body),
///        R_nb = P·Mᵀ·P = R_z(ψ)·R_y(θ)·R_x(ρ)   (body → NED),
///    R_z(ψ) = [[cψ, −sψ, 0], [sψ, cψ, 0], [0, 0, 1]], R_y(θ) = [[cθ, 0, sθ], [0, 1, 0],
///    [−sθ, 0, cθ]], R_x(ρ) = [[1, 0, 0], [0, cρ, −sρ], [0, sρ, cρ]]; so
///        ψ = atan2(r21, r11) ∈ [0, 2π)  heading: azimuth of the image's +y axis, clockwise
///                                        from north;
///        θ = asin(−r31) ∈ [−π/2, π/2]    pitch: positive nose (image +y) up;
///        ρ = atan2(r32, r33) ∈ (−π, π]   roll: positive right wing (image +x) down.
///    A vertical photo with ω = φ = 0 has pitch = roll = 0 and heading = −κ (mod 2π); for a
///    camera looking at the horizon (terrestrial, oblique beyond 90°) the pitch is near ±90°,
///    where heading and roll turn about the same axis (as ω and κ do at φ = ±90°).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "orientation.hpp"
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

/// The exterior orientation of a world → camera rotation R_cv of computer vision and its tvec
/// (X_cam = R_cv·X + tvec): C = −R_cvᵀ·tvec, M = diag(1, −1, −1)·R_cv, the angles as
/// angles_from_rotation() gives them (φ ∈ [−π/2, π/2]).
template <typename Scalar>
ExteriorOrientation<Scalar> from_camera_rotation(Matrix3<Scalar> R, const Vector3<Scalar>& tvec) {
  ExteriorOrientation<Scalar> eo;
  eo.position = -R.transpose() * tvec;
  R.row(1) = -R.row(1);
  R.row(2) = -R.row(2);
  angles_from_rotation(R, eo.omega, eo.phi, eo.kappa);
  return eo;
}

/// The exterior orientation of OpenCV's rvec and tvec (from_camera_rotation()).
template <typename Scalar>
ExteriorOrientation<Scalar> from_opencv_pose(const OpenCvPose<Scalar>& p) {
  const Scalar theta = p.rvec.norm();
  return from_camera_rotation<Scalar>(
      theta > Scalar(0)
          ? Matrix3<Scalar>(Eigen::AngleAxis<Scalar>(theta, p.rvec / theta).toRotationMatrix())
          : Matrix3<Scalar>::Identity(),
      p.tvec);
}

/// COLMAP's pose of an image (its cam_from_world): qvec the unit quaternion (w, x, y, z) of
/// R_cv = diag(1, −1, −1)·M (world → camera frame of computer vision, x right, y down, z
/// forward), w ≥ 0, and tvec = −R_cv·C [ground units]: X_cam = R_cv·X + tvec, as OpenCV's.
template <typename Scalar>
struct ColmapPose {
  Eigen::Quaternion<Scalar> qvec = Eigen::Quaternion<Scalar>::Identity();
  Vector3<Scalar> tvec = Vector3<Scalar>::Zero();
};

/// The exterior orientation as COLMAP's qvec and tvec.
template <typename Scalar>
ColmapPose<Scalar> to_colmap(const ExteriorOrientation<Scalar>& eo) {
  const Matrix3<Scalar> R = opencv_rotation(eo);
  ColmapPose<Scalar> p;
  p.qvec = Eigen::Quaternion<Scalar>(R);
  p.qvec.normalize();
  if (p.qvec.w() < Scalar(0)) p.qvec.coeffs() = -p.qvec.coeffs();
  p.tvec = -R * eo.position;
  return p;
}

/// The exterior orientation of COLMAP's qvec (normalised here) and tvec
/// (from_camera_rotation()).
template <typename Scalar>
ExteriorOrientation<Scalar> from_colmap_pose(const ColmapPose<Scalar>& p) {
  return from_camera_rotation<Scalar>(p.qvec.normalized().toRotationMatrix(), p.tvec);
}

/// Heading ψ, pitch θ, roll ρ [rad] of the camera (see the file comment).
template <typename Scalar>
struct HeadingPitchRoll {
  Scalar heading = Scalar(0);  ///< ψ ∈ [0, 2π): azimuth of the image's +y axis, from north
  Scalar pitch = Scalar(0);    ///< θ ∈ [−π/2, π/2]: nose (image +y) up
  Scalar roll = Scalar(0);     ///< ρ ∈ (−π, π]: right wing (image +x) down
};

/// P·A·P with P = [[0,1,0],[1,0,0],[0,0,−1]]: ENU ↔ NED on the left, image ↔ body on the right.
template <typename Scalar>
Matrix3<Scalar> swap_enu_ned(const Matrix3<Scalar>& A) {
  Matrix3<Scalar> P = Matrix3<Scalar>::Zero();
  P(0, 1) = P(1, 0) = Scalar(1);
  P(2, 2) = Scalar(-1);
  return P * A * P;
}

/// Heading, pitch and roll of the orientation's M: R_nb = P·Mᵀ·P = R_z(ψ)R_y(θ)R_x(ρ).
template <typename Scalar>
HeadingPitchRoll<Scalar> heading_pitch_roll(const ExteriorOrientation<Scalar>& eo) {
  using std::asin;
  using std::atan2;
  using std::max;
  using std::min;
  const Matrix3<Scalar> R =
      swap_enu_ned(Matrix3<Scalar>(rotation_matrix(eo.omega, eo.phi, eo.kappa).transpose()));
  HeadingPitchRoll<Scalar> h;
  h.heading = atan2(R(1, 0), R(0, 0));
  if (h.heading < Scalar(0)) h.heading += Scalar(2) * pi<Scalar>();
  if (h.heading >= Scalar(2) * pi<Scalar>()) h.heading = Scalar(0);  // −0.0…01 + 2π rounds up
  h.pitch = asin(max(Scalar(-1), min(Scalar(1), -R(2, 0))));
  h.roll = atan2(R(2, 1), R(2, 2));
  return h;
}

/// M(ω, φ, κ) of a heading, pitch and roll: M = P·R_nbᵀ·P; the angles as angles_from_rotation()
/// gives them (φ ∈ [−π/2, π/2]).
template <typename Scalar>
void angles_from_heading_pitch_roll(const HeadingPitchRoll<Scalar>& h, Scalar& omega, Scalar& phi,
                                    Scalar& kappa) {
  using AA = Eigen::AngleAxis<Scalar>;
  const Matrix3<Scalar> Rnb =
      (AA(h.heading, Vector3<Scalar>::UnitZ()) * AA(h.pitch, Vector3<Scalar>::UnitY()) *
       AA(h.roll, Vector3<Scalar>::UnitX()))
          .toRotationMatrix();
  angles_from_rotation(swap_enu_ned(Matrix3<Scalar>(Rnb.transpose())), omega, phi, kappa);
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

/// The covariance of COLMAP's (qvec w x y z [1], tvec [ground units]) from that of the
/// orientation (m, rad); the quaternion's differences taken on the branch of the estimate.
template <typename Scalar>
Eigen::Matrix<Scalar, 7, 7> colmap_covariance(const ExteriorOrientation<Scalar>& eo,
                                              const Matrix6<Scalar>& covariance) {
  const ColmapPose<Scalar> p0 = to_colmap(eo);
  return propagate<7>(eo, covariance, [&](const ExteriorOrientation<Scalar>& e) {
    ColmapPose<Scalar> p = to_colmap(e);
    if (p.qvec.coeffs().dot(p0.qvec.coeffs()) < Scalar(0)) p.qvec.coeffs() = -p.qvec.coeffs();
    Eigen::Matrix<Scalar, 7, 1> y;
    y << p.qvec.w(), p.qvec.x(), p.qvec.y(), p.qvec.z(), p.tvec;
    return y;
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

/// The covariance of (heading, pitch, roll) [rad²] from that of the orientation (m, rad); the
/// heading differenced on the branch of the estimate (no jump at 0 = 2π).
template <typename Scalar>
Matrix3<Scalar> heading_pitch_roll_covariance(const ExteriorOrientation<Scalar>& eo,
                                              const Matrix6<Scalar>& covariance) {
  const HeadingPitchRoll<Scalar> h0 = heading_pitch_roll(eo);
  return propagate<3>(eo, covariance, [&](const ExteriorOrientation<Scalar>& e) {
    const HeadingPitchRoll<Scalar> h = heading_pitch_roll(e);
    auto unwrap = [](Scalar a, Scalar ref) {
      const Scalar two_pi = Scalar(2) * pi<Scalar>();
      while (a - ref > pi<Scalar>()) a -= two_pi;
      while (a - ref < -pi<Scalar>()) a += two_pi;
      return a;
    };
    return Vector3<Scalar>(unwrap(h.heading, h0.heading), h.pitch, unwrap(h.roll, h0.roll));
  });
}

}  // namespace resection
