#pragma once
/// \file observations.hpp
/// The problem a resection solves: the camera's interior orientation, the weights of the photo
/// coordinates, and one vector of control-point records (never parallel vectors); optionally
/// weighted ground coordinates, check points, priors on the exterior orientation, fixed
/// parameters and interior-orientation parameters to estimate (self-calibration).

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "collinearity.hpp"
#include "orientation.hpp"
#include "point_arrays.hpp"

namespace resection {

/// One control point: its observed photo coordinates and its ground coordinates ((x, y)
/// observed; (X, Y, Z) fixed and error-free, or observed too with a weight).
template <typename Scalar = double>
struct ControlPoint {
  std::string id;                                    ///< the point's name, unique in a problem
  Vector2<Scalar> image = Vector2<Scalar>::Zero();   ///< observed x, y [mm], image frame
  Vector3<Scalar> ground = Vector3<Scalar>::Zero();  ///< X, Y, Z [m], ground frame
  int line = 0;  ///< line of the observation file it came from; 0 when not read from a file
  /// Factor on the point's weight matrix, P_i = weight·σ0²·Σ⁻¹ (> 0; 1: the a-priori weight;
  /// robust estimation lowers it).
  Scalar weight = Scalar(1);
  /// Std devs σx, σy of this point's photo coordinates [mm]; NaN: Problem::image_sigma.
  Vector2<Scalar> sigma = Vector2<Scalar>::Constant(std::numeric_limits<Scalar>::quiet_NaN());
  /// Correlation ρxy of its photo coordinates, |ρ| < 1: Σ = [σx², ρσxσy; ρσxσy, σy²].
  Scalar rho = Scalar(0);
  /// Std devs σX, σY, σZ of its ground coordinates [m] (0: that coordinate fixed, error-free);
  /// NaN: Problem::ground_sigma.
  Vector3<Scalar> ground_sigma =
      Vector3<Scalar>::Constant(std::numeric_limits<Scalar>::quiet_NaN());
};

/// A space-resection problem. Its control points are either records (`points`: a name, a
/// line, per-point σ, as a file gives them) or views of the caller's arrays (`arrays`: read in
/// place, nothing copied), never both.
template <typename Scalar = double>
struct Problem {
  InteriorOrientation<Scalar> interior;      ///< f, x0, y0 [mm]
  std::vector<ControlPoint<Scalar>> points;  ///< in input order
  /// The control points as the caller's arrays (point_arrays.hpp), used when `points` is
  /// empty; they must outlive every call that reads this problem. The screening
  /// (outliers.hpp), simulate() and the check points take records: the screening copies the
  /// arrays into records first.
  PointArrays<Scalar> arrays;
  /// A-priori standard deviations (σx, σy) [mm] of every photo coordinate; the weight matrix of
  /// a point is P = σ0²·diag(σx², σy²)⁻¹ with σ0 = 1.
  Vector2<Scalar> image_sigma = Vector2<Scalar>::Ones();
  /// False when no σ was given: unit weights (σx = σy = 1 mm), and the precision is relative
  /// (only σ̂0²·N⁻¹ is meaningful).
  bool sigma_given = false;
  /// Std devs σX, σY, σZ [m] of the ground coordinates of every point without its own; 0 (the
  /// default): fixed and error-free. A coordinate with σ > 0 is a parameter
  /// with a pseudo-observation (Gauss–Markov with observed unknowns).
  Vector3<Scalar> ground_sigma = Vector3<Scalar>::Zero();
  /// Check points: not used in the adjustment; the report compares their photo coordinates with
  /// the ones projected from the adjusted orientation.
  std::vector<ControlPoint<Scalar>> check_points;
  /// Priors (GNSS/IMU) on X0 Y0 Z0 [m] (ground frame) and ω φ κ [rad], as pseudo-observations
  /// with std devs prior_sigma [m, rad]; NaN in either: no prior on that parameter.
  Vector6<Scalar> prior = Vector6<Scalar>::Constant(std::numeric_limits<Scalar>::quiet_NaN());
  Vector6<Scalar> prior_sigma = Vector6<Scalar>::Constant(std::numeric_limits<Scalar>::quiet_NaN());
  /// Exterior-orientation parameters (EopIndex) held at the approximation.
  std::array<bool, kNumEop> fixed = {};
  /// Interior-orientation parameters (IopIndex) estimated with the exterior orientation
  /// (self-calibration); the others are held at `interior`.
  std::array<bool, kNumIop> estimate = {};
  /// The coordinate reference system the ground coordinates are in, when it is not a
  /// Cartesian frame (an observation file's `crs`); empty: Cartesian. The solver refuses a
  /// problem with one: geodesy.hpp's to_local_frame() converts it into the local frame first.
  std::string crs;
};

/// A control point in another scalar type.
template <typename Other, typename Scalar>
ControlPoint<Other> cast_point(const ControlPoint<Scalar>& p) {
  ControlPoint<Other> o;
  o.id = p.id;
  o.image = p.image.template cast<Other>();
  o.ground = p.ground.template cast<Other>();
  o.line = p.line;
  o.weight = Other(p.weight);
  o.sigma = p.sigma.template cast<Other>();
  o.rho = Other(p.rho);
  o.ground_sigma = p.ground_sigma.template cast<Other>();
  return o;
}

namespace detail {

/// The values of the optional point arrays a problem leaves empty (PointArrays).
template <typename Scalar>
struct ArrayDefaults {
  static inline const Scalar nan[3] = {std::numeric_limits<Scalar>::quiet_NaN(),
                                       std::numeric_limits<Scalar>::quiet_NaN(),
                                       std::numeric_limits<Scalar>::quiet_NaN()};
  static inline const Scalar zero = Scalar(0);
  static inline const Scalar one = Scalar(1);
  static inline const int no_line = 0;
};

/// The records as arrays: each field of every ControlPoint read in place, with a row stride of
/// sizeof(ControlPoint).
template <typename Scalar>
PointArrays<Scalar> record_arrays(const std::vector<ControlPoint<Scalar>>& points) {
  PointArrays<Scalar> a;
  if (points.empty()) return a;
  const std::size_t n = points.size();
  const auto s = std::ptrdiff_t(sizeof(ControlPoint<Scalar>));
  const ControlPoint<Scalar>& p = points.front();
  a.image = StridedRows<Scalar, 2>(p.image.data(), n, s);
  a.ground = StridedRows<Scalar, 3>(p.ground.data(), n, s);
  a.sigma = StridedRows<Scalar, 2>(p.sigma.data(), n, s);
  a.rho = StridedRows<Scalar, 1>(&p.rho, n, s);
  a.weight = StridedRows<Scalar, 1>(&p.weight, n, s);
  a.ground_sigma = StridedRows<Scalar, 3>(p.ground_sigma.data(), n, s);
  a.id = StridedRows<std::string, 1>(&p.id, n, s);
  a.line = StridedRows<int, 1>(&p.line, n, s);
  return a;
}

/// What is wrong with Problem::arrays, if anything: arrays beside records, or the first array
/// (in PointArrays order) with null data, without its K columns, or without one row per point
/// (`image` and `ground` required, the others optional). O(1); arrays_ok() and
/// arrays_shape_error() both read it.
struct ArraysFault {
  enum class Kind { none, both, null_data, columns, rows } kind = Kind::none;
  int array = -1;  ///< 0 image, 1 ground, 2 sigma, 3 rho, 4 weight, 5 ground_sigma, 6 id, 7 line
  std::size_t rows = 0;  ///< that array's rows
};

template <typename Scalar>
ArraysFault arrays_fault(const Problem<Scalar>& problem) {
  const auto& a = problem.arrays;
  const std::size_t n = a.image.size();
  ArraysFault fault;
  bool any = false;  // an array given at all
  int k = 0;
  auto check = [&](const auto& rows, bool optional) {
    any = any || !rows.empty() || !rows.well_formed();
    using Kind = ArraysFault::Kind;
    const Kind kind = rows.null_data()                                 ? Kind::null_data
                      : !rows.well_formed()                            ? Kind::columns
                      : rows.size() == n || (optional && rows.empty()) ? Kind::none
                                                                       : Kind::rows;
    if (fault.kind == Kind::none && kind != Kind::none) fault = {kind, k, rows.size()};
    ++k;
  };
  check(a.image, false);
  check(a.ground, false);
  check(a.sigma, true);
  check(a.rho, true);
  check(a.weight, true);
  check(a.ground_sigma, true);
  check(a.id, true);
  check(a.line, true);
  if (!problem.points.empty()) return any ? ArraysFault{ArraysFault::Kind::both} : ArraysFault();
  return any ? fault : ArraysFault();
}

/// True when Problem::arrays can be read (arrays_fault() finds nothing): none beside records;
/// else `image` and `ground` given and every array given with one row per point and its
/// columns. O(1).
template <typename Scalar>
bool arrays_ok(const Problem<Scalar>& problem) {
  return arrays_fault(problem).kind == ArraysFault::Kind::none;
}

/// The control points of a problem as arrays, every optional array but `id` filled (with its
/// default where the problem leaves it empty): how the adjustment reads them, records
/// (Problem::points) and the caller's arrays (Problem::arrays) alike; no points when the
/// arrays cannot be read (arrays_ok()), so that nothing reads beyond them. O(1).
template <typename Scalar>
PointArrays<Scalar> points_of(const Problem<Scalar>& problem) {
  if (!arrays_ok(problem)) return PointArrays<Scalar>();
  if (!problem.points.empty()) return record_arrays(problem.points);
  PointArrays<Scalar> a = problem.arrays;
  const std::size_t n = a.size();
  using D = ArrayDefaults<Scalar>;
  if (a.sigma.empty()) a.sigma = StridedRows<Scalar, 2>::repeat(D::nan, n);
  if (a.rho.empty()) a.rho = StridedRows<Scalar, 1>::repeat(&D::zero, n);
  if (a.weight.empty()) a.weight = StridedRows<Scalar, 1>::repeat(&D::one, n);
  if (a.ground_sigma.empty()) a.ground_sigma = StridedRows<Scalar, 3>::repeat(D::nan, n);
  if (a.line.empty()) a.line = StridedRows<int, 1>::repeat(&D::no_line, n);
  return a;
}

/// The number of control points, records or arrays (0 when the arrays cannot be read).
template <typename Scalar>
std::size_t num_points(const Problem<Scalar>& problem) {
  if (!arrays_ok(problem)) return 0;  // as points_of()
  return problem.points.empty() ? problem.arrays.size() : problem.points.size();
}

/// True when a point's own σ (a row of PointArrays::sigma or ground_sigma) is given: any entry
/// that is not NaN (then validate() checks them all); all NaN: the problem's.
template <typename Derived>
bool own_sigma(const Eigen::MatrixBase<Derived>& s) {
  for (Eigen::Index k = 0; k < s.size(); ++k) {
    using std::isnan;
    if (!isnan(s(k))) return true;
  }
  return false;
}

/// Σ of point i's photo coordinates [mm²] (before its weight factor); pts = points_of(problem).
template <typename Scalar>
Matrix2<Scalar> image_covariance(const Problem<Scalar>& problem, const PointArrays<Scalar>& pts,
                                 std::size_t i) {
  const Vector2<Scalar> own = pts.sigma[i];
  const Vector2<Scalar> s = own_sigma(own) ? own : problem.image_sigma;
  const Scalar rho = pts.rho(i);
  Matrix2<Scalar> S;
  S << s(0) * s(0), rho * s(0) * s(1), rho * s(0) * s(1), s(1) * s(1);
  return S;
}

/// σX, σY, σZ of point i's ground coordinates [m] (0: fixed); pts = points_of(problem).
template <typename Scalar>
Vector3<Scalar> ground_sigma(const Problem<Scalar>& problem, const PointArrays<Scalar>& pts,
                             std::size_t i) {
  const Vector3<Scalar> own = pts.ground_sigma[i];
  return own_sigma(own) ? own : problem.ground_sigma;
}

/// True when point i's ground coordinates are all fixed; pts = points_of(problem).
template <typename Scalar>
bool ground_fixed(const Problem<Scalar>& problem, const PointArrays<Scalar>& pts, std::size_t i) {
  return !(ground_sigma(problem, pts, i).maxCoeff() > Scalar(0));
}

/// Point i of the arrays as a record.
template <typename Scalar>
ControlPoint<Scalar> record_of(const PointArrays<Scalar>& a, std::size_t i) {
  ControlPoint<Scalar> p;
  p.id = a.point_id(i);
  p.image = a.image[i];
  p.ground = a.ground[i];
  if (!a.line.empty()) p.line = a.line(i);
  if (!a.weight.empty()) p.weight = a.weight(i);
  if (!a.sigma.empty()) p.sigma = a.sigma[i];
  if (!a.rho.empty()) p.rho = a.rho(i);
  if (!a.ground_sigma.empty()) p.ground_sigma = a.ground_sigma[i];
  return p;
}

/// The problem with its arrays (Problem::arrays) copied into records (Problem::points): for
/// the stages that take records (the screening, which removes and reweights points). Arrays
/// that cannot be read (arrays_ok()) give no points; check first where that matters.
template <typename Scalar>
Problem<Scalar> as_records(const Problem<Scalar>& problem) {
  Problem<Scalar> out = problem;
  out.arrays = PointArrays<Scalar>();
  if (!problem.points.empty() || problem.arrays.empty()) return out;
  const PointArrays<Scalar> pts = points_of(problem);
  out.points.reserve(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) out.points.push_back(record_of(pts, i));
  return out;
}
}  // namespace detail

/// A problem in another scalar type (every coordinate, σ and setting cast; the points of
/// arrays become records; no points when the arrays cannot be read, detail::arrays_ok()).
template <typename Other, typename Scalar>
Problem<Other> cast_problem(const Problem<Scalar>& problem) {
  Problem<Other> out;
  out.interior = problem.interior.template cast<Other>();
  const bool readable = detail::arrays_ok(problem);  // else no points: nothing to solve
  for (std::size_t i = 0; readable && i < problem.points.size(); ++i)
    out.points.push_back(cast_point<Other>(problem.points[i]));
  if (problem.points.empty()) {
    const PointArrays<Scalar> pts = detail::points_of(problem);  // none if unreadable
    for (std::size_t i = 0; i < pts.size(); ++i)
      out.points.push_back(cast_point<Other>(detail::record_of(pts, i)));
  }
  for (const auto& p : problem.check_points) out.check_points.push_back(cast_point<Other>(p));
  out.image_sigma = problem.image_sigma.template cast<Other>();
  out.sigma_given = problem.sigma_given;
  out.ground_sigma = problem.ground_sigma.template cast<Other>();
  out.prior = problem.prior.template cast<Other>();
  out.prior_sigma = problem.prior_sigma.template cast<Other>();
  out.fixed = problem.fixed;
  out.estimate = problem.estimate;
  out.crs = problem.crs;
  return out;
}

/// Σ of point i's photo coordinates [mm²] (before its weight factor).
template <typename Scalar>
Matrix2<Scalar> image_covariance(const Problem<Scalar>& problem, std::size_t i) {
  return detail::image_covariance(problem, detail::points_of(problem), i);
}

/// σX, σY, σZ of point i's ground coordinates [m] (0: fixed).
template <typename Scalar>
Vector3<Scalar> ground_sigma(const Problem<Scalar>& problem, std::size_t i) {
  return detail::ground_sigma(problem, detail::points_of(problem), i);
}

/// True when point i's ground coordinates are all fixed.
template <typename Scalar>
bool ground_fixed(const Problem<Scalar>& problem, std::size_t i) {
  return detail::ground_fixed(problem, detail::points_of(problem), i);
}

/// True when the problem has a prior on parameter j (EopIndex) that is not fixed.
template <typename Scalar>
bool has_prior(const Problem<Scalar>& problem, int j) {
  using std::isfinite;
  return !problem.fixed[std::size_t(j)] && isfinite(problem.prior(j)) &&
         isfinite(problem.prior_sigma(j));
}

/// Number of unknowns u: the exterior-orientation parameters not fixed plus the estimated
/// interior ones (the ground coordinates, eliminated point by point, add as many unknowns as
/// pseudo-observations and so do not change the redundancy).
template <typename Scalar>
int num_unknowns(const Problem<Scalar>& problem) {
  int u = 0;
  for (bool f : problem.fixed) u += f ? 0 : 1;
  for (bool e : problem.estimate) u += e ? 1 : 0;
  return u;
}

/// Number of prior pseudo-observations.
template <typename Scalar>
int num_priors(const Problem<Scalar>& problem) {
  int m = 0;
  for (int j = 0; j < kNumEop; ++j) m += has_prior(problem, j) ? 1 : 0;
  return m;
}

/// Which adjustment model a problem needs. It is decided once, in the pass over the points
/// that precedes every adjustment (detail::scan_points()), and carried in the result
/// (Solution::model), from which the quality control and the batch read it.
enum class ModelKind {
  /// The collinearity model without distortion: the six exterior parameters, fixed ground
  /// points, one σx σy for all photo coordinates, no priors and no fixed parameters
  /// (models/plain_model.hpp: fixed-size, no heap allocation).
  plain,
  /// Everything else: distortion, self-calibration, per-point weights, weighted ground points,
  /// priors, fixed parameters (models/general_model.hpp).
  general,
};

/// "plain" or "general".
inline const char* to_string(ModelKind k) {
  return k == ModelKind::plain ? "plain" : "general";
}

/// Whether the problem's settings (not its points) allow the plain model: no distortion, the
/// six exterior parameters adjusted and nothing else, no priors.
template <typename Scalar>
bool plain_settings(const Problem<Scalar>& problem) {
  // Each flag, not their count: `fix kappa` with `estimate f` also has six unknowns.
  for (bool f : problem.fixed)
    if (f) return false;
  for (bool e : problem.estimate)
    if (e) return false;
  return !problem.interior.distorted() && num_priors(problem) == 0;
}

namespace detail {
/// Whether point i allows the plain model: no σ or ρ of its own, fixed ground coordinates
/// (weight factors it allows); pts = points_of(problem).
template <typename Scalar>
bool plain_point(const Problem<Scalar>& problem, const PointArrays<Scalar>& pts, std::size_t i) {
  // own_sigma() written out: this is the scan's inner loop, and the loop over a row's entries
  // cost 10-15 % of a solve of 10^3-10^5 points (resection-bench n1000, n100000).
  using std::isnan;
  if (!(isnan(pts.sigma(i, 0)) && isnan(pts.sigma(i, 1))) || !(pts.rho(i) == Scalar(0)))
    return false;
  const Scalar g0 = pts.ground_sigma(i, 0), g1 = pts.ground_sigma(i, 1),
               g2 = pts.ground_sigma(i, 2);
  if (isnan(g0) && isnan(g1) && isnan(g2)) return !(problem.ground_sigma.maxCoeff() > Scalar(0));
  // An own ground σ other than 0 0 0 (even a negative one, which validate() refuses) makes
  // the point the general model's, which validates every point.
  return g0 == Scalar(0) && g1 == Scalar(0) && g2 == Scalar(0);
}
}  // namespace detail

/// The model a problem needs (O(n); the solver finds it in the pass over the points it makes
/// anyway, with the same two tests).
template <typename Scalar>
ModelKind model_kind(const Problem<Scalar>& problem) {
  if (!plain_settings(problem)) return ModelKind::general;
  const PointArrays<Scalar> pts = detail::points_of(problem);
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (!detail::plain_point(problem, pts, i)) return ModelKind::general;
  return ModelKind::plain;
}

/// Pixel coordinates: an image of width × height pixels of pixel_size mm, measured in (column,
/// row) with the origin at the top-left corner of the top-left pixel and rows growing downwards.
/// Photo coordinates: x = (col − W/2)·ps, y = (H/2 − row)·ps [mm], before the principal point and
/// the distortion are applied (integer (col, row) are pixel corners; a pixel's centre is +½).
struct PixelGrid {
  double width = 0, height = 0;  ///< [px]
  double pixel_size = 0;         ///< [mm]

  /// (col, row) [px] → (x, y) [mm].
  Eigen::Vector2d photo(const Eigen::Vector2d& pixel) const {
    return {(pixel(0) - width / 2) * pixel_size, (height / 2 - pixel(1)) * pixel_size};
  }
  /// (x, y) [mm] → (col, row) [px].
  Eigen::Vector2d pixel(const Eigen::Vector2d& photo) const {
    return {photo(0) / pixel_size + width / 2, height / 2 - photo(1) / pixel_size};
  }
  /// A photo-coordinate difference (dx, dy) [mm] in (column, row) pixels: (dx, −dy)/ps.
  Eigen::Vector2d pixel_difference(const Eigen::Vector2d& d) const {
    return {d(0) / pixel_size, -d(1) / pixel_size};
  }
};

/// The result of validate(): ok, or the first problem found and the point it concerns.
struct Validation {
  bool ok = true;
  std::string message;                               ///< empty when ok
  std::size_t point = static_cast<std::size_t>(-1);  ///< index of the offending point, if any
  /// The keyword of an observation file that gives what is wrong (`f`, `pp`, `sigma`,
  /// `radial`, `sigma_ground`, `prior_sigma`, `fix`), or null: for the reader's line number.
  const char* keyword = nullptr;
  /// The failure is too few points for the unknowns (n < 3 or 2n + priors < u): the status
  /// too_few_points rather than invalid_input.
  bool too_few_points = false;
};

/// "point ID (line L)" or "point ID": how messages name a point.
inline std::string describe_point(const std::string& id, int line) {
  std::string s = "point " + id;
  if (line > 0) s += " (line " + std::to_string(line) + ")";
  return s;
}

/// describe_point() of a record.
template <typename Scalar>
std::string describe_point(const ControlPoint<Scalar>& p) {
  return describe_point(p.id, p.line);
}

/// describe_point() of point i of the arrays (lines: given, or none).
template <typename Scalar>
std::string describe_point(const PointArrays<Scalar>& pts, std::size_t i) {
  return describe_point(pts.point_id(i), pts.line.empty() ? 0 : pts.line(i));
}

namespace detail {
/// The standard deviations validate() accepts: within [kMinSigma, kMaxSigma] of their unit
/// (photo [mm], ground [m], prior positions [m]; prior angles: the same in degrees, as
/// radians). A nanometre of a millimetre to a thousand kilometres is more than any survey needs;
/// beyond it the weights 1/σ² of different observations differ by more than the 16 digits of a
/// double, or overflow, and the solver would report a failure of the geometry that is not one.
inline constexpr double kMinSigma = 1e-9;
inline constexpr double kMaxSigma = 1e9;

/// True when every entry of the σ vector `s` is finite, > 0 and within [kMinSigma, kMaxSigma]
/// (as far as Scalar reaches: for float, (0, FLT_MAX]); NaN is not.
template <typename Derived>
bool sigma_in_range(const Eigen::MatrixBase<Derived>& s) {
  using Scalar = typename Derived::Scalar;
  return s.allFinite() && (s.array() > Scalar(0)).all() && (s.array() >= Scalar(kMinSigma)).all() &&
         (s.array() <= Scalar(kMaxSigma)).all();
}

/// The same for ground σ, where 0 (a fixed coordinate) is also accepted.
template <typename Derived>
bool ground_sigma_in_range(const Eigen::MatrixBase<Derived>& s) {
  for (Eigen::Index k = 0; k < s.size(); ++k)
    if (!(s(k) == 0) && !sigma_in_range(s.row(k))) return false;
  return true;
}

/// The message part "… must be within [1e-9, 1e9]".
inline std::string sigma_range() {
  return "within [1e-9, 1e9]";
}

/// The checks of validate() that do not look at the points: f, the principal point, σ and
/// the number of points.
template <typename Scalar>
Validation validate_settings(const Problem<Scalar>& problem) {
  using std::isfinite;
  Validation v;
  auto fail = [&v](std::string message, const char* keyword) {
    v.ok = false;
    v.message = std::move(message);
    v.keyword = keyword;
    return v;
  };
  if (!problem.crs.empty())
    return fail("the ground coordinates are in the coordinate reference system `" + problem.crs +
                    "`, where the collinearity equations do not hold: convert them into the "
                    "local frame first (resection/geodesy.hpp: to_local_frame())",
                "crs");
  const auto& io = problem.interior;
  if (!isfinite(io.f) || !(io.f > Scalar(0)))
    return fail("the principal distance f must be a finite number > 0 [mm]", "f");
  if (!isfinite(io.x0) || !isfinite(io.y0))
    return fail("the principal point x0, y0 must be finite [mm]", "pp");
  if (!sigma_in_range(problem.image_sigma))
    return fail(
        "the standard deviations of the photo coordinates must be " + sigma_range() + " [mm]",
        "sigma");
  if (!problem.interior.to_vector().allFinite())
    return fail("the distortion coefficients must be finite numbers", "radial");
  const auto& fd = problem.interior.forward_distortion;
  if (fd.enabled && !fd.valid())
    return fail("the camera model's distortion coefficients must be finite numbers and fy/fx > 0",
                "camera");
  if (fd.enabled && !problem.interior.to_vector().template segment<7>(kK1).isZero(0))
    return fail(
        "a camera model of computer vision (`camera`) has its own distortion: the "
        "photogrammetric K1 ... B2 must be 0 with it",
        "camera");
  for (int k = kK1; k < kNumIop; ++k) {
    if (!problem.estimate[std::size_t(k)] || fd.enabled == (k >= kAspect)) continue;
    if (fd.enabled)
      return fail(std::string("estimating ") + iop_names[std::size_t(k)] +
                      " is the photogrammetric distortion, which a camera model of computer "
                      "vision (`camera`) does not have: estimate the model's own parameters",
                  "estimate");
    return fail(std::string("estimating ") + iop_names[std::size_t(k)] +
                    " is a camera model's forward distortion (`camera`), which the "
                    "photogrammetric camera does not have: K1 K2 K3 P1 P2 B1 B2 are its",
                "estimate");
  }
  if (!ground_sigma_in_range(problem.ground_sigma))
    return fail("the standard deviations of the ground coordinates must be 0 (fixed) or " +
                    sigma_range() + " [m]",
                "sigma_ground");
  // The angles' σ [rad] against the range in degrees.
  const Vector6<Scalar> prior_sigma_units =
      (Vector6<Scalar>() << problem.prior_sigma.template head<3>(),
       problem.prior_sigma.template tail<3>() * rad_to_deg(Scalar(1)))
          .finished();
  for (int j = 0; j < kNumEop; ++j)
    if (isfinite(problem.prior(j)) && !sigma_in_range(prior_sigma_units.row(j)))
      return fail(std::string("the prior on ") + eop_names[std::size_t(j)] +
                      " needs a standard deviation " + sigma_range() +
                      " (to hold a parameter, fix it)",
                  "prior_sigma");
  const int u = num_unknowns(problem);
  if (u == 0) return fail("every parameter is fixed: there is nothing to adjust", "fix");
  const int m = num_priors(problem);
  const std::size_t n = num_points(problem);
  if (n < 3 || 2 * n + std::size_t(m) < std::size_t(u)) {
    v.too_few_points = true;
    return fail("at least 3 control points are needed, and 2n + priors >= u unknowns (2n = " +
                    std::to_string(2 * n) + " observations, " + std::to_string(m) + " priors, " +
                    std::to_string(u) + " unknowns): the problem is underdetermined",
                nullptr);
  }
  return v;
}

/// What arrays_fault() finds, as a sentence naming the array; empty when the arrays can be
/// read.
template <typename Scalar>
std::string arrays_shape_error(const Problem<Scalar>& problem) {
  using Kind = ArraysFault::Kind;
  const ArraysFault f = arrays_fault(problem);
  if (f.kind == Kind::none) return std::string();
  if (f.kind == Kind::both)
    return "the control points are given both as records (points) and as arrays: give one of "
           "them";
  static const char* const names[8] = {
      "photo coordinates", "ground coordinates", "photo standard deviations",
      "correlations",      "weight factors",     "ground standard deviations",
      "point names",       "line numbers"};
  static const char* const columns[8] = {
      "2 (x, y)", "3 (X, Y, Z)", "2 (sigma x, sigma y)", "1", "1", "3", "1", "1"};
  const std::string array = std::string("the array of ") + names[f.array];
  if (f.kind == Kind::null_data)
    return array + " has " + std::to_string(f.rows) + " rows but no data (a null pointer)";
  if (f.kind == Kind::columns) return array + " needs " + columns[f.array] + " columns";
  return array + " has " + std::to_string(f.rows) + " rows, the photo coordinates " +
         std::to_string(problem.arrays.image.size()) + ": one row per point";
}
}  // namespace detail

/// Checks what the solver needs: f > 0 and finite, a finite principal point and distortion,
/// every σ within [1e-9, 1e9] of its unit (a ground σ may be 0: fixed), at least 3 points and 2n +
/// priors ≥ u, finite coordinates, a weight factor > 0, σ > 0, |ρ| < 1 and ground σ ≥ 0 for every
/// point, and the points as records or as arrays of one row per point (not both). O(n); does
/// not look for duplicate ids (the file reader does).
template <typename Scalar>
Validation validate(const Problem<Scalar>& problem) {
  Validation v;
  v.message = detail::arrays_shape_error(problem);
  if (!v.message.empty()) {
    v.ok = false;
    return v;
  }
  v = detail::validate_settings(problem);
  if (!v.ok) return v;
  const PointArrays<Scalar> pts = detail::points_of(problem);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    using std::abs;
    using std::isfinite;
    using std::isnan;
    const char* why = nullptr;
    if (!pts.image[i].allFinite() || !pts.ground[i].allFinite())
      why = " has a coordinate that is not a finite number";
    else if (!isfinite(pts.weight(i)) || !(pts.weight(i) > Scalar(0)))
      why = " has a weight factor that is not finite and > 0";
    else if (detail::own_sigma(pts.sigma[i]) && !detail::sigma_in_range(pts.sigma[i]))
      why = " has a standard deviation of its photo coordinates that is not within [1e-9, 1e9]";
    else if (!(abs(pts.rho(i)) < Scalar(1)))
      why = " has a correlation rxy of its photo coordinates that is not in (-1, 1)";
    else if (detail::own_sigma(pts.ground_sigma[i]) &&
             !detail::ground_sigma_in_range(pts.ground_sigma[i]))
      why =
          " has a standard deviation of its ground coordinates that is not 0 or within "
          "[1e-9, 1e9]";
    if (why != nullptr) {
      v.ok = false;
      v.message = describe_point(pts, i) + why;
      v.point = i;
      return v;
    }
  }
  for (const auto& p : problem.check_points)
    if (!p.image.allFinite() || !p.ground.allFinite()) {
      v.ok = false;
      v.message = "check " + describe_point(p) + " has a coordinate that is not a finite number";
      return v;
    }
  return v;
}

}  // namespace resection
