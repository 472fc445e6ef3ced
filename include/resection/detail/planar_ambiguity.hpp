#pragma once
/// \file detail/planar_ambiguity.hpp
/// The planar two-fold ambiguity (IPPE, Collins & Bartoli 2014): control points on or near a
/// plane, seen through a narrow bundle, fit two poses almost equally well. If the field's plane
/// is tilted one way against the line of sight, the mirror pose sees it tilted the other way:
/// the scene reflected in the plane through the centroid P0 perpendicular to the line of sight
/// v moves every point of the plane along v, to first order along its own ray, so that the
/// photo coordinates change only to second order in the bundle's angle. Both minima are
/// adjusted and compared by vᵀPv (compare_mirror()); a least-squares adjustment started from
/// one of them never reaches the other.

#include <Eigen/Core>
#include <algorithm>
#include <string>
#include <utility>

#include "../rotation.hpp"
#include "../solve.hpp"
#include "../statistics.hpp"
#include "adjustment.hpp"
#include "alternatives.hpp"
#include "format.hpp"
#include "problem_check.hpp"
#include "weak_geometry.hpp"

namespace resection::detail {

/// The mirror pose of `eo` for a field with centroid P0 and unit normal n [ground frame]: with
/// v the unit line of sight from the projection centre C to P0, H = I − 2vvᵀ (the reflection
/// in the plane through P0 perpendicular to v) and S = I − 2nnᵀ (the reflection in the field's
/// plane, which leaves its points where they are), G = H·S is a rotation that moves each point
/// X of the field to P0 + H·(X − P0). Moving the camera by G⁻¹ instead gives the same photo:
/// M' = M·G and C' = P0 + Gᵀ(C − P0).
template <typename Scalar>
ExteriorOrientation<Scalar> mirror_pose(const ExteriorOrientation<Scalar>& eo,
                                        const Vector3<Scalar>& P0, const Vector3<Scalar>& n) {
  const Vector3<Scalar> v = (P0 - eo.position).normalized();
  const Matrix3<Scalar> I = Matrix3<Scalar>::Identity();
  const Matrix3<Scalar> G =
      (I - Scalar(2) * v * v.transpose()) * (I - Scalar(2) * n * n.transpose());
  const Matrix3<Scalar> M = rotation_matrix(eo.omega, eo.phi, eo.kappa) * G;
  ExteriorOrientation<Scalar> out;
  out.position = P0 + G.transpose() * (eo.position - P0);
  angles_from_rotation(M, out.omega, out.phi, out.kappa);
  return out;
}

/// The unit normal of the field of control points when it is nearly flat for the ambiguity
/// (√(λ3/λ1) of the scatter below Options::mirror_relief, and not nearly a line, see
/// weak_geometry.hpp), seen obliquely from `eo` (the line of sight to the centroid at least
/// Options::mirror_min_tilt from the normal: seen square-on, the two poses are one) through a
/// bundle narrower than Options::mirror_max_bundle (wider, the perspective tells the two
/// apart); else zero. The bundle is measured only when the rest holds (one pass).
template <typename Scalar>
Vector3<Scalar> ambiguous_plane(const Problem<Scalar>& problem, const PointScan<Scalar>& scan,
                                const Options<Scalar>& options,
                                const ExteriorOrientation<Scalar>& eo) {
  using std::abs;
  using std::cos;
  const Vector3<Scalar> l = symmetric_eigenvalues(scan.scatter);
  const bool flat = l(0) > Scalar(0) &&
                    l(2) < options.mirror_relief * options.mirror_relief * l(0) &&
                    l(1) >= Scalar(kNearLine * kNearLine) * l(0);
  if (!flat) return Vector3<Scalar>::Zero();
  Vector3<Scalar> n = eigenvector(scan.scatter, l(2));  // returned: not const
  const Vector3<Scalar> v = (scan.centroid - eo.position).normalized();
  if (!(abs(v.dot(n)) <= cos(options.mirror_min_tilt))) return Vector3<Scalar>::Zero();
  if (!(bundle_half_angle(problem, problem.interior) < options.mirror_max_bundle))
    return Vector3<Scalar>::Zero();
  return n;
}

/// The note of a mirror minimum: it replaced the answer (`replaced`), or it is listed.
template <typename Scalar>
std::string mirror_note(const Report<Scalar>& best, const Report<Scalar>& other, bool replaced) {
  std::string s =
      "planar ambiguity: the control points are nearly flat, and the other pose of their "
      "two-fold ambiguity ";
  s += replaced
           ? "fits better (vᵀPv " + format_number(double(best.precision.vtpv)) + " against " +
                 format_number(double(other.precision.vtpv)) +
                 " from the start): it is the answer, the start's minimum is listed as an "
                 "alternative"
           : "is a minimum too (vᵀPv " + format_number(double(other.precision.vtpv)) + " against " +
                 format_number(double(best.precision.vtpv)) + "), listed as an alternative";
  return s;
}

/// A warning among the notes when the best alternative's vᵀPv exceeds the answer's by less
/// than the 95 % quantile of χ²(1) (in units of σ̂0² without an a-priori σ): the data cannot
/// tell the two apart, whichever search found it (the closed-form hypotheses, the mirror).
template <typename Scalar>
void warn_indistinguishable(Report<Scalar>& report) {
  if (!report.usable() || report.precision.redundancy <= 0 || report.alternatives.empty()) return;
  const Alternative<Scalar>* closest = &report.alternatives.front();
  for (const auto& a : report.alternatives) closest = a.vtpv < closest->vtpv ? &a : closest;
  const double delta = double(closest->vtpv - report.precision.vtpv);
  const double unit = report.relative_precision ? double(report.precision.sigma0_squared) : 1.0;
  const double limit = stats::chi2_quantile(0.95, 1);
  if (!(delta < limit * unit)) return;
  report.notes.push_back(
      "WARNING: the data cannot tell the answer from an alternative (X0 = " +
      format_number(double(closest->eop.position.x()), "%.3f") + " m, Y0 = " +
      format_number(double(closest->eop.position.y()), "%.3f") + " m): their vᵀPv differ by " +
      format_number(delta) + ", less than χ²(0.95; 1) = " + format_number(limit, "%.2f") +
      (report.relative_precision ? "·σ̂0²" : "") +
      ". The orientation is ambiguous: add control points off the plane, or over a wider part "
      "of the image");
}

/// Whether `other`, a minimum worse than `best`, is listed as an alternative: its vᵀPv within
/// Options::alternative_vtpv_ratio of the best's, or (with an a-priori σ) passing the global
/// test at 99.9 % (vᵀPv ≤ χ²(0.999; r)).
template <typename Scalar>
bool worth_listing(const Options<Scalar>& options, const Report<Scalar>& best,
                   const Report<Scalar>& other) {
  const Scalar v = other.precision.vtpv;
  const int r = best.precision.redundancy;
  return v <= options.alternative_vtpv_ratio * best.precision.vtpv ||
         (!best.relative_precision && r > 0 && v <= Scalar(stats::chi2_quantile(0.999, r)));
}

/// With a nearly flat field seen obliquely (ambiguous_plane()) and a usable answer with
/// redundancy, the mirror pose of the answer is adjusted too. A distinct usable minimum with a
/// smaller vᵀPv becomes the answer (the start's minimum listed as an alternative, the notes and
/// the approximation source kept); a worse one is listed when worth_listing(). Either way a
/// note says so. With a parameter fixed the mirror, which moves them all, is not adjusted: a
/// note says so.
template <typename Scalar>
void compare_mirror(const Problem<Scalar>& problem, const PointScan<Scalar>& scan,
                    const Options<Scalar>& options, Report<Scalar>& report) {
  if (!report.usable() || report.precision.redundancy <= 0 || !(options.mirror_relief > 0)) return;
  const Vector3<Scalar> n = ambiguous_plane(problem, scan, options, report.estimate);
  if (n.isZero()) return;
  if (std::find(problem.fixed.begin(), problem.fixed.end(), true) != problem.fixed.end()) {
    report.notes.push_back(
        "planar ambiguity not checked: the control points are nearly flat and seen obliquely "
        "through a narrow bundle, where a second pose may fit as well, but the other pose "
        "moves every parameter and some are fixed (`fix`): adjust without `fix` to compare");
    return;
  }
  Report<Scalar> m;
  adjust_from(problem, scan, mirror_pose(report.estimate, scan.centroid, n), options, m);
  const Scalar scale = scene_scale(problem);
  if (!m.usable() || same_minimum(m.estimate, report.estimate, scale)) return;
  if (m.precision.vtpv < report.precision.vtpv * Scalar(1 - 1e-9)) {
    m.approximation_source = report.approximation_source;
    m.notes = report.notes;
    for (const auto& a : report.alternatives)
      if (!same_minimum(a.eop, m.estimate, scale)) m.alternatives.push_back(a);
    m.alternatives.insert(m.alternatives.begin(), {report.estimate, report.precision.vtpv});
    m.notes.push_back(mirror_note(m, report, true));
    report = std::move(m);
    return;
  }
  for (const auto& a : report.alternatives)
    if (same_minimum(a.eop, m.estimate, scale)) return;  // already listed
  if (!worth_listing(options, report, m)) return;
  report.alternatives.push_back({m.estimate, m.precision.vtpv});
  std::sort(
      report.alternatives.begin(), report.alternatives.end(),
      [](const Alternative<Scalar>& a, const Alternative<Scalar>& b) { return a.vtpv < b.vtpv; });
  report.notes.push_back(mirror_note(report, m, false));
}

/// The last step of solve(): the mirror pose compared (compare_mirror()), then the warning of an
/// alternative that fits as well (warn_indistinguishable()).
template <typename Scalar>
void compare_minima(const Problem<Scalar>& problem, const PointScan<Scalar>& scan,
                    const Options<Scalar>& options, Report<Scalar>& report) {
  compare_mirror(problem, scan, options, report);
  warn_indistinguishable(report);
}

}  // namespace resection::detail
