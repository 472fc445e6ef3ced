#pragma once
// The pose of an image of a COLMAP model (--colmap) in COLMAP's convention beside the one the
// model stored: its qvec and tvec, their precision, and how far the adjustment moved it.

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <ostream>
#include <resection/resection.hpp>

#include "lang_pt.hpp"
#include "text.hpp"

namespace resect {

/// How far an adjusted pose lies from the one stored in the model: the distance of the
/// projection centres [model units] and the angle of the rotation between the two [rad]; NaN
/// when the image is not from a COLMAP model or has no estimate.
struct StoredDifference {
  double position = std::numeric_limits<double>::quiet_NaN();
  double rotation = std::numeric_limits<double>::quiet_NaN();
  bool known() const { return std::isfinite(position); }
};

inline StoredDifference difference_from_stored(const resection::ObservationFile& data,
                                               const resection::Report<double>& r) {
  StoredDifference d;
  if (!data.colmap_image_id || !data.approximation || !r.has_estimate()) return d;
  const auto& stored = *data.approximation;
  d.position = (r.estimate.position - stored.position).norm();
  d.rotation =
      resection::quaternion_of(r.estimate).angularDistance(resection::quaternion_of(stored));
  return d;
}

/// The text lines of the pose in COLMAP's convention, the stored one and the difference.
inline void print_colmap_pose(std::ostream& os, const resection::ObservationFile& data,
                              const resection::Report<double>& r) {
  if (!data.colmap_image_id) return;
  const auto a = resection::to_colmap(r.estimate);
  const StoredDifference d = difference_from_stored(data, r);
  os << fmt(tr("\nCOLMAP pose of image %u (cam_from_world: X_cam = R(qvec)·X + tvec)\n"),
            unsigned(*data.colmap_image_id));
  auto line = [&](const char* what, const resection::ColmapPose<double>& p) {
    os << fmt(tr("  %s qvec = (%.9f, %.9f, %.9f, %.9f), tvec = (%.6f, %.6f, %.6f)\n"), what,
              p.qvec.w(), p.qvec.x(), p.qvec.y(), p.qvec.z(), p.tvec(0), p.tvec(1), p.tvec(2));
  };
  line(tr("adjusted"), a);
  if (!data.approximation) {  // the identity: a photo the model had not posed
    os << tr("  stored   none (the identity: the model had not posed this photo)\n");
    return;
  }
  line(tr("stored  "), resection::to_colmap(*data.approximation));
  os << fmt(tr("  difference: projection centre %.6g (model units), rotation %s\n"), d.position,
            angle_text(d.rotation, 6).c_str());
}

}  // namespace resect
