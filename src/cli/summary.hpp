#pragma once
// The summary table resect prints after the reports of several images.

#include <algorithm>
#include <cmath>
#include <ostream>
#include <resection/resection.hpp>
#include <string>
#include <vector>

#include "colmap_pose.hpp"
#include "jobs.hpp"
#include "lang_pt.hpp"

namespace resect {

/// One image's row: status, σ̂0, the EOP, the largest |w| or |τ|, the RMS of the check points.
inline void print_summary_row(std::ostream& os, const Job& j, std::size_t width, int aw) {
  const std::string name = pad_right(j.image.empty() ? j.file : j.image, width);
  if (j.data == nullptr) {
    os << "  " << name << " " << pad_right(tr("unreadable"), 24) << "  " << j.error.what() << "\n";
    return;
  }
  const auto& r = j.out().screening.report;
  const auto& q = j.out().screening.quality;
  const std::string status = pad_right(tr(resection::to_string(r.status)), 24);
  if (!r.usable()) {
    os << "  " << name << " " << status << "\n";
    return;
  }
  const auto& e = r.estimate;
  const double s0 =
      r.precision.redundancy > 0 ? std::sqrt(r.precision.sigma0_squared) : std::nan("");
  const std::string check = r.check_points.empty()
                                ? std::string("-")
                                : fmt("%.4f %.4f", r.check_rms.x(), r.check_rms.y());
  Eigen::Vector3d centre = e.position, angles(e.omega, e.phi, e.kappa);
  const char* position = " %8.4f %14.4f %14.4f %11.4f";
#ifdef RESECTION_HAVE_GEODESY
  if (j.geo != nullptr && j.geo->frame) {  // in the CRS, the attitude to its grid (or level)
    const InCrs c = in_crs(*j.geo->frame, r, shown_covariance(r));
    centre = c.centre;
    angles = j.geo->frame->geographic_crs() || !std::isfinite(c.convergence) ? c.level.angles
                                                                             : c.grid.angles;
    if (j.geo->frame->geographic_crs()) position = " %8.4f %14.9f %14.9f %11.4f";
  }
#endif
  os << "  " << name << " " << status << fmt(position, s0, centre.x(), centre.y(), centre.z())
     << " " << angle_field(angles(0), aw, 6) << " " << angle_field(angles(1), aw, 6) << " "
     << angle_field(angles(2), aw, 6)
     << fmt(" %7.3f %15s\n", q.computed ? std::abs(q.worst_statistic) : std::nan(""),
            check.c_str());
}

/// The table of all images, one row each in input order; angles in the --angles unit.
inline void print_summary(std::ostream& os, const std::vector<Job>& all) {
  int usable = 0;
  for (const Job& j : all) usable += j.exit == kExitOk ? 1 : 0;
  os << fmt(tr("\n==== Summary: %zu images, %d usable ====\n"), all.size(), usable);
  os << fmt(
      tr("  (σ̂0: a-posteriori std dev of unit weight; X0 Y0 Z0 [m]; ω φ κ [%s]; max |w|: the\n"
         "  largest test statistic of a photo coordinate; check RMS x, y [mm])\n"),
      angle_unit());
  if (std::any_of(all.begin(), all.end(),
                  [](const Job& j) { return j.geo && !j.geo->crs.empty(); }))
    os << tr(
        "  (with `crs`: X0 Y0 Z0 in the CRS, along its axes; ω φ κ relative to its map "
        "grid, or to the local level frame for latitude and longitude)\n");
  std::size_t width = 5;
  for (const Job& j : all) width = std::max(width, (j.image.empty() ? j.file : j.image).size());
  const int aw = style().angles == Style::Angles::dms ? 16 : 11;
  os << "  " << pad_right(tr("image"), width) << " " << pad_right(tr("status"), 24)
     << fmt(" %8s %14s %14s %11s", "σ̂0", "X0", "Y0", "Z0") << pad_left("ω", std::size_t(aw + 1))
     << pad_left("φ", std::size_t(aw + 1)) << pad_left("κ", std::size_t(aw + 1))
     << fmt(" %7s %15s\n", "max|w|", tr("check RMS"));
  for (const Job& j : all) print_summary_row(os, j, width, aw);
}

/// One photo's row of a COLMAP model: status, the matches used of those read, the points flagged
/// (beyond the critical value) and removed, σ̂0, and how far the pose moved from the stored one.
inline void print_colmap_summary_row(std::ostream& os, const Job& j, std::size_t width) {
  const std::string name = pad_right(j.image, width);
  if (j.data == nullptr) {
    os << "  " << name << " " << pad_right(tr("not solved"), 24) << "  " << j.error.message << "\n";
    return;
  }
  const auto& sc = j.out().screening;
  const auto& r = sc.report;
  const std::size_t n = j.data->problem.points.size(), removed = sc.rejected.size();
  const std::size_t flagged = (sc.quality.computed ? sc.quality.num_flagged : 0) + removed;
  const double s0 =
      r.precision.redundancy > 0 ? std::sqrt(r.precision.sigma0_squared) : std::nan("");
  const StoredDifference d = difference_from_stored(*j.data, r);
  os << "  " << name << " " << pad_right(tr(resection::to_string(r.status)), 24)
     << fmt(" %13s %7zu %8s", fmt("%zu/%zu", n - removed, n).c_str(), flagged,
            std::isfinite(s0) ? fmt("%.4f", s0).c_str() : "-");
  if (d.known()) os << fmt(" %12.6g ", d.position) << angle_field(d.rotation, 12, 6);
  os << "\n";
}

/// The table of the photos of a COLMAP model (--colmap), one row each in the model's order.
inline void print_colmap_summary(std::ostream& os, const std::vector<Job>& all) {
  int usable = 0;
  for (const Job& j : all) usable += j.exit == kExitOk ? 1 : 0;
  os << fmt(tr("\n==== Summary: %zu photos of the COLMAP model, %d usable ====\n"), all.size(),
            usable);
  os << fmt(tr("  (matches: used/read; flagged: beyond the critical value or removed; σ̂0: "
               "a-posteriori std dev\n  of unit weight; ΔC: distance of the projection centre "
               "from the stored one [model units];\n  Δrot: angle of the rotation from the "
               "stored one [%s])\n"),
            angle_unit());
  if (std::any_of(all.begin(), all.end(),
                  [](const Job& j) { return j.geo && !j.geo->crs.empty(); }))
    os << tr(
        "  (with `crs`: X0 Y0 Z0 in the CRS, along its axes; ω φ κ relative to its map "
        "grid, or to the local level frame for latitude and longitude)\n");
  std::size_t width = 5;
  for (const Job& j : all) width = std::max(width, j.image.size());
  os << "  " << pad_right(tr("photo"), width) << " " << pad_right(tr("status"), 24)
     << fmt(" %13s %7s %8s %12s %12s\n", tr("matches"), tr("flagged"), "σ̂0", "ΔC", "Δrot");
  for (const Job& j : all) print_colmap_summary_row(os, j, width);
}

}  // namespace resect
