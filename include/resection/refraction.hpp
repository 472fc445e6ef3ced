#pragma once
/// \file refraction.hpp
/// Atmospheric refraction of aerial photographs: the standard-atmosphere model, applied as a
/// correction to the photo coordinates.
///
/// A ray from a ground point to the camera bends in an atmosphere whose density falls with
/// height, so that it arrives from farther off the nadir than the straight line: its nadir
/// angle α grows by
///
///   dα = K·tan α,   K = (2410·H/(H² − 6·H + 250) − 2410·h²/((h² − 6·h + 250)·H))·10⁻⁶ [rad]
///
/// with H the camera's and h the ground point's height above sea level [km] (the ARDC 1959
/// model atmosphere, in the form photogrammetry textbooks give it: Wolf, Dewitt & Wilkinson,
/// Elements of Photogrammetry). On a vertical photo the displacement is radial, dr = K·(r + r³/f²),
/// r the distance from the principal point [mm]. Here it is computed for each ray as it is: the
/// straight ray from the projection centre to the point and the refracted one (turned away
/// from the nadir by dα in the vertical plane of the ray) are both projected into the photo at
/// the given orientation, and their difference is taken off the observed photo point — so
/// that tilted and oblique photos are corrected too.

#include <cmath>
#include <vector>

#include "collinearity.hpp"
#include "observations.hpp"
#include "orientation.hpp"

namespace resection {

/// K of the standard atmosphere [rad] for a camera at H and a ground point at h [m] above sea
/// level (the formula above, in km). 0 when the camera is not above the point.
inline double refraction_constant(double camera_height, double ground_height) {
  const double H = camera_height / 1000, h = ground_height / 1000;
  if (!(H > h) || !(H > 0)) return 0;
  return (2410 * H / (H * H - 6 * H + 250) - 2410 * h * h / ((h * h - 6 * h + 250) * H)) * 1e-6;
}

/// The displacement Δ [mm] of the image of `ground` [m] by refraction of constant K [rad]:
/// the refracted ray's photo point minus the straight ray's, at orientation `eo` of camera
/// `io` (ideal, undistorted photo coordinates); `up` is the local vertical at the camera in
/// the ground frame (a unit vector). Zero for a ray along the vertical.
inline Eigen::Vector2d refraction_displacement(const InteriorOrientation<double>& io,
                                               const ExteriorOrientation<double>& eo,
                                               const Eigen::Vector3d& ground,
                                               const Eigen::Vector3d& up, double K) {
  const Eigen::Vector3d d = (ground - eo.position).normalized();
  const Eigen::Vector3d nadir = -up;
  const double cos_a = d.dot(nadir);
  const Eigen::Vector3d t = d - cos_a * nadir;  // towards the ray, across the vertical
  if (!(t.norm() > 1e-12) || !(cos_a > 0)) return Eigen::Vector2d::Zero();
  const double alpha = std::atan2(t.norm(), cos_a);
  const double apparent = alpha + K * std::tan(alpha);
  const Eigen::Vector3d bent = std::cos(apparent) * nadir + std::sin(apparent) * t.normalized();
  const Matrix3<double> M = rotation_matrix(eo.omega, eo.phi, eo.kappa);
  auto photo = [&](const Eigen::Vector3d& direction) {
    const Eigen::Vector3d Q = M * direction;
    return Eigen::Vector2d(-io.f * Q.x() / Q.z(), -io.f * Q.y() / Q.z());
  };
  return photo(bent) - photo(d);
}

/// The heights a refraction correction needs [m above sea level]: the camera's, and each
/// control and check point's (in the order of Problem::points, then check_points).
struct RefractionHeights {
  double camera = 0;
  std::vector<double> points;
  std::vector<double> check_points;
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();  ///< the vertical at the camera, ground frame
};

/// The problem with its photo coordinates (records) corrected for refraction at orientation
/// `eo`: x − Δ for every control and check point. The largest |Δ| [mm] in *largest.
inline Problem<double> corrected_for_refraction(const Problem<double>& problem,
                                                const ExteriorOrientation<double>& eo,
                                                const RefractionHeights& heights,
                                                double* largest = nullptr) {
  Problem<double> out = problem;
  double most = 0;
  auto correct = [&](std::vector<ControlPoint<double>>& list, const std::vector<double>& h) {
    for (std::size_t i = 0; i < list.size(); ++i) {
      const double K = refraction_constant(heights.camera, h[i]);
      const Eigen::Vector2d delta =
          refraction_displacement(problem.interior, eo, list[i].ground, heights.up, K);
      list[i].image -= delta;
      most = std::max(most, delta.norm());
    }
  };
  correct(out.points, heights.points);
  correct(out.check_points, heights.check_points);
  if (largest != nullptr) *largest = most;
  return out;
}

}  // namespace resection
