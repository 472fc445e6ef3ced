#pragma once
/// \file geodesy.hpp
/// Ground control in a coordinate reference system (CRS), through PROJ: the target
/// `resection::geodesy` (the core library does not need PROJ).
///
/// The collinearity equations hold in a Cartesian frame, and neither a map projection (UTM
/// scales horizontal distances by 0.9996–1.0010, not heights) nor latitude and longitude is
/// one. LocalFrame takes the ground coordinates from their CRS into the local east-north-up
/// (topocentric) frame at the centroid of the control, through geocentric coordinates:
///
///   CRS (E, N, H or φ, λ, h …) → φ, λ, h (ellipsoidal; a geoid model applied to orthometric
///   heights) → X, Y, Z geocentric (+proj=cart) → e, n, u = R(φ0, λ0)·(X − O)
///
/// the first two by PROJ, the last the rigid rotation of the topocentric frame at the origin O
/// (what PROJ's +proj=topocentric computes; the tests compare the two). The adjustment runs in
/// (e, n, u) [m], and the results go back the same way. A LocalFrame owns its PROJ context: use
/// each from one thread at a time.

#include <proj.h>
#include <proj_experimental.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "detail/format.hpp"
#include "observation_file.hpp"
#include "rotation.hpp"

namespace resection::geodesy {

/// What the file says about its ground coordinates: `crs DEFINITION` and `heights …`.
struct CrsSpec {
  /// Anything proj_create() takes: "EPSG:31983", "EPSG:4979", "EPSG:31983+5773" (a compound
  /// CRS, horizontal + vertical), a PROJ string ("+proj=utm +zone=23 +south +ellps=GRS80
  /// +units=m +type=crs"), a WKT on one line.
  std::string definition;
  /// For a CRS without a height axis (EPSG:31983): "ellipsoidal" (the heights are above the
  /// CRS's ellipsoid), or a vertical CRS ("EPSG:5773", EGM96 heights: orthometric, a geoid
  /// model applied). Empty for a CRS with heights of its own (or geocentric).
  std::string heights;
};

/// The axes of a CRS as it orders them: for each, its name, abbreviation, direction and unit.
struct CrsAxis {
  std::string name;       ///< "Easting", "Geodetic latitude", "Gravity-related height", …
  std::string abbrev;     ///< "E", "Lat", "H", …
  std::string direction;  ///< "east", "north", "up", "geocentricX", …
  std::string unit;       ///< "metre", "degree", …
  double to_si = 1;       ///< the unit in metres or radians
};

/// Why a LocalFrame could not be made, or a coordinate not converted.
struct GeodesyError {
  std::string message;        ///< empty: none
  std::ptrdiff_t point = -1;  ///< the index of the point it concerns (−1: the CRS itself)
  bool ok() const { return message.empty(); }
};

namespace detail {

struct ContextDeleter {
  void operator()(PJ_CONTEXT* c) const { proj_context_destroy(c); }
};
struct PjDeleter {
  void operator()(PJ* p) const { proj_destroy(p); }
};
using Context = std::unique_ptr<PJ_CONTEXT, ContextDeleter>;
using Pj = std::unique_ptr<PJ, PjDeleter>;

using resection::detail::format_number;

/// The rotation from geocentric axes into east-north-up at geodetic latitude φ and longitude λ
/// [rad]: rows e = (−sλ, cλ, 0), n = (−sφcλ, −sφsλ, cφ), u = (cφcλ, cφsλ, sφ).
inline Eigen::Matrix3d enu_rotation(double lat, double lon) {
  const double sp = std::sin(lat), cp = std::cos(lat), sl = std::sin(lon), cl = std::cos(lon);
  Eigen::Matrix3d R;
  R << -sl, cl, 0, -sp * cl, -sp * sl, cp, cp * cl, cp * sl, sp;
  return R;
}

/// The axes of `crs` (a compound CRS: those of its horizontal, then its vertical part).
inline std::vector<CrsAxis> axes_of(PJ_CONTEXT* ctx, const PJ* crs) {
  std::vector<CrsAxis> axes;
  if (proj_get_type(crs) == PJ_TYPE_COMPOUND_CRS) {
    for (int k = 0; k < 2; ++k) {
      Pj sub(proj_crs_get_sub_crs(ctx, crs, k));
      if (!sub) break;
      for (auto& a : axes_of(ctx, sub.get())) axes.push_back(std::move(a));
    }
    return axes;
  }
  if (proj_get_type(crs) == PJ_TYPE_BOUND_CRS) {
    Pj base(proj_get_source_crs(ctx, crs));
    return base ? axes_of(ctx, base.get()) : axes;
  }
  Pj cs(proj_crs_get_coordinate_system(ctx, crs));
  if (!cs) return axes;
  const int count = proj_cs_get_axis_count(ctx, cs.get());
  for (int i = 0; i < count; ++i) {
    const char *name = nullptr, *abbrev = nullptr, *direction = nullptr, *unit = nullptr;
    double factor = 1;
    proj_cs_get_axis_info(ctx, cs.get(), i, &name, &abbrev, &direction, &factor, &unit, nullptr,
                          nullptr);
    axes.push_back({name ? name : "", abbrev ? abbrev : "", direction ? direction : "",
                    unit ? unit : "", factor});
  }
  return axes;
}

/// The index of the axis of direction `d` (−1: none).
inline int axis_index(const std::vector<CrsAxis>& axes, const char* d) {
  for (std::size_t i = 0; i < axes.size(); ++i)
    if (axes[i].direction == d) return int(i);
  return -1;
}

/// Whether `crs` is geographic (latitude, longitude): itself, the horizontal part of a compound
/// CRS, or the base of a bound CRS (a PROJ string with +towgs84).
inline bool is_geographic(PJ_CONTEXT* ctx, const PJ* crs) {
  const PJ_TYPE t = proj_get_type(crs);
  if (t == PJ_TYPE_GEOGRAPHIC_2D_CRS || t == PJ_TYPE_GEOGRAPHIC_3D_CRS) return true;
  Pj part(t == PJ_TYPE_COMPOUND_CRS ? proj_crs_get_sub_crs(ctx, crs, 0)
          : t == PJ_TYPE_BOUND_CRS  ? proj_get_source_crs(ctx, crs)
                                    : nullptr);
  return part && is_geographic(ctx, part.get());
}

/// The axis of grid north among the horizontal axes of a projected CRS, and its sign: the one
/// pointing north (+1) or south (−1, a south-oriented grid); of two pointing the same way (a
/// polar grid, whose axes point along meridians), the one named northing (or Y). −1: none.
inline int grid_north_axis(const std::vector<CrsAxis>& axes, double* sign) {
  const std::string& d0 = axes[0].direction;
  const std::string& d1 = axes[1].direction;
  auto northing = [&](const CrsAxis& a) {
    return a.name.find("orthing") != std::string::npos || a.abbrev == "N" || a.abbrev == "Y";
  };
  *sign = 1;
  if (d0 == d1) return northing(axes[1]) ? 1 : northing(axes[0]) ? 0 : -1;
  for (int k = 0; k < 2; ++k)
    if (axes[std::size_t(k)].direction == "north") return k;
  *sign = -1;
  for (int k = 0; k < 2; ++k)
    if (axes[std::size_t(k)].direction == "south") return k;
  return -1;
}

/// How far longitude `lon` lies outside [west, east] on the circle (an area may cross the
/// antimeridian: west > east) [deg]; 0 inside.
inline double longitude_outside(double lon, double west, double east) {
  auto wrap = [](double a) { return a - 360 * std::floor(a / 360); };  // into [0, 360)
  const double width = east - west >= 360 ? 360 : wrap(east - west);
  const double from_west = wrap(lon - west);
  if (from_west <= width) return 0;
  return std::min(from_west - width, 360 - from_west);
}

/// PROJ's message for the context's last error.
inline std::string proj_message(PJ_CONTEXT* ctx) {
  const char* m = proj_context_errno_string(ctx, proj_context_errno(ctx));
  return m ? m : "unknown error";
}

}  // namespace detail

/// The local east-north-up frame of a CRS's ground control, and the way there and back.
class LocalFrame {
 public:
  /// The frame of `spec` at the centroid of `points` (in the CRS, its axis order and units:
  /// degrees for latitude and longitude, metres otherwise), or the error: an unknown CRS, a CRS
  /// without heights, heights without a geoid model (its grid not installed: the file named),
  /// a point PROJ cannot convert or that lies outside the CRS's area of use.
  /// `check_area` false: the points' area is left to the caller (to_local_frame(), which
  /// first checks what the file's hemisphere letters say).
  static struct FrameResult make(const CrsSpec& spec, const std::vector<Eigen::Vector3d>& points,
                                 bool check_area = true);

  /// A point of the CRS into the local frame [m]; NaN when PROJ cannot convert it.
  Eigen::Vector3d to_local(const Eigen::Vector3d& crs) const {
    return local_of_geographic(geographic_of_crs(crs));
  }
  /// Latitude, longitude [degrees] and ellipsoidal height [m] of a CRS point (NaN when PROJ
  /// cannot convert it): the first half of to_local().
  Eigen::Vector3d geographic_of_crs(const Eigen::Vector3d& crs) const;
  /// The local point [m] of latitude, longitude [degrees], ellipsoidal height [m]: the second
  /// half of to_local().
  Eigen::Vector3d local_of_geographic(const Eigen::Vector3d& llh) const {
    return enu_of_geocentric(geocentric_of_geographic(llh));
  }
  /// A point of the local frame [m] into the CRS; NaN when PROJ cannot convert it.
  Eigen::Vector3d to_crs(const Eigen::Vector3d& local) const {
    return from_geographic(geographic(local));
  }
  /// Geodetic latitude, longitude [degrees] and ellipsoidal height [m] of a local point.
  Eigen::Vector3d geographic(const Eigen::Vector3d& local) const;
  /// ∂(CRS coordinates)/∂(local e, n, u), by central differences over ±1 m.
  Eigen::Matrix3d jacobian_to_crs(const Eigen::Vector3d& local) const;
  /// The rotation A from the local frame's axes into those of the local level frame (east,
  /// north, up along the ellipsoidal normal) at the point `local`: v_level = A·v_local.
  Eigen::Matrix3d level_rotation(const Eigen::Vector3d& local) const;
  /// The meridian convergence γ at `local` [rad]: the azimuth of grid north (the direction in
  /// which only the CRS's northing grows) from true north, clockwise (towards east); NaN for a
  /// CRS without a northing axis (geocentric). 0 for latitude and longitude.
  double convergence(const Eigen::Vector3d& local) const;

  const std::string& name() const { return name_; }  ///< the CRS's name ("SIRGAS 2000 / …")
  const std::vector<CrsAxis>& axes() const { return axes_; }  ///< the CRS's axes, in its order
  /// How the heights were taken: "ellipsoidal (the CRS's)", "ellipsoidal (`heights
  /// ellipsoidal`)", "orthometric, EGM96 height, geoid grid us_nga_egm96_15.tif", "geocentric".
  const std::string& heights() const { return heights_; }
  /// The frame's origin: latitude, longitude [degrees], ellipsoidal height [m].
  const Eigen::Vector3d& origin() const { return origin_geographic_; }
  bool geographic_crs() const { return angular_; }  ///< latitude and longitude
  double semi_major() const { return a_; }          ///< of the datum's ellipsoid [m]
  /// The index of the CRS's height axis (−1: none, geocentric).
  int height_axis() const { return detail::axis_index(axes_, "up"); }

  /// Why the CRS point `crs` is no point of this CRS, if it is not: PROJ cannot convert it, or
  /// it lies more than 1° outside the CRS's area of use (a survey often runs a little past a
  /// zone's edge; farther, the CRS or the zone is wrong, or the columns are swapped).
  std::string outside(const Eigen::Vector3d& crs) const {
    return outside_at(geographic_of_crs(crs));
  }
  /// outside() of a point given by latitude, longitude [degrees] and ellipsoidal height [m].
  std::string outside_at(const Eigen::Vector3d& llh) const;
  /// The height of a local point as the CRS gives it (its height axis: orthometric in a
  /// compound CRS, else ellipsoidal); the ellipsoidal height for a geocentric CRS [m].
  double height(const Eigen::Vector3d& local) const {
    const int k = height_axis();
    return k >= 0 ? to_crs(local)(k) : geographic(local).z();
  }

  /// Geocentric X, Y, Z [m] of a CRS point (NaN when PROJ cannot convert it).
  Eigen::Vector3d geocentric(const Eigen::Vector3d& crs) const {
    return geocentric_of_geographic(geographic_of_crs(crs));
  }
  /// Geocentric X, Y, Z [m] of latitude, longitude [degrees] and ellipsoidal height [m].
  Eigen::Vector3d geocentric_of_geographic(const Eigen::Vector3d& llh) const;
  /// Local e, n, u [m] of a geocentric point.
  Eigen::Vector3d enu_of_geocentric(const Eigen::Vector3d& xyz) const {
    return R_ * (xyz - origin_);
  }

 private:
  LocalFrame() = default;
  GeodesyError open(const CrsSpec& spec);
  GeodesyError choose_operation(PJ* source, bool vertical);
  /// The area of use of `crs` (a compound or bound CRS without one: its horizontal part's);
  /// the whole earth when PROJ has none.
  void read_area(const PJ* crs);

  Eigen::Vector3d from_geographic(const Eigen::Vector3d& llh) const;
  /// (latitude, longitude [deg], h) of the operation's geographic output, in its axis order.
  Eigen::Vector3d llh_of(const PJ_COORD& c) const;
  PJ_COORD coord_of_llh(const Eigen::Vector3d& llh) const;

  detail::Context ctx_;
  detail::Pj to_geographic_;  ///< the CRS → geographic 3D of its datum (ellipsoidal h)
  detail::Pj cart_;           ///< geographic 3D (degrees) → geocentric
  std::vector<CrsAxis> axes_;
  std::vector<CrsAxis> geographic_axes_;
  std::string name_, heights_;
  bool angular_ = false;
  double a_ = 0;  ///< the ellipsoid's semi-major axis [m]
  double west_ = -180, south_ = -90, east_ = 180, north_ = 90;  ///< area of use [deg]
  std::string area_name_;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();  ///< geocentric [m]
  Eigen::Vector3d origin_geographic_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_ = Eigen::Matrix3d::Identity();  ///< geocentric → local e, n, u
};

// ---- Implementation

inline GeodesyError LocalFrame::open(const CrsSpec& spec) {
  PJ_CONTEXT* ctx = ctx_.get();
  detail::Pj crs(proj_create(ctx, spec.definition.c_str()));
  if (!crs || proj_is_crs(crs.get()) == 0)
    return {
        "`" + spec.definition + "` is not a coordinate reference system PROJ knows" +
        (crs ? std::string(" (it names another kind of object)")
         : spec.definition.find('+') != std::string::npos && spec.definition.rfind("EPSG:", 0) == 0
             ? std::string(" (a compound CRS is a 2D horizontal CRS and a vertical one, "
                           "EPSG:31983+5773 or EPSG:4674+5773; or give the vertical CRS "
                           "in `heights`)")
             : std::string()) +
        ": give an EPSG code (crs EPSG:31983), a PROJ string or a WKT"};
  read_area(crs.get());  // the horizontal CRS's (a compound CRS made here has none)
  const PJ_TYPE type = proj_get_type(crs.get());
  if (type == PJ_TYPE_VERTICAL_CRS || type == PJ_TYPE_ENGINEERING_CRS ||
      type == PJ_TYPE_TEMPORAL_CRS)
    return {"`" + spec.definition +
            "` is not a horizontal CRS (a vertical, engineering or "
            "temporal one): name the horizontal CRS, with the vertical one in `heights`"};
  name_ = proj_get_name(crs.get()) ? proj_get_name(crs.get()) : spec.definition;
  std::vector<CrsAxis> axes = detail::axes_of(ctx, crs.get());
  const bool geocentric = type == PJ_TYPE_GEOCENTRIC_CRS;
  bool vertical = type == PJ_TYPE_COMPOUND_CRS;
  if (axes.size() == 2) {
    if (spec.heights.empty())
      return {"`" + spec.definition + "` (" + name_ +
              ") has no height axis: say how the heights are given, `heights ellipsoidal` "
              "(above its ellipsoid) or `heights VERTICAL_CRS` (orthometric: heights EPSG:5773 "
              "for EGM96)"};
    if (spec.heights == "ellipsoidal") {
      crs.reset(proj_crs_promote_to_3D(ctx, nullptr, crs.get()));
      heights_ = "ellipsoidal (`heights ellipsoidal`)";
    } else {
      detail::Pj v(proj_create(ctx, spec.heights.c_str()));
      if (!v || proj_get_type(v.get()) != PJ_TYPE_VERTICAL_CRS)
        return {"`heights " + spec.heights +
                "`: not a vertical CRS PROJ knows: say `heights ellipsoidal`, or name a "
                "vertical CRS (EPSG:5773, EGM96 height)"};
      crs.reset(proj_create_compound_crs(ctx, nullptr, crs.get(), v.get()));
      vertical = true;
    }
    if (!crs) return {"`" + spec.definition + "`: " + detail::proj_message(ctx)};
    axes = detail::axes_of(ctx, crs.get());
  } else if (!spec.heights.empty()) {
    return {"`" + spec.definition + "` (" + name_ +
            ") has heights of its own: drop the `heights` line"};
  }
  if (axes.size() != 3) return {"`" + spec.definition + "`: a CRS of 3 axes is needed"};
  axes_ = axes;
  angular_ = detail::is_geographic(ctx, crs.get());
  if (heights_.empty())
    heights_ = geocentric ? "geocentric" : vertical ? "" : "ellipsoidal (the CRS's)";
  return choose_operation(crs.get(), vertical);
}

inline void LocalFrame::read_area(const PJ* crs) {
  PJ_CONTEXT* ctx = ctx_.get();
  double w = 0, s = 0, e = 0, n = 0;
  const char* area = nullptr;
  if (proj_get_area_of_use(ctx, crs, &w, &s, &e, &n, &area) != 0 && w > -1000) {
    west_ = w, south_ = s, east_ = e, north_ = n, area_name_ = area ? area : "";
    return;
  }
  // a compound CRS without an area of its own: its horizontal part's
  const PJ_TYPE type = proj_get_type(crs);
  detail::Pj part(type == PJ_TYPE_COMPOUND_CRS ? proj_crs_get_sub_crs(ctx, crs, 0)
                  : type == PJ_TYPE_BOUND_CRS  ? proj_get_source_crs(ctx, crs)
                                               : nullptr);
  if (part) read_area(part.get());
}

/// The operation from `source` to the geographic 3D CRS of its datum: PROJ's best, whether or
/// not its grids are installed, so that a missing geoid grid is an error naming the file
/// rather than a silent fallback to heights taken as ellipsoidal.
inline GeodesyError LocalFrame::choose_operation(PJ* source, bool vertical) {
  PJ_CONTEXT* ctx = ctx_.get();
  detail::Pj geodetic(proj_crs_get_geodetic_crs(ctx, source));
  if (!geodetic) return {"`" + name_ + "`: no geodetic CRS (" + detail::proj_message(ctx) + ")"};
  detail::Pj target(proj_get_type(geodetic.get()) == PJ_TYPE_GEOCENTRIC_CRS
                        ? nullptr
                        : proj_crs_promote_to_3D(ctx, nullptr, geodetic.get()));
  if (!target) {  // a geocentric CRS: the geographic 3D CRS of its datum
    detail::Pj datum(proj_crs_get_datum_forced(ctx, geodetic.get()));
    detail::Pj cs(proj_create_ellipsoidal_3D_cs(ctx, PJ_ELLPS3D_LATITUDE_LONGITUDE_HEIGHT, "degree",
                                                deg_to_rad(1.0), "metre", 1.0));
    target.reset(datum && cs ? proj_create_geographic_crs_from_datum(ctx, "geographic 3D",
                                                                     datum.get(), cs.get())
                             : nullptr);
  }
  if (!target) return {"`" + name_ + "`: " + detail::proj_message(ctx)};
  geographic_axes_ = detail::axes_of(ctx, target.get());
  PJ_OPERATION_FACTORY_CONTEXT* factory = proj_create_operation_factory_context(ctx, nullptr);
  proj_operation_factory_context_set_grid_availability_use(ctx, factory,
                                                           PROJ_GRID_AVAILABILITY_IGNORED);
  proj_operation_factory_context_set_spatial_criterion(ctx, factory,
                                                       PROJ_SPATIAL_CRITERION_PARTIAL_INTERSECTION);
  PJ_OBJ_LIST* ops = proj_create_operations(ctx, source, target.get(), factory);
  proj_operation_factory_context_destroy(factory);
  detail::Pj op(ops && proj_list_get_count(ops) > 0 ? proj_list_get(ctx, ops, 0) : nullptr);
  proj_list_destroy(ops);
  if (!op) return {"`" + name_ + "`: PROJ finds no way to geographic coordinates"};
  const int grids = proj_coordoperation_get_grid_used_count(ctx, op.get());
  std::string used;
  for (int i = 0; i < grids; ++i) {
    const char *short_name = nullptr, *full_name = nullptr, *url = nullptr;
    int available = 0;
    proj_coordoperation_get_grid_used(ctx, op.get(), i, &short_name, &full_name, nullptr, &url,
                                      nullptr, nullptr, &available);
    const std::string grid = short_name ? short_name : "?";
    const std::string file = full_name ? full_name : "";
    if (available == 0)
      return {"`" + name_ + "`: the heights need the geoid grid " + grid +
              ", which is not installed in PROJ's data directory (" +
              (url && *url ? std::string("from ") + url + "; " : std::string()) +
              "projsync --file " + grid +
              "): install it, or say `heights ellipsoidal` if the heights are above the "
              "ellipsoid"};
    // the file PROJ opens (an older name of the grid, perhaps: egm96_15.gtx)
    used +=
        (used.empty() ? "" : ", ") + grid +
        (file.empty() || file.find(grid) != std::string::npos ? "" : " (the file " + file + ")");
  }
  if (vertical && proj_coordoperation_has_ballpark_transformation(ctx, op.get()) != 0)
    return {"`" + name_ +
            "`: PROJ knows no geoid model between these heights and the ellipsoid (its only "
            "way takes orthometric heights as ellipsoidal): name another vertical CRS, or say "
            "`heights ellipsoidal` if the heights are above the ellipsoid"};
  if (vertical) {
    heights_ = "orthometric, converted to ellipsoidal" +
               (used.empty() ? std::string(" by PROJ") : " with the geoid grid " + used);
  }
  to_geographic_ = std::move(op);
  // geographic 3D (lat, lon in degrees, h) → geocentric on the datum's ellipsoid
  detail::Pj ellipsoid(proj_get_ellipsoid(ctx, target.get()));
  double a = 0, b = 0, rf = 0;
  int computed = 0;
  if (!ellipsoid ||
      proj_ellipsoid_get_parameters(ctx, ellipsoid.get(), &a, &b, &computed, &rf) == 0)
    return {"`" + name_ + "`: no ellipsoid"};
  a_ = a;
  // every digit of the datum's ellipsoid (rf = 298.257223563 is not 298.2572236)
  char shape[96];
  if (rf > 0)
    std::snprintf(shape, sizeof shape, " +a=%.17g +rf=%.17g", a, rf);
  else
    std::snprintf(shape, sizeof shape, " +R=%.17g", a);
  cart_.reset(proj_create(ctx, (std::string("+proj=pipeline +step +proj=unitconvert +xy_in=deg "
                                            "+xy_out=rad +step +proj=cart") +
                                shape)
                                   .c_str()));
  if (!cart_) return {"`" + name_ + "`: " + detail::proj_message(ctx)};
  return {};
}

inline Eigen::Vector3d LocalFrame::llh_of(const PJ_COORD& c) const {
  const int lat = detail::axis_index(geographic_axes_, "north");
  const int lon = detail::axis_index(geographic_axes_, "east");
  return {rad_to_deg(c.v[lat] * geographic_axes_[std::size_t(lat)].to_si),
          rad_to_deg(c.v[lon] * geographic_axes_[std::size_t(lon)].to_si), c.v[2]};
}

inline PJ_COORD LocalFrame::coord_of_llh(const Eigen::Vector3d& llh) const {
  const int lat = detail::axis_index(geographic_axes_, "north");
  const int lon = detail::axis_index(geographic_axes_, "east");
  PJ_COORD c = proj_coord(0, 0, llh.z(), 0);
  c.v[lat] = deg_to_rad(llh.x()) / geographic_axes_[std::size_t(lat)].to_si;
  c.v[lon] = deg_to_rad(llh.y()) / geographic_axes_[std::size_t(lon)].to_si;
  return c;
}

inline Eigen::Vector3d LocalFrame::geographic_of_crs(const Eigen::Vector3d& crs) const {
  proj_errno_reset(to_geographic_.get());
  const PJ_COORD g =
      proj_trans(to_geographic_.get(), PJ_FWD, proj_coord(crs.x(), crs.y(), crs.z(), 0));
  if (g.v[0] == HUGE_VAL || !std::isfinite(g.v[0]) || !std::isfinite(g.v[2]))
    return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  return llh_of(g);
}

inline Eigen::Vector3d LocalFrame::geocentric_of_geographic(const Eigen::Vector3d& llh) const {
  const PJ_COORD x = proj_trans(cart_.get(), PJ_FWD, proj_coord(llh.y(), llh.x(), llh.z(), 0));
  if (!llh.allFinite() || x.v[0] == HUGE_VAL)
    return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  return {x.v[0], x.v[1], x.v[2]};
}

inline Eigen::Vector3d LocalFrame::geographic(const Eigen::Vector3d& local) const {
  const Eigen::Vector3d xyz = origin_ + R_.transpose() * local;
  const PJ_COORD g = proj_trans(cart_.get(), PJ_INV, proj_coord(xyz.x(), xyz.y(), xyz.z(), 0));
  if (g.v[0] == HUGE_VAL)
    return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  return {g.v[1], g.v[0], g.v[2]};
}

inline Eigen::Vector3d LocalFrame::from_geographic(const Eigen::Vector3d& llh) const {
  const PJ_COORD c = proj_trans(to_geographic_.get(), PJ_INV, coord_of_llh(llh));
  if (c.v[0] == HUGE_VAL || !std::isfinite(c.v[0]))
    return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  return {c.v[0], c.v[1], c.v[2]};
}

inline Eigen::Matrix3d LocalFrame::jacobian_to_crs(const Eigen::Vector3d& local) const {
  Eigen::Matrix3d J;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d(k) = 1.0;
    J.col(k) = (to_crs(local + d) - to_crs(local - d)) / 2.0;
  }
  return J;
}

inline Eigen::Matrix3d LocalFrame::level_rotation(const Eigen::Vector3d& local) const {
  const Eigen::Vector3d llh = geographic(local);
  return detail::enu_rotation(deg_to_rad(llh.x()), deg_to_rad(llh.y())) * R_.transpose();
}

inline double LocalFrame::convergence(const Eigen::Vector3d& local) const {
  if (angular_) return 0;
  double sign = 1;
  const int north = detail::grid_north_axis(axes_, &sign);
  if (north < 0 || axes_[0].direction.rfind("geocentric", 0) == 0)
    return std::numeric_limits<double>::quiet_NaN();
  Eigen::Vector3d step = Eigen::Vector3d::Zero();
  step(north) = sign / axes_[std::size_t(north)].to_si;  // 1 m towards grid north
  const Eigen::Vector3d p = to_crs(local);
  const Eigen::Vector3d d = level_rotation(local) * (to_local(p + step) - to_local(p - step));
  return std::atan2(d.x(), d.y());
}

inline std::string LocalFrame::outside_at(const Eigen::Vector3d& llh) const {
  if (!llh.allFinite()) return "PROJ cannot convert it from `" + name_ + "`";
  constexpr double margin = 1.0;  // [deg]
  const double lat = llh.x(), lon = llh.y();
  const bool lon_in = detail::longitude_outside(lon, west_, east_) <= margin;
  if (lon_in && lat >= south_ - margin && lat <= north_ + margin) return {};
  return "it lies at latitude " + detail::format_number(lat, "%.10g") + "°, longitude " +
         detail::format_number(lon, "%.10g") + "°, more than 1° outside the area of use of `" +
         name_ + "` (" + area_name_ + ": latitude " + detail::format_number(south_, "%.10g") +
         "° to " + detail::format_number(north_, "%.10g") + "°, longitude " +
         detail::format_number(west_, "%.10g") + "° to " + detail::format_number(east_, "%.10g") +
         "°): the wrong CRS or zone, or coordinates in the wrong columns?";
}

/// ω φ κ [rad] of an orientation (ω φ κ relative to the current frame) relative to a frame
/// whose axes are B·(the current ones), v_new = B·v: M_new = M·Bᵀ (rotation.hpp's M).
inline Eigen::Vector3d angles_relative_to(const Eigen::Matrix3d& B, double omega, double phi,
                                          double kappa) {
  Eigen::Vector3d a;
  angles_from_rotation(Eigen::Matrix3d(rotation_matrix(omega, phi, kappa) * B.transpose()), a(0),
                       a(1), a(2));
  return a;
}

/// A LocalFrame, or why there is none.
struct FrameResult {
  std::unique_ptr<LocalFrame> frame;
  GeodesyError error;
};

inline FrameResult LocalFrame::make(const CrsSpec& spec, const std::vector<Eigen::Vector3d>& points,
                                    bool check_area) {
  std::unique_ptr<LocalFrame> f(new LocalFrame());
  f->ctx_.reset(proj_context_create());
  proj_log_level(f->ctx_.get(), PJ_LOG_NONE);
  proj_context_set_enable_network(f->ctx_.get(), 0);
  GeodesyError e = f->open(spec);
  if (!e.ok()) return {nullptr, std::move(e)};
  // The origin: the centroid of the control in geocentric coordinates (one pass: each point
  // converted once, and checked against the area of use on the way).
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d llh = f->geographic_of_crs(points[i]);
    const Eigen::Vector3d x = f->geocentric_of_geographic(llh);
    if (!x.allFinite())
      return {nullptr, {"PROJ cannot convert it from `" + f->name_ + "`", std::ptrdiff_t(i)}};
    if (std::string why = check_area ? f->outside_at(llh) : std::string(); !why.empty())
      return {nullptr, {std::move(why), std::ptrdiff_t(i)}};
    sum += x;
  }
  if (points.empty()) return {nullptr, {"no points to place the local frame at", -1}};
  f->origin_ = sum / double(points.size());
  const PJ_COORD g = proj_trans(f->cart_.get(), PJ_INV,
                                proj_coord(f->origin_.x(), f->origin_.y(), f->origin_.z(), 0));
  f->origin_geographic_ << g.v[1], g.v[0], g.v[2];
  f->R_ = detail::enu_rotation(deg_to_rad(g.v[1]), deg_to_rad(g.v[0]));
  return {std::move(f), GeodesyError{}};
}

/// A file's images in their local frame: the frame, or the error (naming the line).
struct LocalData {
  std::unique_ptr<LocalFrame> frame;
  ReadError error;
  bool ok() const { return error.kind == ReadError::Kind::none; }
};

namespace detail {

/// ω φ κ relative to the local level frame at the camera (east, north, up) → relative to
/// `frame`: angles_relative_to() with B = A⁻¹, A = level_rotation(X0) (v_level = A·v_local).
inline void angles_into_frame(const LocalFrame& frame, const Eigen::Vector3d& position,
                              double& omega, double& phi, double& kappa) {
  const Eigen::Vector3d a =
      angles_relative_to(frame.level_rotation(position).transpose(), omega, phi, kappa);
  omega = a(0), phi = a(1), kappa = a(2);
}

/// Why d:m:s cannot be read in `frame`'s CRS: it is not geographic, or not in degrees.
inline std::string dms_misfit(const LocalFrame& frame, const GroundCrs& crs) {
  if (crs.dms_line == 0) return {};
  if (!frame.geographic_crs())
    return crs.dms_what + ": a latitude or longitude in d:m:s, but `" + frame.name() +
           "` is not a geographic CRS";
  if (frame.axes()[0].unit.find("degree") == std::string::npos)
    return crs.dms_what + ": a latitude or longitude in d:m:s, but `" + frame.name() +
           "` counts them in " + frame.axes()[0].unit + ", not degrees";
  return {};
}

/// Why the hemisphere letters of ground coordinate k (0, 1) contradict the CRS's axis k: an N
/// or S where the CRS has its longitude, an E or W where its latitude (swapped columns).
inline std::string letter_misfit(const LocalFrame& frame, const GroundCrs& crs, int k) {
  const char kind = crs.hemisphere[std::size_t(k)];
  if (kind == 0 || !frame.geographic_crs()) return {};
  const CrsAxis& axis = frame.axes()[std::size_t(k)];
  const bool latitude = axis.direction == "north" || axis.direction == "south";
  if (latitude == (kind == 'N')) return {};
  return crs.hemisphere_what[std::size_t(k)] + ": the " + (k == 0 ? "first" : "second") +
         " ground coordinate is a " + (kind == 'N' ? "latitude (N, S)" : "longitude (E, W)") +
         ", but `" + frame.name() + "` has its " + axis.name +
         " there: X Y Z are the CRS's axes in its order (are the columns swapped?)";
}

/// Why a ground point (latitude, longitude [deg], ellipsoidal h [m]) of `frame`'s CRS is not on
/// the ground: an ellipsoidal height beyond
/// [−1000 m, 10 000 m] (the Dead Sea's shore and the highest summits, with their geoid): the
/// coordinates are not of this CRS, or not of this planet's surface.
inline std::string off_the_ground(const LocalFrame& frame, const Eigen::Vector3d& llh) {
  const double h = llh.z();
  if (h >= -1000 && h <= 10000) return {};
  return "its ellipsoidal height would be " + detail::format_number(h, "%.10g") +
         " m, far from the ground: the coordinates are not of `" + frame.name() +
         "` (another CRS, or the heights in another unit?)";
}

/// A file's prior in the local frame: the position converted (all of X0 Y0 Z0 or none), the
/// angles from the local level frame at the camera (at the prior's position, else `at`, else
/// the frame's origin); the message of an error.
inline std::string prior_into_frame(const LocalFrame& frame, const Eigen::Vector3d* at,
                                    Vector6<double>& prior) {
  const auto known = prior.array().isFinite();
  if ((known.head<3>().any() && !known.head<3>().all()) ||
      (known.tail<3>().any() && !known.tail<3>().all()))
    return "`prior` with `crs`: give all of X0 Y0 Z0 (or none), and all of omega phi kappa (or "
           "none): the CRS's axes are not those of the local frame";
  if (known.head<3>().all()) {
    if (std::string why = frame.outside(prior.head<3>()); !why.empty()) return "`prior`: " + why;
    prior.head<3>() = frame.to_local(prior.head<3>());
  }
  if (known.tail<3>().all()) {
    const Eigen::Vector3d where = known.head<3>().all() ? Eigen::Vector3d(prior.head<3>())
                                  : at != nullptr       ? *at
                                                        : Eigen::Vector3d::Zero();
    angles_into_frame(frame, where, prior(3), prior(4), prior(5));
  }
  return {};
}

}  // namespace detail

/// Converts `data` (read from `file`, with a `crs`) into the local frame of its control: the
/// ground coordinates of every control, check and off point, and the position of `approx`
/// and `prior` (a prior's standard deviations are along east, north, up [m]); the angles of
/// `approx` and `prior`, relative to the local level frame at the camera, become relative to
/// the local frame. problem.crs is cleared. Without a `crs`: nothing to do, no frame.
inline LocalData to_local_frame(ObservationFile& data, const std::string& file) {
  LocalData out;
  if (data.crs.definition.empty()) return out;
  auto fail = [&](int line, std::string message) {
    out.frame.reset();
    out.error = ReadError{ReadError::Kind::parse, file, line, std::move(message)};
    return std::move(out);
  };
  Problem<double>& pb = data.problem;
  if (pb.points.empty())  // the caller's arrays (Problem::arrays) are theirs: not rewritten
    return fail(data.crs.line,
                "to_local_frame() converts the control points of records "
                "(Problem::points), and there are none");
  std::vector<Eigen::Vector3d> ground;
  for (const auto& p : pb.points) ground.push_back(p.ground);
  FrameResult made = LocalFrame::make({data.crs.definition, data.crs.heights}, ground, false);
  if (!made.frame) {
    const bool at_point = made.error.point >= 0;
    const auto& p = at_point ? pb.points[std::size_t(made.error.point)] : pb.points.front();
    const int line =
        at_point ? p.line
        : data.crs.heights_line != 0 && made.error.message.find("height") != std::string::npos
            ? data.crs.heights_line
            : data.crs.line;
    return fail(line, at_point ? "point " + p.id + ": " + made.error.message : made.error.message);
  }
  out.frame = std::move(made.frame);
  const LocalFrame& frame = *out.frame;
  if (std::string why = detail::dms_misfit(frame, data.crs); !why.empty())
    return fail(data.crs.dms_line, why);
  for (int k = 0; k < 2; ++k)
    if (std::string why = detail::letter_misfit(frame, data.crs, k); !why.empty())
      return fail(data.crs.hemisphere_line[k], why);
  for (auto* list : {&pb.points, &pb.check_points, &data.off_points})
    for (auto& p : *list) {  // each point converted once: into φ λ h, checked, then local
      const Eigen::Vector3d llh = frame.geographic_of_crs(p.ground);
      std::string why = frame.outside_at(llh);
      if (why.empty()) why = detail::off_the_ground(frame, llh);
      if (!why.empty()) return fail(p.line, "point " + p.id + ": " + why);
      p.ground = frame.local_of_geographic(llh);
    }
  if (data.approximation) {
    auto& a = *data.approximation;
    if (std::string why = frame.outside(a.position); !why.empty())
      return fail(data.crs.approx_line, "`approx`: " + why);
    a.position = frame.to_local(a.position);
    detail::angles_into_frame(frame, a.position, a.omega, a.phi, a.kappa);
  }
  const Eigen::Vector3d* at = data.approximation ? &data.approximation->position : nullptr;
  if (std::string why = detail::prior_into_frame(frame, at, pb.prior); !why.empty())
    return fail(data.crs.prior_line, why);
  pb.crs.clear();
  return out;
}

}  // namespace resection::geodesy
