#pragma once
/// \file camera_models.hpp
/// The camera models of computer vision: COLMAP's (src/colmap/sensor/models.h) and OpenCV's
/// camera matrix with its distCoeffs, exactly as they define them, in pixels, and their place
/// in this library's photogrammetric frame.
///
/// Every model is u = fx·a' + cx, v = fy·b' + cy [px] with (a', b') the forward distortion of
/// the normalised point (a, b) = (Xc/Zc, Yc/Zc) (forward_distortion.hpp; camera frame x right, y
/// down, z forward), and each one's parameters are some of fx fy cx cy and the coefficients of
/// that one formula. So the adjustment is the same code for all of them: the model becomes an
/// InteriorOrientation (interior()) with f = fx·(pixel size), the principal point from (cx, cy),
/// and the distortion in InteriorOrientation::forward_distortion — no virtual call and no switch
/// per point.
///
/// Pixel conventions. COLMAP puts the centre of the top-left pixel at (0.5, 0.5) (integer
/// coordinates are pixel corners), as this library's PixelGrid does; OpenCV puts it at (0, 0)
/// (integer coordinates are pixel centres). Each model carries its convention, and a pixel of a
/// model becomes a pixel of the grid by adding grid_offset() to both coordinates.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "forward_distortion.hpp"
#include "observations.hpp"
#include "orientation.hpp"

namespace resection {

/// Where a camera model puts the centre of the top-left pixel.
enum class PixelConvention {
  colmap,  ///< at (0.5, 0.5): integer coordinates are pixel corners (COLMAP, PixelGrid)
  opencv,  ///< at (0, 0): integer coordinates are pixel centres (cv::projectPoints)
};

/// What a pixel of convention c gains to become a pixel of PixelGrid [px].
inline double grid_offset(PixelConvention c) {
  return c == PixelConvention::opencv ? 0.5 : 0.0;
}

/// The camera models, in the order of kCameraModels.
enum class CameraModelId {
  simple_pinhole,
  pinhole,
  simple_radial,
  radial,
  opencv,
  opencv_fisheye,
  full_opencv,
  simple_radial_fisheye,
  radial_fisheye,
  thin_prism_fisheye,
  opencv_distcoeffs,
};

/// A camera model's name, its COLMAP id, its parameters and its pixel convention.
struct CameraModelInfo {
  const char* name;    ///< COLMAP's name (OPENCV_DISTCOEFFS: OpenCV's camera matrix and distCoeffs)
  const char* params;  ///< the parameters' names, in order
  /// The accepted numbers of parameters (0 ends the list): OpenCV's distCoeffs have 4, 5, 8 or
  /// 12 coefficients.
  std::array<int, 4> counts;
  CameraModelId id;
  int colmap_id;  ///< COLMAP's model id in cameras.bin (−1: not a COLMAP model)
  PixelConvention convention;
};

/// COLMAP's models (ids as in its cameras.bin; FOV, id 7, is not among them) and OpenCV's
/// cv::calibrateCamera / cv::projectPoints model (distCoeffs k1 k2 p1 p2 [k3 [k4 k5 k6 [s1 s2 s3
/// s4]]]; the 14-coefficient tilted model is not).
inline constexpr CameraModelInfo kCameraModels[] = {
    {"SIMPLE_PINHOLE", "f cx cy", {3}, CameraModelId::simple_pinhole, 0, PixelConvention::colmap},
    {"PINHOLE", "fx fy cx cy", {4}, CameraModelId::pinhole, 1, PixelConvention::colmap},
    {"SIMPLE_RADIAL", "f cx cy k", {4}, CameraModelId::simple_radial, 2, PixelConvention::colmap},
    {"RADIAL", "f cx cy k1 k2", {5}, CameraModelId::radial, 3, PixelConvention::colmap},
    {"OPENCV", "fx fy cx cy k1 k2 p1 p2", {8}, CameraModelId::opencv, 4, PixelConvention::colmap},
    {"OPENCV_FISHEYE",
     "fx fy cx cy k1 k2 k3 k4",
     {8},
     CameraModelId::opencv_fisheye,
     5,
     PixelConvention::colmap},
    {"FULL_OPENCV",
     "fx fy cx cy k1 k2 p1 p2 k3 k4 k5 k6",
     {12},
     CameraModelId::full_opencv,
     6,
     PixelConvention::colmap},
    {"SIMPLE_RADIAL_FISHEYE",
     "f cx cy k",
     {4},
     CameraModelId::simple_radial_fisheye,
     8,
     PixelConvention::colmap},
    {"RADIAL_FISHEYE",
     "f cx cy k1 k2",
     {5},
     CameraModelId::radial_fisheye,
     9,
     PixelConvention::colmap},
    {"THIN_PRISM_FISHEYE",
     "fx fy cx cy k1 k2 p1 p2 k3 k4 sx1 sy1",
     {12},
     CameraModelId::thin_prism_fisheye,
     10,
     PixelConvention::colmap},
    {"OPENCV_DISTCOEFFS",
     "fx fy cx cy k1 k2 p1 p2 [k3 [k4 k5 k6 [s1 s2 s3 s4]]]",
     {8, 9, 12, 16},
     CameraModelId::opencv_distcoeffs,
     -1,
     PixelConvention::opencv},
};

/// The model called `name` (exactly as written above), or null.
inline const CameraModelInfo* find_camera_model(std::string_view name) {
  for (const auto& m : kCameraModels)
    if (name == m.name) return &m;
  return nullptr;
}

/// The model of COLMAP id `colmap_id`, or null.
inline const CameraModelInfo* find_colmap_model(int colmap_id) {
  for (const auto& m : kCameraModels)
    if (m.colmap_id >= 0 && m.colmap_id == colmap_id) return &m;
  return nullptr;
}

/// Whether `n` parameters are a count model `m` accepts.
inline bool accepts_count(const CameraModelInfo& m, std::size_t n) {
  for (const int c : m.counts)
    if (c > 0 && std::size_t(c) == n) return true;
  return false;
}

/// "3" or "8, 9, 12 or 16": the counts model `m` accepts.
inline std::string count_list(const CameraModelInfo& m) {
  std::string s;
  std::size_t k = 0;
  while (k < m.counts.size() && m.counts[k] > 0) ++k;
  for (std::size_t i = 0; i < k; ++i)
    s += (i == 0 ? "" : i + 1 == k ? " or " : ", ") + std::to_string(m.counts[i]);
  return s;
}

/// A camera as OpenCV takes it: the camera matrix K (OpenCV's pixels, the centre of the top-left
/// pixel at (0, 0)) and the distortion coefficients of cv::projectPoints (distCoeffs: 4, 5, 8 or
/// 12) or, with `fisheye`, the D = (k1, k2, k3, k4) of cv::fisheye::projectPoints.
struct OpenCvIntrinsics {
  bool ok = false;  ///< false: OpenCV has no model of this camera (THIN_PRISM_FISHEYE)
  bool fisheye = false;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  std::vector<double> dist;
};

/// A camera model and its parameters (in its order, pixels and unitless coefficients).
struct CameraModel {
  const CameraModelInfo* info = nullptr;
  std::vector<double> params;

  /// A single focal length (SIMPLE_* and RADIAL*) serves both axes.
  bool single_focal() const { return info->params[0] == 'f' && info->params[1] == ' '; }
  double fx() const { return params[0]; }
  double fy() const { return single_focal() ? params[0] : params[1]; }
  double cx() const { return params[single_focal() ? 1 : 2]; }
  double cy() const { return params[single_focal() ? 2 : 3]; }

  /// The model's distortion as one forward distortion (the aspect fy/fx included).
  ForwardDistortion<double> distortion() const {
    ForwardDistortion<double> d;
    d.enabled = true;
    d.aspect = fy() / fx();
    const double* k = params.data() + (single_focal() ? 3 : 4);  // after fx fy cx cy
    switch (info->id) {
      case CameraModelId::simple_pinhole:
      case CameraModelId::pinhole:
        break;
      case CameraModelId::simple_radial_fisheye:
        d.fisheye = true;
        [[fallthrough]];
      case CameraModelId::simple_radial:
        d.radial(0) = k[0];
        break;
      case CameraModelId::radial_fisheye:
        d.fisheye = true;
        [[fallthrough]];
      case CameraModelId::radial:
        d.radial << k[0], k[1], 0, 0;
        break;
      case CameraModelId::opencv:
        d.radial << k[0], k[1], 0, 0;
        d.tangential << k[2], k[3];
        break;
      case CameraModelId::opencv_fisheye:
        d.fisheye = true;
        d.radial << k[0], k[1], k[2], k[3];
        break;
      case CameraModelId::full_opencv:
        d.radial << k[0], k[1], k[4], 0;
        d.tangential << k[2], k[3];
        d.rational << k[5], k[6], k[7];
        break;
      case CameraModelId::thin_prism_fisheye:
        d.fisheye = true;
        d.radial << k[0], k[1], k[4], k[5];
        d.tangential << k[2], k[3];
        d.prism << k[6], 0, k[7], 0;
        break;
      case CameraModelId::opencv_distcoeffs: {
        const std::size_t n = params.size() - 4;
        d.radial << k[0], k[1], n > 4 ? k[4] : 0.0, 0;
        d.tangential << k[2], k[3];
        if (n > 5) d.rational << k[5], k[6], k[7];
        if (n > 8) d.prism << k[8], k[9], k[10], k[11];
        break;
      }
    }
    return d;
  }

  /// The pixel (u, v) [px, the model's convention] of a point (Xc, Yc, Zc) of the camera frame
  /// of computer vision (x right, y down, z forward; Zc > 0 in front).
  Eigen::Vector2d pixel(const Eigen::Vector3d& Xc) const {
    const Eigen::Vector2d d = distortion().apply(Eigen::Vector2d(Xc(0) / Xc(2), Xc(1) / Xc(2)));
    return {fx() * d(0) + cx(), fy() * d(1) + cy()};
  }

  /// The same camera as OpenCV takes it (OpenCvIntrinsics): K with (cx, cy) in OpenCV's pixels
  /// (COLMAP's less ½), and the coefficients in OpenCV's order.
  OpenCvIntrinsics opencv() const {
    OpenCvIntrinsics o;
    const auto d = distortion();
    const double shift = 0.5 - grid_offset(info->convention);  // COLMAP → OpenCV: −½ px
    o.K << fx(), 0, cx() - shift, 0, fy(), cy() - shift, 0, 0, 1;
    o.fisheye = d.fisheye;
    if (d.fisheye) {  // cv::fisheye: θd = θ(1 + k1θ² + k2θ⁴ + k3θ⁶ + k4θ⁸), nothing else
      o.ok = d.tangential.isZero(0) && d.prism.isZero(0);
      o.dist = {d.radial(0), d.radial(1), d.radial(2), d.radial(3)};
      return o;
    }
    o.ok = true;
    o.dist = {d.radial(0), d.radial(1), d.tangential(0), d.tangential(1)};
    const bool rational = !d.rational.isZero(0), prism = !d.prism.isZero(0);
    if (d.radial(2) != 0 || rational || prism) o.dist.push_back(d.radial(2));
    if (rational || prism)
      o.dist.insert(o.dist.end(), {d.rational(0), d.rational(1), d.rational(2)});
    if (prism) o.dist.insert(o.dist.end(), {d.prism(0), d.prism(1), d.prism(2), d.prism(3)});
    return o;
  }

  /// The interior orientation of this camera on an image of `grid` (W × H px of PS mm): f =
  /// fx·PS, (x0, y0) = grid.photo((cx, cy) + grid_offset()) [mm], the distortion forward
  /// (see the file comment).
  InteriorOrientation<double> interior(const PixelGrid& grid) const {
    InteriorOrientation<double> io;
    io.f = fx() * grid.pixel_size;
    const Eigen::Vector2d pp = photo(grid, Eigen::Vector2d(cx(), cy()));
    io.x0 = pp(0);
    io.y0 = pp(1);
    io.forward_distortion = distortion();
    return io;
  }

  /// This model with fx, fy, cx, cy from the interior orientation `io` on `grid` (the inverse of
  /// interior(): fx = f/PS, fy = fx·(fy/fx of the model), (cx, cy) the pixel of (x0, y0)); the
  /// distortion coefficients as they are. For a self-calibration's adjusted f, x0, y0.
  CameraModel with_interior(const InteriorOrientation<double>& io, const PixelGrid& grid) const {
    CameraModel m = *this;
    const double o = grid_offset(info->convention);
    const double aspect = fy() / fx();
    const Eigen::Vector2d c = grid.pixel(Eigen::Vector2d(io.x0, io.y0)) - Eigen::Vector2d(o, o);
    const std::size_t k = single_focal() ? 1 : 2;  // where cx is
    m.params[0] = io.f / grid.pixel_size;
    if (!single_focal()) m.params[1] = m.params[0] * aspect;
    m.params[k] = c(0);
    m.params[k + 1] = c(1);
    return m;
  }

  /// The photo coordinates [mm] of a pixel (u, v) of this model's convention on `grid`.
  Eigen::Vector2d photo(const PixelGrid& grid, const Eigen::Vector2d& uv) const {
    const double o = grid_offset(info->convention);
    return grid.photo(uv + Eigen::Vector2d(o, o));
  }
};

/// The names of the models, space-separated (colmap_only: COLMAP's only), for messages.
inline std::string camera_model_names(bool colmap_only) {
  std::string names;
  for (const auto& m : kCameraModels)
    if (!colmap_only || m.colmap_id >= 0) names += (names.empty() ? "" : " ") + std::string(m.name);
  return names;
}

/// Where a camera model cannot be inverted, for the messages that name such a point.
inline constexpr const char* kBeyondCameraField =
    "where the camera model cannot be inverted (beyond its field: its distortion folds over "
    "there, or a fisheye's 90°)";

/// The camera model `name` with `params`, or the message saying what is wrong with them (an
/// unknown name, with the known ones; a wrong count, with the parameters' names; a focal
/// length that is not > 0; a parameter that is not finite).
inline std::string make_camera_model(std::string_view name, const std::vector<double>& params,
                                     CameraModel& out) {
  const CameraModelInfo* m = find_camera_model(name);
  if (m == nullptr) {
    const std::string known = camera_model_names(false);
    if (name == "FOV") return "the camera model FOV is not supported (known: " + known + ")";
    return "unknown camera model `" + std::string(name) + "` (known: " + known + ")";
  }
  if (!accepts_count(*m, params.size()))
    return std::string("the camera model ") + m->name + " takes " + count_list(*m) +
           " parameters (" + m->params + "), not " + std::to_string(params.size()) +
           (m->id == CameraModelId::opencv && params.size() > 8
                ? " (OpenCV's camera matrix with 5, 8 or 12 distCoeffs: OPENCV_DISTCOEFFS)"
                : "");
  for (const double p : params)
    if (!std::isfinite(p)) return std::string("a parameter of ") + m->name + " is not finite";
  out.info = m;
  out.params = params;
  if (!(out.fx() > 0) || !(out.fy() > 0))
    return std::string("the focal length of ") + m->name + " must be > 0 [px]";
  return {};
}

}  // namespace resection
