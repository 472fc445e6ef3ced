#pragma once
// Ground control in a coordinate reference system (`crs`): each image's data converted into the
// local frame of its control before the adjustment (resection::geodesy, when resect is built
// with PROJ), and the results given back in the CRS; and the photo coordinates corrected for
// atmospheric refraction (`refraction standard`).

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <resection/io.hpp>
#include <resection/refraction.hpp>
#include <resection/resection.hpp>
#include <string>

#ifdef RESECTION_HAVE_GEODESY
#include <resection/geodesy.hpp>
#endif

#include "text_report.hpp"

namespace resect {

/// What an image's ground control went through before the adjustment.
struct Georeference {
#ifdef RESECTION_HAVE_GEODESY
  std::unique_ptr<resection::geodesy::LocalFrame> frame;  ///< with `crs`; else null
#endif
  std::string crs;      ///< `crs` as the file gave it (empty: none)
  std::string heights;  ///< `heights` as the file gave it
  /// `refraction standard`: the photo coordinates were corrected at the orientation of a
  /// first adjustment; the heights the correction used [m] and its largest size [mm].
  bool refracted = false;
  double camera_height = 0, ground_height = 0, largest_correction = 0;
  std::string refusal;  ///< why the correction was refused (refraction_refusal())
};

/// Converts a `crs` image into its local frame (`g` keeps the frame); the error, naming the
/// file, line and point, or none.
inline resection::ReadError georeference(resection::ObservationFile& data, const std::string& file,
                                         Georeference& g) {
  g.crs = data.crs.definition;
  g.heights = data.crs.heights;
  if (g.crs.empty()) return {};
#ifdef RESECTION_HAVE_GEODESY
  resection::geodesy::LocalData local = resection::geodesy::to_local_frame(data, file);
  g.frame = std::move(local.frame);
  return local.error;
#else
  return {resection::ReadError::Kind::parse, file, data.crs.line,
          "`crs`: this resect was built without PROJ, which coordinate reference systems need "
          "(install libproj-dev and build it again)"};
#endif
}

/// The heights [m above sea level] and the vertical at the camera the refraction correction
/// of `problem` at orientation `eo` takes: from the CRS (its height axis) with `crs`, else the
/// Z coordinates (a Cartesian frame whose Z is the height above sea level).
inline resection::RefractionHeights refraction_heights(
    const resection::Problem<double>& problem, const resection::ExteriorOrientation<double>& eo,
    const Georeference& g) {
  resection::RefractionHeights h;
  (void)g;  // without PROJ, only Z
  auto height = [&](const Eigen::Vector3d& x) {
#ifdef RESECTION_HAVE_GEODESY
    if (g.frame) return g.frame->height(x);
#endif
    return x.z();
  };
  h.camera = height(eo.position);
#ifdef RESECTION_HAVE_GEODESY
  if (g.frame) h.up = g.frame->level_rotation(eo.position).row(2).transpose();
#endif
  for (const auto& p : problem.points) h.points.push_back(height(p.ground));
  for (const auto& p : problem.check_points) h.check_points.push_back(height(p.ground));
  return h;
}

/// Why the standard atmosphere's K cannot be used for these heights [m] (empty: it can): the
/// formula holds for heights above sea level, the ground (control and check points) below the
/// camera, within the atmosphere the model describes (to 30 km), on the earth.
inline std::string refraction_refusal(const resection::RefractionHeights& h,
                                      const resection::Problem<double>& problem,
                                      const Georeference& g, int line) {
  const std::string keyword = "`refraction standard` (line " + std::to_string(line) + ")";
#ifdef RESECTION_HAVE_GEODESY
  if (g.frame && std::abs(g.frame->semi_major() - 6378137.0) > 50e3)
    return keyword + " is the earth's atmosphere, and `" + g.frame->name() +
           "` is not on the earth";
#else
  (void)g;
#endif
  // the lowest and the highest point, control or check (h: the control's, then the checks')
  const resection::ControlPoint<double>*lowest = nullptr, *highest = nullptr;
  double low = 0, high = 0;
  for (const bool check : {false, true}) {
    const auto& list = check ? problem.check_points : problem.points;
    const auto& z = check ? h.check_points : h.points;
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (lowest == nullptr || z[i] < low) lowest = &list[i], low = z[i];
      if (highest == nullptr || z[i] > high) highest = &list[i], high = z[i];
    }
  }
  if (lowest != nullptr && low < 0)
    return keyword + ": " + resection::describe_point(*lowest) + " lies " + fmt("%.1f", -low) +
           " m below sea level, where the standard atmosphere's formula does not hold (it "
           "takes heights above sea level)";
  if (highest != nullptr && (!(h.camera > high + 10) || h.camera > 30000))
    return keyword + ": the camera at " + fmt("%.1f", h.camera) + " m is not above " +
           resection::describe_point(*highest) + " (at " + fmt("%.1f", high) +
           " m) within the standard atmosphere's 30 km: the formula does not hold";
  return {};
}

/// `refraction standard`: `data` with its photo coordinates corrected for refraction at the
/// orientation `eo` of a first adjustment (`g` records the heights and the largest
/// correction); null when the heights are outside the formula's domain (g.refusal says why).
inline std::unique_ptr<resection::ObservationFile> corrected_for_refraction(
    const resection::ObservationFile& data, const resection::ExteriorOrientation<double>& eo,
    Georeference& g) {
  const resection::RefractionHeights h = refraction_heights(data.problem, eo, g);
  if (std::string why = refraction_refusal(h, data.problem, g, data.refraction_line);
      !why.empty()) {
    g.refusal = why;
    return nullptr;
  }
  auto out = std::make_unique<resection::ObservationFile>(data);
  out->problem = resection::corrected_for_refraction(data.problem, eo, h, &g.largest_correction);
  g.refracted = true;
  g.camera_height = h.camera;
  double sum = 0;
  for (const double z : h.points) sum += z;
  g.ground_height = h.points.empty() ? 0 : sum / double(h.points.size());
  return out;
}

/// The refraction line of the report, when the photo coordinates were corrected.
inline void print_refraction(std::ostream& os, const Georeference& g) {
  if (!g.refracted) return;
  const double K = resection::refraction_constant(g.camera_height, g.ground_height);
  os << fmt(tr("\nAtmospheric refraction: photo coordinates corrected (standard atmosphere; "
               "camera at %.1f m, ground at %.1f m on average, %s taken as heights above sea "
               "level: K = %.2f µrad; largest correction %.4f mm)\n"),
            g.camera_height, g.ground_height, g.crs.empty() ? tr("Z") : tr("the CRS's heights"),
            K * 1e6, g.largest_correction);
}

#ifdef RESECTION_HAVE_GEODESY

/// The attitude relative to the frame whose axes are B·(those of the local frame)
/// (geodesy.hpp: angles_relative_to()), and its covariance from that of the orientation
/// (conventions.hpp: propagate()).
struct Attitude {
  Eigen::Vector3d angles;  ///< ω φ κ [rad]
  Eigen::Matrix3d covariance;
  /// The orientation with these angles (the position left as `e`'s), for conventions.hpp.
  resection::ExteriorOrientation<double> orientation(
      const resection::ExteriorOrientation<double>& e) const {
    auto o = e;
    o.omega = angles(0), o.phi = angles(1), o.kappa = angles(2);
    return o;
  }
};

inline Attitude attitude_in(const resection::ExteriorOrientation<double>& e,
                            const resection::Matrix6<double>& cov, const Eigen::Matrix3d& B) {
  using resection::geodesy::angles_relative_to;
  const Eigen::Vector3d a0 = angles_relative_to(B, e.omega, e.phi, e.kappa);
  const Eigen::Matrix3d C =
      resection::propagate<3>(e, cov, [&](const resection::ExteriorOrientation<double>& x) {
        Eigen::Vector3d a = angles_relative_to(B, x.omega, x.phi, x.kappa) - a0;
        for (int i = 0; i < 3; ++i) a(i) = std::remainder(a(i), 2 * M_PI);  // across ±180°
        return Eigen::Vector3d(a0 + a);
      });
  return {a0, C};
}

/// What the report gives in the CRS: the projection centre with its covariance (CRS units),
/// its standard deviations along east, north, up [m], and the attitude relative to the local
/// level frame and to the map grid at the projection centre.
struct InCrs {
  Eigen::Vector3d centre;
  Eigen::Matrix3d covariance;  ///< of `centre`, in the CRS's units
  Eigen::Vector3d sd_enu;      ///< [m]
  Attitude level, grid;
  double convergence = 0;  ///< γ [rad]; NaN: no map grid (geocentric)
};

inline InCrs in_crs(const resection::geodesy::LocalFrame& f, const resection::Report<double>& r,
                    const resection::Matrix6<double>& cov) {
  InCrs c;
  const auto& e = r.estimate;
  c.centre = f.to_crs(e.position);
  const Eigen::Matrix3d J = f.jacobian_to_crs(e.position);
  const Eigen::Matrix3d P = cov.topLeftCorner<3, 3>();
  c.covariance = J * P * J.transpose();
  const Eigen::Matrix3d A = f.level_rotation(e.position);
  c.sd_enu = (A * P * A.transpose()).diagonal().cwiseSqrt();
  c.level = attitude_in(e, cov, A);
  c.convergence = f.convergence(e.position);
  const double g = std::isfinite(c.convergence) ? c.convergence : 0.0;
  Eigen::Matrix3d grid;  // level (e, n, u) → grid (east, north, up): a turn by γ about up
  grid << std::cos(g), -std::sin(g), 0, std::sin(g), std::cos(g), 0, 0, 0, 1;
  c.grid = attitude_in(e, cov, grid * A);
  return c;
}

/// The line above the text report of an image with `crs`: the frame its numbers are in.
inline void print_frame_note(std::ostream& os, const Georeference& g) {
  if (!g.frame) return;
  const auto& f = *g.frame;
  os << fmt(tr("Ground frame: the local east-north-up frame at latitude %.8f°, longitude %.8f°, "
               "ellipsoidal height %.3f m (the centroid of the control; crs %s): the "
               "approximation, the exterior orientation and the ground coordinates below are in "
               "it; the projection centre in the CRS is at the end\n\n"),
            f.origin()(0), f.origin()(1), f.origin()(2), g.crs.c_str());
}

/// The projection centre in the CRS, axis by axis (latitude and longitude also in d:m:s), with
/// its standard deviation along the axis [m].
inline void print_centre(std::ostream& os, const resection::geodesy::LocalFrame& f,
                         const InCrs& c) {
  os << tr("  Projection centre (σ along east, north, up [m])\n");
  for (int k = 0; k < 3; ++k) {
    const auto& axis = f.axes()[std::size_t(k)];
    // σ along the axis's direction; a geocentric axis's own
    const int enu = axis.direction == "east"    ? 0
                    : axis.direction == "north" ? 1
                    : axis.direction == "up"    ? 2
                                                : -1;
    const double sd = enu >= 0 ? c.sd_enu(enu) : std::sqrt(c.covariance(k, k));
    const std::string name = axis.name + " " + axis.abbrev;
    // decimals to 0.1 mm on the ground, whatever the unit (km, ftUS, grad, …)
    const bool angular = f.geographic_crs() && k < 2;
    const double step = angular ? 1e-4 / f.semi_major() : 1e-4;
    const int decimals = std::max(0, int(std::ceil(-std::log10(step / axis.to_si))));
    if (axis.unit == "degree")
      os << fmt("    %-26s %*.*f° = %s  ± %.4f m\n", name.c_str(), 6 + decimals, decimals,
                c.centre(k), dms(c.centre(k), 5).c_str(), sd);
    else
      os << fmt("    %-26s %*.*f %-6s ± %.4f m\n", name.c_str(), 9 + decimals, decimals,
                c.centre(k), axis.unit.c_str(), sd);
  }
}

/// The section of the text report for an image with `crs`: the CRS, its heights, the projection
/// centre, the attitude relative to the local level frame (and heading, pitch, roll) and to the
/// map grid.
inline void print_georeference(std::ostream& os, const resection::Report<double>& r,
                               const resection::Matrix6<double>& cov, const Georeference& g) {
  if (!g.frame) return;
  const auto& f = *g.frame;
  os << tr("\nIn the coordinate reference system\n");
  os << fmt(tr("  CRS            %s (crs %s%s%s)\n"), f.name().c_str(), g.crs.c_str(),
            g.heights.empty() ? "" : ", heights ", g.heights.c_str());
  os << fmt(tr("  heights        %s\n"), f.heights().c_str());
  if (!r.usable()) return;
  const InCrs c = in_crs(f, r, cov);
  print_centre(os, f, c);
  os << tr(
      "  Attitude relative to the local level frame at the projection centre (east, north, "
      "up along the ellipsoidal normal)\n");
  for (int k = 0; k < 3; ++k)
    print_adjusted_angle(os, 3 + k, c.level.angles(k), std::sqrt(c.level.covariance(k, k)), false);
  resection::Matrix6<double> level_cov = resection::Matrix6<double>::Zero();
  level_cov.bottomRightCorner<3, 3>() = c.level.covariance;
  print_heading_pitch_roll(os, c.level.orientation(r.estimate), level_cov,
                           tr("  Heading, pitch, roll relative to the same frame (as above: "
                              "forward = image +y, right = image +x, down = the viewing "
                              "direction)\n"));
  if (!std::isfinite(c.convergence) || f.geographic_crs()) return;  // no grid of its own
  os << fmt(tr("  Attitude relative to the map grid (grid east, grid north, up at the projection "
               "centre; meridian convergence γ = %.6f°, the azimuth of grid north from true "
               "north)\n"),
            resection::rad_to_deg(c.convergence));
  for (int k = 0; k < 3; ++k)
    print_adjusted_angle(os, 3 + k, c.grid.angles(k), std::sqrt(c.grid.covariance(k, k)), false);
}

/// The JSON of an image with `crs` (angles in degrees).
inline nlohmann::ordered_json georeference_json(const resection::Report<double>& r,
                                                const resection::Matrix6<double>& cov,
                                                const Georeference& g) {
  nlohmann::ordered_json j;
  const auto& f = *g.frame;
  j["crs"] = g.crs;
  if (!g.heights.empty()) j["heights_keyword"] = g.heights;
  j["name"] = f.name();
  j["heights"] = f.heights();
  j["local_frame_origin"] = {{"latitude_deg", f.origin()(0)},
                             {"longitude_deg", f.origin()(1)},
                             {"ellipsoidal_height_m", f.origin()(2)}};
  nlohmann::ordered_json axes = nlohmann::ordered_json::array();
  for (const auto& a : f.axes())
    axes.push_back({{"name", a.name}, {"abbreviation", a.abbrev}, {"unit", a.unit}});
  j["axes"] = axes;
  j["local_frame"] =
      "east-north-up at local_frame_origin: the frame of the adjustment, of \"eop\" and of the "
      "points' X Y Z";
  if (!r.usable()) return j;
  const InCrs c = in_crs(f, r, cov);
  auto matrix = [](const Eigen::Matrix3d& m, double scale) {
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    for (int i = 0; i < 3; ++i) rows.push_back({m(i, 0) * scale, m(i, 1) * scale, m(i, 2) * scale});
    return rows;
  };
  j["projection_centre"] = {c.centre(0), c.centre(1), c.centre(2)};
  j["projection_centre_covariance"] = matrix(c.covariance, 1);
  nlohmann::ordered_json units = nlohmann::ordered_json::array();
  for (const auto& a : f.axes()) units.push_back(a.unit);
  j["projection_centre_covariance_units"] = units;  // entry (i, j): unit i × unit j
  j["projection_centre_std_enu_m"] = {c.sd_enu(0), c.sd_enu(1), c.sd_enu(2)};
  const double deg = resection::rad_to_deg(1.0);
  auto attitude = [&](const Attitude& a, const char* frame) {
    return nlohmann::ordered_json{{"frame", frame},
                                  {"omega_deg", a.angles(0) * deg},
                                  {"phi_deg", a.angles(1) * deg},
                                  {"kappa_deg", a.angles(2) * deg},
                                  {"covariance_deg2", matrix(a.covariance, deg * deg)}};
  };
  j["attitude_level"] = attitude(
      c.level,
      "local level at the projection centre: east, north, up along the ellipsoidal normal");
  const auto h = resection::heading_pitch_roll(c.level.orientation(r.estimate));
  j["attitude_level"]["heading_pitch_roll_deg"] = {h.heading * deg, h.pitch * deg, h.roll * deg};
  if (std::isfinite(c.convergence) && !f.geographic_crs()) {
    j["meridian_convergence_deg"] = c.convergence * deg;
    j["attitude_grid"] =
        attitude(c.grid, "map grid at the projection centre: grid east, grid north, up");
  }
  return j;
}

#endif  // RESECTION_HAVE_GEODESY

}  // namespace resect
