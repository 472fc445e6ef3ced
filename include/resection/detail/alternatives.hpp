#pragma once
/// \file detail/alternatives.hpp
/// Other minima: with few points (or none confirmed by the closed-form start) solve() adjusts
/// from every distinct closed-form hypothesis and keeps the distinct usable minima; the best is
/// the answer, the others within Options::alternative_vtpv_ratio of its vᵀPv are listed as
/// alternatives (the planar ambiguity of few points; for 3 points, the other exact solutions).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "../closed_form.hpp"
#include "../rotation.hpp"
#include "../solve.hpp"
#include "adjustment.hpp"
#include "format.hpp"
#include "problem_check.hpp"

namespace resection::detail {

/// Scale of the scene [m] (for comparing poses): the largest distance from the first point.
template <typename Scalar>
Scalar scene_scale(const Problem<Scalar>& problem) {
  Scalar s(0);
  const PointArrays<Scalar> pts = points_of(problem);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Scalar d = (pts.ground[i] - pts.ground[0]).norm();
    s = d > s ? d : s;
  }
  return s;
}

/// True when two adjusted orientations are the same minimum.
template <typename Scalar>
bool same_minimum(const ExteriorOrientation<Scalar>& a, const ExteriorOrientation<Scalar>& b,
                  Scalar scale) {
  const Matrix3<Scalar> Ra = rotation_matrix(a.omega, a.phi, a.kappa);
  const Matrix3<Scalar> Rb = rotation_matrix(b.omega, b.phi, b.kappa);
  return (a.position - b.position).norm() <= Scalar(1e-6) * (scale + Scalar(1)) &&
         (Ra - Rb).norm() <= Scalar(1e-8);
}

/// "Plausibility" of an exact 3-point solution: |cos| of the angle between the optical axis (z
/// of the image frame) and the normal of the plane of the first three ground points; 1 = the
/// image plane parallel to theirs (a vertical aerial image of level ground, a façade taken
/// square on), the geometry of most photographs.
template <typename Scalar>
Scalar plausibility(const Problem<Scalar>& problem, const ExteriorOrientation<Scalar>& eo) {
  using std::abs;
  const Matrix3<Scalar> M = rotation_matrix(eo.omega, eo.phi, eo.kappa);
  const PointArrays<Scalar> pts = points_of(problem);
  const Vector3<Scalar> normal =
      (pts.ground[1] - pts.ground[0]).cross(Vector3<Scalar>(pts.ground[2] - pts.ground[0]));
  return abs((M * normal.normalized()).z());
}

/// The distinct usable minima reached from the hypotheses of cf (those that fit at least half
/// as many points as the best), after `first` when it is usable; `scale`: scene_scale().
template <typename Scalar>
std::vector<Report<Scalar>> distinct_minima(const Problem<Scalar>& problem,
                                            const PointScan<Scalar>& scan,
                                            const ClosedFormResult& cf,
                                            const Options<Scalar>& options,
                                            const Report<Scalar>& first, Scalar scale) {
  std::vector<Report<Scalar>> minima;
  if (first.usable()) minima.push_back(first);
  for (const auto& h : cf.kept) {
    // Hypotheses that fit less than half as many points as the best are not near a minimum.
    if (2 * h.inliers < cf.kept.front().inliers) continue;
    Report<Scalar> r;
    adjust_from(problem, scan, h.pose.template cast<Scalar>(), options, r);
    if (!r.usable()) continue;
    bool known = false;
    for (const auto& m : minima) known = known || same_minimum(m.estimate, r.estimate, scale);
    if (!known) minima.push_back(std::move(r));
  }
  return minima;
}

/// The notes on the alternatives of `report`.
template <typename Scalar>
void note_alternatives(const Options<Scalar>& options, Report<Scalar>& report) {
  if (report.alternatives.empty()) return;
  if (report.precision.redundancy > 0)
    report.notes.push_back(
        "ambiguous: " + std::to_string(report.alternatives.size()) +
        " other minimum(s) with vᵀPv within a factor " +
        format_number(double(options.alternative_vtpv_ratio), "%g") +
        " of the best (listed as alternatives); few points, or nearly planar ones, allow "
        "more than one orientation");
  else
    report.notes.push_back(std::to_string(report.alternatives.size()) +
                           " other exact solution(s) of the three points (listed as "
                           "alternatives)");
}

/// Adjusts from every distinct closed-form hypothesis and keeps the distinct usable minima whose
/// vᵀPv is within Options::alternative_vtpv_ratio of the best, best first, as `alternatives` of
/// `report` (which becomes the best of them). The main answer: among exact solutions
/// (redundancy 0) the one nearest `nearest_to` when it is given, else the most plausible;
/// otherwise the smallest vᵀPv.
template <typename Scalar>
void search_alternatives(const Problem<Scalar>& problem, const PointScan<Scalar>& scan,
                         const ClosedFormResult& cf, const Options<Scalar>& options,
                         Report<Scalar>& report, const ExteriorOrientation<Scalar>* nearest_to) {
  const Scalar scale = scene_scale(problem);
  std::vector<Report<Scalar>> minima = distinct_minima(problem, scan, cf, options, report, scale);
  if (minima.empty()) return;
  auto key = [&](const Report<Scalar>& r) {
    if (nearest_to != nullptr && r.precision.redundancy == 0)
      return (r.estimate.to_vector() - nearest_to->to_vector()).template head<3>().norm() /
                 (scale + 1) +
             (rotation_matrix(r.estimate.omega, r.estimate.phi, r.estimate.kappa) -
              rotation_matrix(nearest_to->omega, nearest_to->phi, nearest_to->kappa))
                 .norm();
    if (r.precision.redundancy == 0) return -plausibility(problem, r.estimate);
    return r.precision.vtpv;
  };
  std::sort(minima.begin(), minima.end(),
            [&](const Report<Scalar>& a, const Report<Scalar>& b) { return key(a) < key(b); });
  const auto source = report.approximation_source;
  auto notes = report.notes;
  report = minima.front();
  report.approximation_source = source;
  report.notes = notes;
  const Scalar best =
      std::max(report.precision.vtpv, Scalar(1e-12) * Scalar(report.num_observations));
  report.alternatives.clear();
  for (std::size_t i = 1; i < minima.size(); ++i)
    if (report.precision.redundancy == 0 ||
        minima[i].precision.vtpv <= options.alternative_vtpv_ratio * best)
      report.alternatives.push_back({minima[i].estimate, minima[i].precision.vtpv});
  note_alternatives(options, report);
}

}  // namespace resection::detail
