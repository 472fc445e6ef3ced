#pragma once
/// \file orientation.hpp
/// Interior and exterior orientation, and the fixed order X0 Y0 Z0 ω φ κ of the parameter vector.
///
/// Frames: the ground (object) frame is the local geodetic frame of the control points, in metres;
/// the image frame is the photo-coordinate frame, in millimetres, with the projection
/// centre at (x0, y0, +f) above the image plane, so that a point in front of the camera has
/// Qz < 0 (see collinearity.hpp).

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>

#include "forward_distortion.hpp"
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
  using std::abs;
  using std::floor;
  // |a| < 3: the formula below gives a itself (floor of a value in (0.02, 0.98)); the common
  // case, without the division and floor
  if (abs(a) < Scalar(3)) return a;
  const Scalar two_pi = Scalar(2) * pi<Scalar>();
  Scalar w = a - two_pi * floor((a + pi<Scalar>()) / two_pi);  // [−π, π)
  if (w <= -pi<Scalar>()) w += two_pi;
  return w;
}

/// Indices of the interior-orientation parameter vector, in the one order used everywhere: f,
/// x0, y0, the photogrammetric lens distortion of distortion.hpp, then the forward distortion of
/// a camera model of computer vision (forward_distortion.hpp: fy/fx and its 14 coefficients).
enum IopIndex : int {
  kF = 0,
  kPpx = 1,  ///< x0
  kPpy = 2,  ///< y0
  kK1 = 3,
  kK2 = 4,
  kK3 = 5,
  kP1 = 6,
  kP2 = 7,
  kB1 = 8,
  kB2 = 9,
  kAspect = 10,  ///< fy/fx of a camera model
  kFk1 = 11,     ///< forward distortion: k1 … k4 of the numerator of R
  kFk2 = 12,
  kFk3 = 13,
  kFk4 = 14,
  kFd1 = 15,  ///< d1 … d3 of the denominator of R
  kFd2 = 16,
  kFd3 = 17,
  kFp1 = 18,  ///< p1 p2, tangential
  kFp2 = 19,
  kFs1 = 20,  ///< s1 … s4, thin prism
  kFs2 = 21,
  kFs3 = 22,
  kFs4 = 23,
  kFov = 24,  ///< ω of COLMAP's FOV model [rad]
};

/// Number of interior-orientation parameters (IopIndex), of the photogrammetric ones (f … B2)
/// and of the forward distortion's (fy/fx, k1 … s4).
inline constexpr int kNumIop = 25;
inline constexpr int kNumPhotogrammetricIop = 10;
inline constexpr int kNumForwardIop = kNumIop - kNumPhotogrammetricIop;

/// ASCII names of the interior-orientation parameters, in IopIndex order (the file's keywords
/// and the JSON keys). The forward distortion's are the canonical names of forward_distortion.hpp;
/// a camera model names them as it does (ForwardDistortion::names, interior_name()).
inline constexpr std::array<const char*, kNumIop> iop_names = {
    "f",  "x0", "y0", "K1", "K2", "K3", "P1", "P2", "B1", "B2", "fy/fx", "k1",       "k2",
    "k3", "k4", "d1", "d2", "d3", "p1", "p2", "s1", "s2", "s3", "s4",    "fov_omega"};

/// Size of the full parameter vector θ of an image: the 6 exterior parameters (EopIndex), then
/// the 25 interior ones (kNumEop + IopIndex).
inline constexpr int kNumTheta = kNumEop + kNumIop;

template <typename Scalar>
using VectorTheta = Eigen::Matrix<Scalar, kNumTheta, 1>;

/// Name of entry k of θ ("X0" … "kappa", "f" … "s4").
inline const char* theta_name(int k) {
  return k < kNumEop ? eop_names[std::size_t(k)] : iop_names[std::size_t(k - kNumEop)];
}

/// Interior orientation (POI (x0; y0; f) in the notation of the parametric method) and lens
/// distortion, in mm-based units.
///
/// Distortion (Brown–Conrady as in Fraser 1997): with x̄ = x − x0, ȳ = y − y0 the observed photo
/// coordinates reduced to the principal point [mm] and r² = x̄² + ȳ², the correction
///   Δx = x̄(K1·r² + K2·r⁴ + K3·r⁶) + P1(r² + 2x̄²) + 2P2·x̄ȳ + B1·x̄ + B2·ȳ
///   Δy = ȳ(K1·r² + K2·r⁴ + K3·r⁶) + P2(r² + 2ȳ²) + 2P1·x̄ȳ
/// is *added* to the observed point to give the ideal (pin-hole) one: x̄ + Δx = −f·Qx/Qz. So
/// K1 > 0 is barrel distortion (the observed points lie nearer the principal point than the ideal
/// ones), K1 < 0 pincushion. Units: K1 mm⁻², K2 mm⁻⁴, K3 mm⁻⁶, P1 P2 mm⁻¹, B1 B2 unitless.
///
/// A camera model of computer vision (camera_models.hpp) is f = fx·pixel size, the principal
/// point from (cx, cy), K1 … B2 zero and its distortion in `forward_distortion`, applied to the
/// ideal point instead (distortion.hpp: distort()); fy/fx and its coefficients are the last 15
/// entries of the parameter vector (IopIndex), so that they can be estimated like the others.
template <typename Scalar = double>
struct InteriorOrientation {
  Scalar f = Scalar(0);   ///< principal distance [mm], > 0
  Scalar x0 = Scalar(0);  ///< principal point x [mm], image frame
  Scalar y0 = Scalar(0);  ///< principal point y [mm], image frame
  Scalar K1 = Scalar(0);  ///< radial distortion [mm⁻²]
  Scalar K2 = Scalar(0);  ///< radial distortion [mm⁻⁴]
  Scalar K3 = Scalar(0);  ///< radial distortion [mm⁻⁶]
  Scalar P1 = Scalar(0);  ///< decentering distortion [mm⁻¹]
  Scalar P2 = Scalar(0);  ///< decentering distortion [mm⁻¹]
  Scalar B1 = Scalar(0);  ///< affinity (difference of scale x/y) [1]
  Scalar B2 = Scalar(0);  ///< shear (non-orthogonality) [1]
  /// The forward distortion of a camera model of computer vision (enabled only with K1 … B2
  /// zero).
  ForwardDistortion<Scalar> forward_distortion{};

  /// True when any distortion coefficient is not zero, or a forward distortion is enabled.
  bool distorted() const {
    return K1 != Scalar(0) || K2 != Scalar(0) || K3 != Scalar(0) || P1 != Scalar(0) ||
           P2 != Scalar(0) || B1 != Scalar(0) || B2 != Scalar(0) || forward_distortion.enabled;
  }

  /// The parameter vector in IopIndex order (f x0 y0 K1 K2 K3 P1 P2 B1 B2, then fy/fx and the
  /// forward distortion's k1 … k4, d1 … d3, p1 p2, s1 … s4, ω).
  Eigen::Matrix<Scalar, kNumIop, 1> to_vector() const {
    const auto& d = forward_distortion;
    Eigen::Matrix<Scalar, kNumIop, 1> v;
    v << f, x0, y0, K1, K2, K3, P1, P2, B1, B2, d.aspect, d.radial, d.rational, d.tangential,
        d.prism, d.fov_omega;
    return v;
  }

  /// From a parameter vector in IopIndex order (the forward distortion's coefficients set, but
  /// not enabled: with_vector() keeps what this one is).
  template <typename Derived>
  static InteriorOrientation from_vector(const Eigen::MatrixBase<Derived>& v) {
    InteriorOrientation io;
    io.f = v(kF), io.x0 = v(kPpx), io.y0 = v(kPpy);
    io.K1 = v(kK1), io.K2 = v(kK2), io.K3 = v(kK3);
    io.P1 = v(kP1), io.P2 = v(kP2), io.B1 = v(kB1), io.B2 = v(kB2);
    auto& d = io.forward_distortion;
    d.aspect = v(kAspect);
    d.radial = v.template segment<4>(kFk1);
    d.rational = v.template segment<3>(kFd1);
    d.tangential = v.template segment<2>(kFp1);
    d.prism = v.template segment<4>(kFs1);
    d.fov_omega = v(kFov);
    return io;
  }

  /// This interior orientation with the parameters of `v` (IopIndex order), the forward
  /// distortion's kind (enabled, fisheye, fov, names) kept.
  template <typename Derived>
  InteriorOrientation with_vector(const Eigen::MatrixBase<Derived>& v) const {
    InteriorOrientation io = from_vector(v);
    io.forward_distortion.set_kind(forward_distortion);
    return io;
  }

  /// The same interior orientation in another scalar type.
  template <typename Other>
  InteriorOrientation<Other> cast() const {
    InteriorOrientation<Other> io =
        InteriorOrientation<Other>::from_vector(to_vector().template cast<Other>());
    io.forward_distortion.set_kind(forward_distortion);
    return io;
  }

  /// Whether interior parameter k (IopIndex) is one of this camera's: f … B2 of the
  /// photogrammetric camera; f x0 y0 and the forward distortion's of a camera model (those its
  /// model names, ForwardDistortion::names, or all of them when it names none).
  bool has(int k) const {
    const auto& d = forward_distortion;
    if (k < kK1) return true;
    if (!d.enabled) return k < kAspect;
    return k >= kAspect && (d.names == nullptr || d.names[k - kAspect] != nullptr);
  }

  /// The name of interior parameter k (IopIndex): iop_names, or for fy/fx and the forward
  /// distortion's coefficients the name its camera model gives it (ForwardDistortion::names).
  const char* name(int k) const {
    const auto* names = forward_distortion.names;
    return k >= kAspect && names != nullptr && names[k - kAspect] != nullptr
               ? names[k - kAspect]
               : iop_names[std::size_t(k)];
  }
};

/// Name of entry k of θ ("X0" … "kappa", then io.name()).
template <typename Scalar>
const char* theta_name(int k, const InteriorOrientation<Scalar>& io) {
  return k < kNumEop ? eop_names[std::size_t(k)] : io.name(k - kNumEop);
}

/// Exterior orientation (POE): the projection centre in the ground frame and the rotation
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
