#pragma once
// What resect computed for one input, and how its reports find a point's final index and
// quality record.

#include <cstddef>
#include <optional>
#include <resection/io.hpp>
#include <resection/resection.hpp>
#include <vector>

namespace resect {

/// What resect computed: the final adjustment (plain, after data snooping, or after robust
/// estimation) of the points it kept, with its quality control.
struct Outcome {
  enum class Mode { plain, snooping, robust };
  Mode mode = Mode::plain;
  resection::RobustOptions<double> robust;  ///< used when mode == robust
  /// For plain: all points kept (`kept` left empty: see final_index()), nothing rejected.
  resection::Screening<double> screening;
  /// The levels the quality was assessed with; its per-point records are not stored
  /// (QualityOptions::store_points false) but computed while writing (PointRecords).
  resection::QualityOptions<double> quality_options;
};

/// The problem of the final adjustment: the input's own in plain mode (not copied), the
/// screened one otherwise.
inline const resection::Problem<double>& final_problem_of(const resection::ObservationFile& data,
                                                          const Outcome& out) {
  return out.mode == Outcome::Mode::plain ? data.problem : out.screening.problem;
}

/// The quality records of the final adjustment's points: Quality::points when they were stored,
/// else computed one at a time (resection::PointAssessor; the same values) — so that a report of
/// 10⁶ points does not first write 176 MB of records to fresh memory. Use when
/// out.screening.quality.computed.
class PointRecords {
 public:
  PointRecords(const resection::ObservationFile& data, const Outcome& out)
      : quality_(out.screening.quality) {
    const auto& pb = final_problem_of(data, out);
    if (quality_.computed && out.screening.report.usable() &&
        quality_.points.size() != pb.points.size())
      assessor_.emplace(pb, out.screening.report, out.quality_options);
  }
  /// The record of point k of the final adjustment.
  resection::PointQuality<double> operator[](std::size_t k) const {
    return assessor_ ? assessor_->point(k) : quality_.points[k];
  }

 private:
  const resection::Quality<double>& quality_;
  std::optional<resection::PointAssessor<double>> assessor_;
};

/// For every input point, its index in the final adjustment, or −1 when it was removed; in
/// plain mode the point's own index (all kept: no table is built).
class FinalIndex {
 public:
  FinalIndex(const Outcome& out, std::size_t n) : plain_(out.mode == Outcome::Mode::plain) {
    if (plain_) return;
    index_.assign(n, -1);
    for (std::size_t j = 0; j < out.screening.kept.size(); ++j)
      index_[out.screening.kept[j]] = std::ptrdiff_t(j);
  }
  std::ptrdiff_t operator[](std::size_t i) const { return plain_ ? std::ptrdiff_t(i) : index_[i]; }

 private:
  bool plain_;
  std::vector<std::ptrdiff_t> index_;
};

/// final_index(out, n)[i]: input point i's index in the final adjustment (−1: removed); n is the
/// number of input points.
inline FinalIndex final_index(const Outcome& out, std::size_t n) {
  return FinalIndex(out, n);
}

/// The distortion an interior orientation applies where it is largest in the image: |Δ| [mm]
/// at the corner of the image (with `image`: the largest of its four corners), else at the
/// control point farthest from the principal point, r [mm] from the principal point.
struct CornerDistortion {
  bool at_corner = false;  ///< the image's corner (else the farthest control point)
  double radius = 0;       ///< r [mm]
  double magnitude = 0;    ///< |Δ| [mm]
  /// A corner where the camera model cannot be inverted: its distortion folds over before it
  /// (a self-calibration extrapolated beyond its points), or a fisheye's corner lies beyond
  /// 90°; left out of radius and magnitude.
  bool folds = false;
  /// A fisheye's r = f·θ is a projection of its own, not a distortion of the pin-hole: no
  /// radius and magnitude, only `folds`.
  bool fisheye = false;
};

/// CornerDistortion of `io` over the image of `data`; nothing when `io` has no distortion.
inline std::optional<CornerDistortion> corner_distortion(
    const resection::ObservationFile& data, const resection::InteriorOrientation<double>& io) {
  const auto& fd = io.forward_distortion;
  if (!io.distorted()) return std::nullopt;
  const Eigen::Vector2d pp(io.x0, io.y0);
  std::vector<Eigen::Vector2d> where;
  if (data.pixels) {
    const double w = data.pixels->width / 2 * data.pixels->pixel_size,
                 h = data.pixels->height / 2 * data.pixels->pixel_size;
    where = {{w, h}, {-w, h}, {w, -h}, {-w, -h}};
  } else {
    for (const auto& p : data.problem.points) where.push_back(p.image);
  }
  CornerDistortion c;
  c.at_corner = bool(data.pixels);
  c.fisheye = fd.enabled && fd.fisheye;
  for (const auto& x : where) {
    const Eigen::Vector2d u = x - pp;
    // |ideal − observed|: Δ(u) of the photogrammetric correction, or what a camera model's
    // forward distortion moved (NaN where it cannot be inverted: left out)
    Eigen::Vector2d ideal = resection::undistort(io, x);
    if (fd.enabled) ideal.y() *= fd.aspect;  // the pin-hole of fx and fy: fy/fx is no distortion
    const double m = (ideal - u).norm();
    if (std::isnan(m)) {
      c.folds = true;
      continue;
    }
    if (c.fisheye) continue;
    // the corner where |Δ| is largest; without `image` the farthest point
    if (data.pixels ? m > c.magnitude : u.norm() > c.radius) c.radius = u.norm(), c.magnitude = m;
  }
  return c;
}

}  // namespace resect
