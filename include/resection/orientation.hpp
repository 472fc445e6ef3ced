#pragma once
/// \file orientation.hpp
/// Interior and exterior orientation, and the fixed order X0 Y0 Z0 ω φ κ of the parameter vector.
///
/// Frames: the ground (object) frame is the local geodetic frame of the control points, in metres;
/// the image frame is the photo-coordinate frame of the seed, in millimetres, with the projection
/// centre at (x0, y0, +f) above the image plane, so that a point in front of the camera has
/// Qz < 0 (see collinearity.hpp).

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "rotation.hpp"

namespace resection {

template <typename Scalar>
using Vector6 = Eigen::Matrix<Scalar, 6, 1>;
template <typename Scalar>
using Matrix6 = Eigen::Matrix<Scalar, 6, 6>;

/// Indices of the exterior-orientation parameter vector, in the one order used everywhere.
enum EopIndex : int { kX0 = 0, kY0 = 1, kZ0 = 2, kOmega = 3, kPhi = 4, kKappa = 5 };

/// Number of exterior-orientation parameters.
inline constexpr int kNumEop = 6;

/// ASCII names of the parameters, in EopIndex order (used as JSON keys).
inline constexpr std::array<const char*, kNumEop> eop_names = {"X0",    "Y0",  "Z0",
                                                               "omega", "phi", "kappa"};

/// π in the requested scalar type.
template <typename Scalar>
constexpr Scalar pi() {
  return Scalar(3.141592653589793238462643383279502884L);
}

/// Degrees → radians.
template <typename Scalar>
constexpr Scalar deg_to_rad(const Scalar& deg) {
  return deg * (pi<Scalar>() / Scalar(180));
}

/// Radians → degrees.
template <typename Scalar>
constexpr Scalar rad_to_deg(const Scalar& rad) {
  return rad * (Scalar(180) / pi<Scalar>());
}

/// An angle [rad] wrapped into (−π, π].
template <typename Scalar>
Scalar wrap_angle(const Scalar& a) {
  using std::floor;
  const Scalar two_pi = Scalar(2) * pi<Scalar>();
  Scalar w = a - two_pi * floor((a + pi<Scalar>()) / two_pi);  // [−π, π)
  if (w <= -pi<Scalar>()) w += two_pi;
  return w;
}

/// Interior orientation of a calibrated camera (seed: POI (x0; y0; f)), all in mm.
template <typename Scalar = double>
struct InteriorOrientation {
  Scalar f = Scalar(0);   ///< principal distance [mm], > 0
  Scalar x0 = Scalar(0);  ///< principal point x [mm], image frame
  Scalar y0 = Scalar(0);  ///< principal point y [mm], image frame
};

/// Exterior orientation (seed: POE): the projection centre in the ground frame and the rotation
/// M(ω, φ, κ) = R(κ)R(φ)R(ω) from the ground frame into the image frame (rotation.hpp).
template <typename Scalar = double>
struct ExteriorOrientation {
  Vector3<Scalar> position = Vector3<Scalar>::Zero();  ///< X0, Y0, Z0 [m], ground frame
  Scalar omega = Scalar(0);                            ///< ω [rad]
  Scalar phi = Scalar(0);                              ///< φ [rad]
  Scalar kappa = Scalar(0);                            ///< κ [rad]

  /// The parameter vector (X0, Y0, Z0 [m], ω, φ, κ [rad]).
  Vector6<Scalar> to_vector() const {
    Vector6<Scalar> v;
    v << position, omega, phi, kappa;
    return v;
  }

  /// From a parameter vector (X0, Y0, Z0 [m], ω, φ, κ [rad]).
  template <typename Derived>
  static ExteriorOrientation from_vector(const Eigen::MatrixBase<Derived>& v) {
    ExteriorOrientation e;
    e.position = v.template head<3>();
    e.omega = v(kOmega);
    e.phi = v(kPhi);
    e.kappa = v(kKappa);
    return e;
  }

  /// From X0 Y0 Z0 [m] and ω φ κ in degrees (the unit of the observation file).
  static ExteriorOrientation from_degrees(const Scalar& X0, const Scalar& Y0, const Scalar& Z0,
                                          const Scalar& omega_deg, const Scalar& phi_deg,
                                          const Scalar& kappa_deg) {
    ExteriorOrientation e;
    e.position << X0, Y0, Z0;
    e.omega = deg_to_rad(omega_deg);
    e.phi = deg_to_rad(phi_deg);
    e.kappa = deg_to_rad(kappa_deg);
    return e;
  }

  /// The same orientation in another scalar type.
  template <typename Other>
  ExteriorOrientation<Other> cast() const {
    ExteriorOrientation<Other> e;
    e.position = position.template cast<Other>();
    e.omega = Other(omega);
    e.phi = Other(phi);
    e.kappa = Other(kappa);
    return e;
  }
};

}  // namespace resection
