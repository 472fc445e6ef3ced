// Atmospheric refraction (refraction.hpp): the standard atmosphere's K by hand, and the
// displacement of a ray against the radial formula of a vertical photo.

#include <catch2/catch.hpp>
#include <resection/refraction.hpp>
#include <resection/resection.hpp>

TEST_CASE("the standard atmosphere's K, and the refraction of a ray against dr = K(r + r³/f²)") {
  // K = 2410·H/(H² − 6H + 250)·10⁻⁶ for h = 0: 2410·3/241 = 30 µrad at 3 km
  CHECK(resection::refraction_constant(3000, 0) == Approx(30e-6).epsilon(1e-12));
  // H = 9 km, h = 0.5 km: 2410·9/277 − 2410·0.25/(247.25·9) = 78.3032 − 0.2708 µrad
  CHECK(resection::refraction_constant(9000, 500) * 1e6 ==
        Approx(2410.0 * 9 / 277 - 2410.0 * 0.25 / (247.25 * 9)).epsilon(1e-12));
  CHECK(resection::refraction_constant(500, 800) == 0);  // a camera below the point
  // a vertical photo: the displacement is radial, outwards, of K(r + r³/f²)
  resection::InteriorOrientation<double> io;
  io.f = 153;
  const auto eo = resection::ExteriorOrientation<double>::from_degrees(0, 0, 4000, 0, 0, 0);
  const double K = resection::refraction_constant(4000, 500);
  for (const Eigen::Vector3d& ground :
       {Eigen::Vector3d(1500, 800, 0), Eigen::Vector3d(-400, 2200, 0)}) {
    const Eigen::Vector2d x = resection::project(eo, io, ground);
    const Eigen::Vector2d d =
        resection::refraction_displacement(io, eo, ground, Eigen::Vector3d::UnitZ(), K);
    const double r = x.norm();
    // the radial formula is the first order in dα = K·tan α: it agrees to O(K)
    CHECK(d.norm() == Approx(K * (r + r * r * r / (io.f * io.f))).epsilon(1e-4));
    CHECK(d.dot(x) / (d.norm() * r) == Approx(1).epsilon(1e-12));  // outwards
  }
}

TEST_CASE("on a tilted photo the corrected ray lies K·tan α farther from the nadir") {
  // The photo point displaced by refraction_displacement(), taken back into the ground frame as
  // a direction d = Mᵀ·(x, y, −f): its nadir angle is the straight ray's α plus dα = K·tan α.
  resection::InteriorOrientation<double> io;
  io.f = 153;
  const auto eo = resection::ExteriorOrientation<double>::from_degrees(0, 0, 5000, 12, -20, 35);
  const double K = resection::refraction_constant(5000, 300);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const resection::Matrix3<double> M = resection::rotation_matrix(eo.omega, eo.phi, eo.kappa);
  for (const Eigen::Vector3d& ground :
       {Eigen::Vector3d(1200, -3000, 300), Eigen::Vector3d(-2500, 400, 300)}) {
    const Eigen::Vector2d x = resection::project(eo, io, ground);
    const Eigen::Vector2d bent = x + resection::refraction_displacement(io, eo, ground, up, K);
    const Eigen::Vector3d d = M.transpose() * Eigen::Vector3d(bent.x(), bent.y(), -io.f);
    const Eigen::Vector3d s = ground - eo.position;
    const double alpha = std::acos(-s.normalized().z());
    CHECK(std::acos(-d.normalized().z()) == Approx(alpha + K * std::tan(alpha)).epsilon(1e-9));
    // and in the vertical plane of the ray: the azimuth is kept
    CHECK(std::atan2(d.x(), d.y()) == Approx(std::atan2(s.x(), s.y())).epsilon(1e-9));
  }
}
