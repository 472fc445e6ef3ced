#pragma once
/// \file detail/kernels/point_scan.hpp
/// Kernel: the sums of the pass over the points that precedes every adjustment — Σd and the
/// upper triangle of Σd·dᵀ (d = X − origin) for the centroid and the scatter of the ground
/// points, and max |(x, y) − image0|² for the extent of the photo points — two points at a
/// time, calling a visitor on each point in order for the checks made in the same pass.
/// scan_sums_reference() is the same, one point at a time.

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <type_traits>
#include <vector>

#include "lanes.hpp"
#include "switches.hpp"

namespace resection::detail::kernels {

/// The sums of a scan, relative to `origin` (ground [m]) and `image0` (photo [mm]).
template <typename Scalar>
struct ScanSums {
  Eigen::Matrix<Scalar, 3, 1> d = Eigen::Matrix<Scalar, 3, 1>::Zero();  ///< Σd [m]
  /// Σd·dᵀ [m²] (both triangles).
  Eigen::Matrix<Scalar, 3, 3> dd = Eigen::Matrix<Scalar, 3, 3>::Zero();
  /// max over the points of |(x, y) − image0|² [mm²] (std::max's treatment of NaN: a NaN
  /// after the first point is passed over).
  Scalar extent2 = Scalar(0);
};

/// The reference of scan_sums(): one point at a time.
template <typename Scalar, typename Point, class Visit>
ScanSums<Scalar> scan_sums_reference(const std::vector<Point>& points,
                                     const Eigen::Matrix<Scalar, 3, 1>& origin,
                                     const Eigen::Matrix<Scalar, 2, 1>& image0, Visit&& visit) {
  ScanSums<Scalar> s;
  for (const Point& p : points) {
    const Eigen::Matrix<Scalar, 3, 1> d = p.ground - origin;
    const Eigen::Matrix<Scalar, 2, 1> e = p.image - image0;
    s.d += d;
    s.dd.noalias() += d * d.transpose();
    const Scalar e2 = e(0) * e(0) + e(1) * e(1);
    s.extent2 = s.extent2 < e2 ? e2 : s.extent2;
    visit(p);
  }
  return s;
}

#if RESECTION_HAVE_LANES
/// Lane sums of a scan: Σd per axis, the upper triangle of Σd·dᵀ and the largest |e|².
struct ScanLanes {
  Lanes s0 = splat(0.0), s1 = splat(0.0), s2 = splat(0.0);
  Lanes S00 = splat(0.0), S01 = splat(0.0), S02 = splat(0.0), S11 = splat(0.0), S12 = splat(0.0),
        S22 = splat(0.0), extent2 = splat(0.0);

  void add(Lanes dX, Lanes dY, Lanes dZ, Lanes ex, Lanes ey) {
    s0 += dX;
    s1 += dY;
    s2 += dZ;
    S00 += dX * dX;
    S01 += dX * dY;
    S02 += dX * dZ;
    S11 += dY * dY;
    S12 += dY * dZ;
    S22 += dZ * dZ;
    const Lanes e2 = ex * ex + ey * ey;
    for (int k = 0; k < 2; ++k) extent2[k] = extent2[k] < e2[k] ? e2[k] : extent2[k];
  }
};
#endif

#if RESECTION_HAVE_LANES
/// scan_sums() two points at a time, the last one of an odd count beside a zero.
template <typename Point, class Visit>
ScanSums<double> scan_sums_lanes(const std::vector<Point>& points,
                                 const Eigen::Matrix<double, 3, 1>& origin,
                                 const Eigen::Matrix<double, 2, 1>& image0, Visit&& visit) {
  ScanLanes L;
  const std::size_t n = points.size();
  std::size_t i = 0;
  for (; i + 1 < n; i += 2) {
    const auto& p = points[i];
    const auto& q = points[i + 1];
    L.add(Lanes{p.ground(0), q.ground(0)} - origin(0), Lanes{p.ground(1), q.ground(1)} - origin(1),
          Lanes{p.ground(2), q.ground(2)} - origin(2), Lanes{p.image(0), q.image(0)} - image0(0),
          Lanes{p.image(1), q.image(1)} - image0(1));
    visit(p);
    visit(q);
  }
  if (i < n) {
    const auto& p = points[i];
    const Eigen::Matrix<double, 3, 1> d = p.ground - origin;
    const Eigen::Matrix<double, 2, 1> e = p.image - image0;
    L.add(Lanes{d(0), 0.0}, Lanes{d(1), 0.0}, Lanes{d(2), 0.0}, Lanes{e(0), 0.0}, Lanes{e(1), 0.0});
    visit(p);
  }
  ScanSums<double> s;
  s.d << lane_sum(L.s0), lane_sum(L.s1), lane_sum(L.s2);
  s.dd(0, 0) = lane_sum(L.S00);
  s.dd(0, 1) = s.dd(1, 0) = lane_sum(L.S01);
  s.dd(0, 2) = s.dd(2, 0) = lane_sum(L.S02);
  s.dd(1, 1) = lane_sum(L.S11);
  s.dd(1, 2) = s.dd(2, 1) = lane_sum(L.S12);
  s.dd(2, 2) = lane_sum(L.S22);
  // the larger lane, or their sum when that is not finite (a NaN or ∞ kept)
  const double e2 = lane_sum(L.extent2);
  s.extent2 = std::isfinite(e2) ? (L.extent2[0] < L.extent2[1] ? L.extent2[1] : L.extent2[0]) : e2;
  return s;
}
#endif

/// Σd, Σd·dᵀ and max |e|² over the points (d = X − origin, e = (x, y) − image0), calling
/// visit(p) on every point in order: in double two points at a time (scan_sums_lanes()); with
/// the kernel switched off, and for other scalars, the reference.
template <typename Scalar, typename Point, class Visit>
ScanSums<Scalar> scan_sums(const std::vector<Point>& points,
                           const Eigen::Matrix<Scalar, 3, 1>& origin,
                           const Eigen::Matrix<Scalar, 2, 1>& image0, Visit&& visit) {
#if RESECTION_HAVE_LANES
  if constexpr (std::is_same<Scalar, double>::value && !kSwitchable) {
    return scan_sums_lanes(points, origin, image0, visit);
  } else {
    if constexpr (std::is_same<Scalar, double>::value)
      if (switches().scan_lanes) return scan_sums_lanes(points, origin, image0, visit);
    return scan_sums_reference(points, origin, image0, visit);
  }
#else
  return scan_sums_reference(points, origin, image0, visit);
#endif
}

}  // namespace resection::detail::kernels
