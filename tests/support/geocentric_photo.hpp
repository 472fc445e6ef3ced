#pragma once
// A photo simulated in the geocentric frame, independently of the library's LocalFrame: the
// ground points and the camera placed by latitude, longitude and ellipsoidal height on GRS80
// (the textbook formulas, written out here), the photo coordinates projected along straight
// rays in the local level frame at the camera. The tests and bench/crs_effect write its
// control out in UTM and in latitude/longitude (through PROJ's cs2cs-equivalent API) and
// resect it with and without the CRS.

#include <proj.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <resection/geodesy.hpp>
#include <resection/io.hpp>
#include <resection/resection.hpp>
#include <resection/rotation.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace resection::test {

/// GRS80 (SIRGAS 2000, ETRS89; WGS 84 differs by 0.1 mm in b).
inline constexpr double kGrs80A = 6378137.0;
inline constexpr double kGrs80F = 1 / 298.257222101;

/// Geocentric X, Y, Z [m] of latitude, longitude [deg] and ellipsoidal height h [m]:
/// N = a/√(1 − e²sin²φ), X = (N + h)cosφcosλ, Y = (N + h)cosφsinλ, Z = (N(1 − e²) + h)sinφ.
inline Eigen::Vector3d geocentric_of(double lat_deg, double lon_deg, double h) {
  const double e2 = kGrs80F * (2 - kGrs80F), p = lat_deg * M_PI / 180, l = lon_deg * M_PI / 180;
  const double N = kGrs80A / std::sqrt(1 - e2 * std::sin(p) * std::sin(p));
  return {(N + h) * std::cos(p) * std::cos(l), (N + h) * std::cos(p) * std::sin(l),
          (N * (1 - e2) + h) * std::sin(p)};
}

/// The rotation from geocentric axes into east, north, up at latitude, longitude [deg].
inline Eigen::Matrix3d enu_at(double lat_deg, double lon_deg) {
  const double p = lat_deg * M_PI / 180, l = lon_deg * M_PI / 180;
  Eigen::Matrix3d R;
  R << -std::sin(l), std::cos(l), 0, -std::sin(p) * std::cos(l), -std::sin(p) * std::sin(l),
      std::cos(p), std::cos(p) * std::cos(l), std::cos(p) * std::sin(l), std::sin(p);
  return R;
}

/// One simulated photo: the camera and the points by latitude, longitude [deg] and h [m], the
/// photo coordinates [mm].
struct GeocentricPhoto {
  double f = 153.0;                      ///< [mm]
  Eigen::Vector3d camera;                ///< lat, lon [deg], h [m]
  double omega = 0, phi = 0, kappa = 0;  ///< relative to the local level frame at the camera [rad]
  std::vector<Eigen::Vector3d> points;   ///< lat, lon [deg], h [m]
  std::vector<Eigen::Vector2d> photo;    ///< [mm]
};

/// A photo at (lat, lon) from `height` [m] over flat terrain at `terrain` [m] (ellipsoidal),
/// with a grid of k×k points over `side` [m] (a metre of relief, in a fixed pattern), and
/// small tilts.
inline GeocentricPhoto simulate_geocentric_photo(double lat, double lon, double terrain,
                                                 double height, double side, int k, double f) {
  GeocentricPhoto g;
  g.f = f;
  g.camera = {lat, lon, terrain + height};
  g.omega = 0.4 * M_PI / 180, g.phi = -0.3 * M_PI / 180, g.kappa = 30 * M_PI / 180;
  const double a = kGrs80A;  // metres per radian of latitude, near enough for a layout
  const Eigen::Vector3d C = geocentric_of(lat, lon, terrain + height);
  const Eigen::Matrix3d R = enu_at(lat, lon);
  const Matrix3<double> M = rotation_matrix(g.omega, g.phi, g.kappa);
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) {
      const double e = side * (double(i) / (k - 1) - 0.5), n = side * (double(j) / (k - 1) - 0.5);
      const double plat = lat + n / a * 180 / M_PI;
      const double plon = lon + e / (a * std::cos(lat * M_PI / 180)) * 180 / M_PI;
      const double ph = terrain + 10 * std::sin(1.3 * i + 0.7 * j);
      g.points.push_back({plat, plon, ph});
      const Eigen::Vector3d Q = M * (R * (geocentric_of(plat, plon, ph) - C));
      g.photo.push_back({-f * Q.x() / Q.z(), -f * Q.y() / Q.z()});
    }
  return g;
}

/// UTM zone 23S easting, northing [m] of latitude, longitude [deg] on GRS80 (PROJ's utm, by an
/// explicit pipeline: not the library's path through the EPSG database); h passes through.
inline Eigen::Vector3d utm23s_of(const Eigen::Vector3d& llh) {
  PJ_CONTEXT* ctx = proj_context_create();
  PJ* p = proj_create(ctx,
                      "+proj=pipeline +step +proj=unitconvert +xy_in=deg +xy_out=rad "
                      "+step +proj=utm +zone=23 +south +ellps=GRS80");
  const PJ_COORD c = proj_trans(p, PJ_FWD, proj_coord(llh.y(), llh.x(), llh.z(), 0));
  proj_destroy(p);
  proj_context_destroy(ctx);
  return {c.v[0], c.v[1], llh.z()};
}

/// How simulated_file() writes the control.
enum class ControlForm {
  utm,        ///< `crs EPSG:31983`, `heights ellipsoidal`: UTM 23S of SIRGAS 2000
  utm_naive,  ///< the same numbers without `crs`: UTM taken as Cartesian
  latlon,     ///< `crs EPSG:4989` (SIRGAS 2000, latitude, longitude, h), decimal degrees
  latlon_dms  ///< the same in d:m:s
};

/// d:m:s of an angle [deg] with hemisphere letters `pos` and `neg`.
inline std::string dms_text(double deg, char pos, char neg) {
  const char h = deg < 0 ? neg : pos;
  deg = std::abs(deg);
  const int d = int(deg), m = int((deg - d) * 60);
  const double s = (deg - d - m / 60.0) * 3600;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%d:%02d:%09.6f%c", d, m, s, h);
  return buf;
}

/// The observation file of photo `g`: σ = 3 µm, an approximation 20 m and a few degrees off.
inline std::string simulated_file(const GeocentricPhoto& g, ControlForm form) {
  std::string out = "f " + std::to_string(g.f) + "\nsigma 0.003\n";
  const bool utm = form == ControlForm::utm || form == ControlForm::utm_naive;
  if (form == ControlForm::utm) out += "crs EPSG:31983\nheights ellipsoidal\n";
  if (!utm) out += "crs EPSG:4989\n";
  char buf[200];
  auto coordinates = [&](const Eigen::Vector3d& llh) {
    if (utm) {
      const Eigen::Vector3d u = utm23s_of(llh);
      std::snprintf(buf, sizeof buf, "%.4f %.4f %.4f", u.x(), u.y(), u.z());
    } else if (form == ControlForm::latlon) {
      std::snprintf(buf, sizeof buf, "%.10f %.10f %.4f", llh.x(), llh.y(), llh.z());
    } else {
      std::snprintf(buf, sizeof buf, "%s %s %.4f", dms_text(llh.x(), 'N', 'S').c_str(),
                    dms_text(llh.y(), 'E', 'W').c_str(), llh.z());
    }
    return std::string(buf);
  };
  Eigen::Vector3d start = g.camera;
  start.z() += 20;
  out += "approx " + coordinates(start) + " 0 0 " + std::to_string(g.kappa * 180 / M_PI + 3) + "\n";
  for (std::size_t i = 0; i < g.points.size(); ++i) {
    char row[80];
    std::snprintf(row, sizeof row, "P%zu %.6f %.6f ", i + 1, g.photo[i].x(), g.photo[i].y());
    out += row + coordinates(g.points[i]) + "\n";
  }
  return out;
}

/// An observation file's text resected (its control converted by to_local_frame() when it has
/// a `crs`): the projection centre in the file's coordinates, the attitude relative to the
/// local level frame at the camera (the local frame's own without `crs`), and the a-priori σ
/// (σ0²·N⁻¹: simulated coordinates without noise have no σ̂0) of the centre along east, north,
/// up [m]; `message` says why there is none.
struct FileResection {
  bool ok = false;
  std::string message;
  Eigen::Vector3d centre, level_angles, sd_enu;
};

inline FileResection resect_file_text(const std::string& text) {
  FileResection out;
  std::istringstream in(text);
  resection::ReadResult r = resection::read_observations(in, "simulated");
  if (!r.ok()) return out.message = r.error.what(), out;
  auto local = resection::geodesy::to_local_frame(r.data, "simulated");
  if (!local.ok()) return out.message = local.error.what(), out;
  const auto rep = resection::solve(r.data.problem, *r.data.approximation);
  if (!rep.usable()) return out.message = rep.message, out;
  const auto& e = rep.estimate;
  const Eigen::Matrix3d P = rep.precision.covariance_apriori.topLeftCorner<3, 3>();
  const Eigen::Matrix3d A =
      local.frame ? local.frame->level_rotation(e.position) : Eigen::Matrix3d::Identity();
  out.centre = local.frame ? local.frame->to_crs(e.position) : e.position;
  out.level_angles = resection::geodesy::angles_relative_to(A, e.omega, e.phi, e.kappa);
  out.sd_enu = (A * P * A.transpose()).diagonal().cwiseSqrt();
  out.ok = true;
  return out;
}

}  // namespace resection::test
