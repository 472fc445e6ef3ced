#pragma once
/// \file detail/weak_geometry.hpp
/// Why the geometry of a resection is weak, named from quantities computed from the problem
/// and the estimate, for the messages of singular_normal_matrix, ill_conditioned,
/// max_iterations and undetermined_parameters (diagnosis.hpp, adjustment.hpp):
///  - the ground points nearly on a line: √(λ2/λ1) < kNearLine, with λ1 ≥ λ2 ≥ λ3 the
///    eigenvalues of their scatter matrix S = Σ(X − g)(X − g)ᵀ (width over length);
///  - three points and the camera near the danger cylinder through them (the circular cylinder
///    through the three points, its axis perpendicular to their plane): the camera's distance d
///    from the axis within kDangerCylinder·R of the radius R;
///  - a self-calibration with too few points: redundancy r < 2k for k interior parameters;
///  - a flat point field (relief √(λ3/λ1) < kFlat) with f, x0 and y0 all estimated: one image of
///    a plane determines eight parameters (a homography), not nine;
///  - a flat point field seen square-on (the optical axis within kSquareOn of the field's
///    normal) with f, x0 or y0 estimated: f and the distance to the plane scale the image
///    alike, a shift of the principal point and of the camera move it alike;
///  - a narrow bundle: the rays to the photo points within kNarrowBundle of their mean direction,
///    where a shift of the camera and a rotation move the image alike.
/// Gimbal lock (φ = ±90°) is named by mark_gimbal_lock() in diagnosis.hpp.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>

#include "../observations.hpp"
#include "../orientation.hpp"
#include "../rotation.hpp"
#include "format.hpp"

namespace resection::detail {

inline constexpr double kNearLine = 0.01;        ///< √(λ2/λ1) below which the points are a line
inline constexpr double kDangerCylinder = 0.05;  ///< |d − R|/R near the danger cylinder
inline constexpr double kFlat = 0.01;        ///< √(λ3/λ1) below which the points are a plane
inline constexpr double kSquareOn = 0.0873;  ///< 5° [rad]: the axis square-on to the plane
inline constexpr double kNarrowBundle = 0.0175;  ///< 1° [rad]: half-angle of a narrow bundle

/// The eigenvalues λ1 ≥ λ2 ≥ λ3 of a symmetric 3×3 matrix, in closed form (the trigonometric
/// solution of the characteristic cubic: λ = q + 2p·cos(θ + 2πk/3), Smith 1961).
template <typename Scalar>
Vector3<Scalar> symmetric_eigenvalues(const Matrix3<Scalar>& S) {
  using std::acos;
  using std::cos;
  using std::sqrt;
  const Scalar off = S(0, 1) * S(0, 1) + S(0, 2) * S(0, 2) + S(1, 2) * S(1, 2);
  const Scalar q = S.trace() / Scalar(3);
  const Scalar p2 = ((S(0, 0) - q) * (S(0, 0) - q) + (S(1, 1) - q) * (S(1, 1) - q) +
                     (S(2, 2) - q) * (S(2, 2) - q) + Scalar(2) * off) /
                    Scalar(6);
  if (!(p2 > Scalar(0))) return Vector3<Scalar>::Constant(q);
  const Scalar p = sqrt(p2);
  const Matrix3<Scalar> B = (S - q * Matrix3<Scalar>::Identity()) / p;
  Scalar h = B.determinant() / Scalar(2);
  h = h < Scalar(-1) ? Scalar(-1) : (h > Scalar(1) ? Scalar(1) : h);
  const Scalar theta = acos(h) / Scalar(3);
  const Scalar third = Scalar(2.0943951023931954923);  // 2π/3
  const Scalar l1 = q + Scalar(2) * p * cos(theta);
  const Scalar l3 = q + Scalar(2) * p * cos(theta + third);
  return Vector3<Scalar>(l1, Scalar(3) * q - l1 - l3, l3);
}

/// The figures the causes are judged by (NaN where they do not apply).
template <typename Scalar>
struct GeometryFigures {
  Scalar width = Scalar(0);   ///< √(λ2/λ1) of the ground points' scatter matrix
  Scalar relief = Scalar(0);  ///< √(λ3/λ1)
  Vector3<Scalar> normal = Vector3<Scalar>::UnitZ();   ///< the eigenvector of λ3 (unit)
  Vector3<Scalar> centroid = Vector3<Scalar>::Zero();  ///< of the ground points [m]
  Scalar cylinder_radius = Scalar(0);                  ///< R [m] (three points only)
  Scalar cylinder_offset = Scalar(0);                  ///< d − R [m] (three points only)
};

/// A unit vector n with (S − λ·I)·n = 0 for a simple eigenvalue λ of the symmetric S: the
/// longest cross product of two rows of S − λ·I (each row is perpendicular to n).
template <typename Scalar>
Vector3<Scalar> eigenvector(const Matrix3<Scalar>& S, const Scalar& lambda) {
  const Matrix3<Scalar> A = S - lambda * Matrix3<Scalar>::Identity();
  const std::array<Vector3<Scalar>, 3> c = {
      Vector3<Scalar>(A.row(0).transpose().cross(A.row(1).transpose())),
      Vector3<Scalar>(A.row(0).transpose().cross(A.row(2).transpose())),
      Vector3<Scalar>(A.row(1).transpose().cross(A.row(2).transpose()))};
  std::size_t best = 0;
  for (std::size_t i = 1; i < 3; ++i)
    if (c[i].squaredNorm() > c[best].squaredNorm()) best = i;
  const Scalar len = c[best].norm();
  return len > Scalar(0) ? Vector3<Scalar>(c[best] / len) : Vector3<Scalar>::UnitZ();
}

/// √(λ2/λ1), √(λ3/λ1) and the direction of λ3 (the normal of a flat field) of the ground
/// points' scatter matrix S = Σ(X − g)(X − g)ᵀ (PointScan::scatter).
template <typename Scalar>
void spread_of(const Matrix3<Scalar>& S, GeometryFigures<Scalar>& out) {
  using std::sqrt;
  const Vector3<Scalar> l = symmetric_eigenvalues(S);
  const Scalar l2 = l(1) > Scalar(0) ? l(1) : Scalar(0);
  const Scalar l3 = l(2) > Scalar(0) ? l(2) : Scalar(0);
  out.width = l(0) > Scalar(0) ? sqrt(l2 / l(0)) : Scalar(0);
  out.relief = l(0) > Scalar(0) ? sqrt(l3 / l(0)) : Scalar(0);
  out.normal = eigenvector(S, l(2));
}

/// spread_of() the ground points' scatter matrix (taken about the first point, then the
/// centroid, so that UTM-sized coordinates lose no digits).
template <typename Scalar>
void measure_spread(const Problem<Scalar>& problem, GeometryFigures<Scalar>& out) {
  const PointArrays<Scalar> pts = points_of(problem);
  const Vector3<Scalar> origin = pts.ground[0];
  Vector3<Scalar> mean = Vector3<Scalar>::Zero();
  for (std::size_t i = 0; i < pts.size(); ++i) mean += pts.ground[i] - origin;
  mean /= Scalar(pts.size());
  Matrix3<Scalar> S = Matrix3<Scalar>::Zero();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vector3<Scalar> d = pts.ground[i] - origin - mean;
    S += d * d.transpose();
  }
  spread_of(S, out);
  out.centroid = origin + mean;
}

/// The danger cylinder of three points a, b, c: its radius R (of the circle through them) and
/// the camera's distance from it, d − R [m], with d the distance of `camera` from its axis.
template <typename Scalar>
void measure_cylinder(const Problem<Scalar>& problem, const Vector3<Scalar>& camera,
                      GeometryFigures<Scalar>& out) {
  using std::sqrt;
  const PointArrays<Scalar> pts = points_of(problem);
  const Vector3<Scalar> a = pts.ground[0];
  const Vector3<Scalar> ab = pts.ground[1] - a;
  const Vector3<Scalar> ac = pts.ground[2] - a;
  const Vector3<Scalar> n = ab.cross(ac);
  const Scalar n2 = n.squaredNorm();
  if (!(n2 > Scalar(0))) return;
  // circumcentre o = a + (|ac|²·(n × ab) + |ab|²·(ac × n)) / (2|n|²)
  const Vector3<Scalar> o =
      a + (ac.squaredNorm() * n.cross(ab) + ab.squaredNorm() * ac.cross(n)) / (Scalar(2) * n2);
  const Vector3<Scalar> axis = n / sqrt(n2);
  out.cylinder_radius = (o - a).norm();
  const Vector3<Scalar> r = camera - o;
  out.cylinder_offset = (r - r.dot(axis) * axis).norm() - out.cylinder_radius;
}

/// The half-angle of the bundle of rays to the photo points: the largest angle between a ray
/// (x − x0, y − y0, −f) and their mean direction [rad].
template <typename Scalar>
Scalar bundle_half_angle(const Problem<Scalar>& problem, const InteriorOrientation<Scalar>& io) {
  using std::acos;
  const PointArrays<Scalar> pts = points_of(problem);
  auto ray = [&](std::size_t i) {
    return Vector3<Scalar>(pts.image(i, 0) - io.x0, pts.image(i, 1) - io.y0, -io.f).normalized();
  };
  Vector3<Scalar> mean = Vector3<Scalar>::Zero();
  for (std::size_t i = 0; i < pts.size(); ++i) mean += ray(i);
  mean.normalize();
  Scalar worst(0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Scalar c = ray(i).dot(mean);
    const Scalar a = acos(c < Scalar(1) ? c : Scalar(1));
    worst = a > worst ? a : worst;
  }
  return worst;
}

/// "0.0123 %" (a ratio as a percentage, three significant digits).
inline std::string percent(double ratio) {
  return format_number(100.0 * ratio, "%.3g") + " %";
}

/// The causes of a weak geometry that apply to `problem` at the pose `eo` with the interior
/// orientation `io` and redundancy r, each a clause naming its numbers, joined by "; "; empty
/// when none applies.
template <typename Scalar>
std::string weak_geometry_cause(const Problem<Scalar>& problem,
                                const ExteriorOrientation<Scalar>& eo,
                                const InteriorOrientation<Scalar>& io, int redundancy) {
  using std::abs;
  std::string out;
  auto add = [&out](const std::string& clause) { out += (out.empty() ? "" : "; ") + clause; };
  const std::size_t n = num_points(problem);
  if (n < 3) return out;
  GeometryFigures<Scalar> g;
  measure_spread(problem, g);
  const bool three = n == 3;
  if (three) measure_cylinder(problem, eo.position, g);
  if (g.width < Scalar(kNearLine))
    add("the control points lie nearly on a line (their width across it is " +
        percent(double(g.width)) +
        " of their length, √(λ2/λ1) of their scatter matrix), so the rotation about that line "
        "is barely determined: add control points off the line");
  if (three && g.cylinder_radius > Scalar(0) &&
      abs(g.cylinder_offset) < Scalar(kDangerCylinder) * g.cylinder_radius)
    add("the camera is " + format_number(double(abs(g.cylinder_offset))) +
        " m from the danger cylinder through the three control points (the cylinder through "
        "their circle, of radius " +
        format_number(double(g.cylinder_radius)) + " m, its axis perpendicular to their plane: " +
        percent(double(abs(g.cylinder_offset) / g.cylinder_radius)) +
        " of the radius), where a resection from three points is indeterminate: add a control "
        "point off that circle");
  int k = 0;
  for (bool e : problem.estimate) k += e ? 1 : 0;
  if (k > 0 && redundancy < 2 * k)
    add("too few points for the self-calibration: " + std::to_string(n) +
        " points leave a redundancy of " + std::to_string(redundancy) + " for " +
        std::to_string(k) + " interior parameters (fewer than twice as many): add control " +
        "points over the whole image, or estimate fewer parameters");
  const bool flat = g.width >= Scalar(kNearLine) && g.relief < Scalar(kFlat);
  if (flat && problem.estimate[kF] && problem.estimate[kPpx] && problem.estimate[kPpy])
    add("the control points are flat (relief " + percent(double(g.relief)) +
        " of their extent) and one image of a plane determines eight parameters (a "
        "homography), not the six of the pose and f, x0, y0: fix f or the principal point, or "
        "add control points at other heights");
  using std::acos;
  // The optical axis in the ground frame is ±m₃ (the third row of M).
  const Scalar axis_normal =
      abs(rotation_matrix(eo.omega, eo.phi, eo.kappa).row(2).dot(g.normal.transpose()));
  const Scalar tilt = acos(axis_normal < Scalar(1) ? axis_normal : Scalar(1));
  if (flat && (problem.estimate[kF] || problem.estimate[kPpx] || problem.estimate[kPpy]) &&
      tilt < Scalar(kSquareOn))
    add("the control points are flat (relief " + percent(double(g.relief)) +
        " of their extent) and seen square-on (the optical axis " +
        format_number(double(rad_to_deg(tilt)), "%.3g") +
        "° from their normal), where f and the distance to them scale the image alike, and a "
        "shift of the principal point moves it as a shift of the camera does: fix f, x0 and "
        "y0, or add control points at other heights or an oblique view");
  const Scalar bundle = bundle_half_angle(problem, io);
  if (bundle < Scalar(kNarrowBundle))
    add("the rays to the control points lie within " +
        format_number(double(rad_to_deg(bundle)), "%.3g") +
        "° of their mean direction (a narrow bundle), where a shift of the camera and a "
        "rotation of the image move the photo points alike: add priors of the position or the "
        "attitude, or control points at other depths");
  return out;
}

}  // namespace resection::detail
