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
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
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
  fov,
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
  bool fisheye;  ///< the equidistant angle replaces the radius (forward_distortion.hpp)
  bool fov;      ///< the FOV mapping replaces the radius (forward_distortion.hpp)
  /// The entry of the interior parameter vector (IopIndex) each parameter sets: fx (or f) kF,
  /// fy kAspect (as fy/fx), cx kPpx, cy kPpy, each coefficient its place in k1 … s4.
  std::array<int, 16> slots;
};

/// COLMAP's models (ids as in its cameras.bin) and OpenCV's
/// cv::calibrateCamera / cv::projectPoints model (distCoeffs k1 k2 p1 p2 [k3 [k4 k5 k6 [s1 s2 s3
/// s4]]]; the 14-coefficient tilted model is not). COLMAP's fisheye k1 … k4 are the
/// coefficients of θ² … θ⁸ (kFk1 … kFk4), OpenCV's k4 k5 k6 the denominator (kFd1 … kFd3).
inline constexpr CameraModelInfo kCameraModels[] = {
    {"SIMPLE_PINHOLE",
     "f cx cy",
     {3},
     CameraModelId::simple_pinhole,
     0,
     PixelConvention::colmap,
     false,
     false,
     {kF, kPpx, kPpy}},
    {"PINHOLE",
     "fx fy cx cy",
     {4},
     CameraModelId::pinhole,
     1,
     PixelConvention::colmap,
     false,
     false,
     {kF, kAspect, kPpx, kPpy}},
    {"SIMPLE_RADIAL",
     "f cx cy k",
     {4},
     CameraModelId::simple_radial,
     2,
     PixelConvention::colmap,
     false,
     false,
     {kF, kPpx, kPpy, kFk1}},
    {"RADIAL",
     "f cx cy k1 k2",
     {5},
     CameraModelId::radial,
     3,
     PixelConvention::colmap,
     false,
     false,
     {kF, kPpx, kPpy, kFk1, kFk2}},
    {"OPENCV",
     "fx fy cx cy k1 k2 p1 p2",
     {8},
     CameraModelId::opencv,
     4,
     PixelConvention::colmap,
     false,
     false,
     {kF, kAspect, kPpx, kPpy, kFk1, kFk2, kFp1, kFp2}},
    {"OPENCV_FISHEYE",
     "fx fy cx cy k1 k2 k3 k4",
     {8},
     CameraModelId::opencv_fisheye,
     5,
     PixelConvention::colmap,
     true,
     false,
     {kF, kAspect, kPpx, kPpy, kFk1, kFk2, kFk3, kFk4}},
    {"FULL_OPENCV",
     "fx fy cx cy k1 k2 p1 p2 k3 k4 k5 k6",
     {12},
     CameraModelId::full_opencv,
     6,
     PixelConvention::colmap,
     false,
     false,
     {kF, kAspect, kPpx, kPpy, kFk1, kFk2, kFp1, kFp2, kFk3, kFd1, kFd2, kFd3}},
    {"SIMPLE_RADIAL_FISHEYE",
     "f cx cy k",
     {4},
     CameraModelId::simple_radial_fisheye,
     8,
     PixelConvention::colmap,
     true,
     false,
     {kF, kPpx, kPpy, kFk1}},
    {"RADIAL_FISHEYE",
     "f cx cy k1 k2",
     {5},
     CameraModelId::radial_fisheye,
     9,
     PixelConvention::colmap,
     true,
     false,
     {kF, kPpx, kPpy, kFk1, kFk2}},
    {"THIN_PRISM_FISHEYE",
     "fx fy cx cy k1 k2 p1 p2 k3 k4 sx1 sy1",
     {12},
     CameraModelId::thin_prism_fisheye,
     10,
     PixelConvention::colmap,
     true,
     false,
     {kF, kAspect, kPpx, kPpy, kFk1, kFk2, kFp1, kFp2, kFk3, kFk4, kFs1, kFs3}},
    {"FOV",
     "fx fy cx cy omega",
     {5},
     CameraModelId::fov,
     7,
     PixelConvention::colmap,
     false,
     true,
     {kF, kAspect, kPpx, kPpy, kFov}},
    {"OPENCV_DISTCOEFFS",
     "fx fy cx cy k1 k2 p1 p2 [k3 [k4 k5 k6 [s1 s2 s3 s4]]]",
     {8, 9, 12, 16},
     CameraModelId::opencv_distcoeffs,
     -1,
     PixelConvention::opencv,
     false,
     false,
     {kF, kAspect, kPpx, kPpy, kFk1, kFk2, kFp1, kFp2, kFk3, kFd1, kFd2, kFd3, kFs1, kFs2, kFs3,
      kFs4}},
};

/// The names of model m's parameters, in order (the brackets of optional ones left out).
inline std::vector<std::string> parameter_names(const CameraModelInfo& m) {
  std::vector<std::string> names;
  std::string name;
  for (const char* c = m.params;; ++c) {
    if (*c == ' ' || *c == '\0') {
      if (!name.empty()) names.push_back(name);
      name.clear();
      if (*c == '\0') return names;
    } else if (*c != '[' && *c != ']') {
      name += *c;
    }
  }
}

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

/// What model m with `count` parameters calls fy/fx and the forward distortion's 14
/// coefficients (ForwardDistortion::names: "fy/fx" when it has fx and fy, then each
/// coefficient's name in m, FOV's omega as "fov_omega"; null for those it does not have), or
/// null when m is not one of
/// kCameraModels or does not take `count` parameters.
inline const char* const* forward_names(const CameraModelInfo& m, std::size_t count) {
  constexpr std::size_t n = sizeof(kCameraModels) / sizeof(kCameraModels[0]);
  constexpr std::size_t counts = std::tuple_size<decltype(m.counts)>::value;
  using Names = std::array<std::array<std::string, kNumForwardIop>, n * counts>;
  static const Names text = [] {  // per model and accepted count
    Names t;
    for (std::size_t i = 0; i < n; ++i) {
      const auto names = parameter_names(kCameraModels[i]);
      for (std::size_t c = 0; c < counts; ++c)
        for (std::size_t j = 0; j < std::size_t(std::max(kCameraModels[i].counts[c], 0)); ++j) {
          const int k = kCameraModels[i].slots[j];
          // fy is adjusted as fy/fx; FOV's omega is fov_omega, apart from the attitude's
          if (k >= kAspect)
            t[i * counts + c][std::size_t(k - kAspect)] = k == kAspect ? "fy/fx"
                                                          : k == kFov  ? iop_names[kFov]
                                                                       : names[j];
        }
    }
    return t;
  }();
  static const auto pointers = [] {
    std::array<std::array<const char*, kNumForwardIop>, n * counts> p{};
    for (std::size_t i = 0; i < n * counts; ++i)
      for (std::size_t k = 0; k < std::size_t(kNumForwardIop); ++k)
        p[i][k] = text[i][k].empty() ? nullptr : text[i][k].c_str();
    return p;
  }();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t c = 0; c < counts; ++c)
      if (&m == &kCameraModels[i] && m.counts[c] > 0 && std::size_t(m.counts[c]) == count)
        return pointers[i * counts + c].data();
  return nullptr;
}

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

  /// The entry of the interior parameter vector (IopIndex) that parameter j sets
  /// (CameraModelInfo::slots).
  int slot(std::size_t j) const { return info->slots[j]; }

  /// The model's distortion as one forward distortion (the aspect fy/fx included).
  ForwardDistortion<double> distortion() const {
    Eigen::Matrix<double, kNumIop, 1> v = InteriorOrientation<double>().to_vector();
    v(kAspect) = fy() / fx();
    for (std::size_t j = single_focal() ? 3 : 4; j < params.size(); ++j) v(slot(j)) = params[j];
    ForwardDistortion<double> d = InteriorOrientation<double>::from_vector(v).forward_distortion;
    d.enabled = true;
    d.fisheye = info->fisheye;
    d.fov = info->fov;
    d.names = forward_names(*info, params.size());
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
    if (d.fov) return o;  // OpenCV has no FOV model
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

  /// This model with the parameters of the interior orientation `io` on `grid` (the inverse of
  /// interior(): fx = f/PS, fy = fx·(fy/fx), (cx, cy) the pixel of (x0, y0), each coefficient
  /// from the forward distortion). For a self-calibration's adjusted interior orientation (a
  /// single focal length takes f, whatever fy/fx).
  CameraModel with_interior(const InteriorOrientation<double>& io, const PixelGrid& grid) const {
    CameraModel m = *this;
    const double o = grid_offset(info->convention);
    const Eigen::Vector2d c = grid.pixel(Eigen::Vector2d(io.x0, io.y0)) - Eigen::Vector2d(o, o);
    const auto v = io.to_vector();
    for (std::size_t j = 0; j < params.size(); ++j) {
      const int k = slot(j);
      m.params[j] = k == kF        ? io.f / grid.pixel_size
                    : k == kAspect ? io.f / grid.pixel_size * v(kAspect)
                    : k == kPpx    ? c(0)
                    : k == kPpy    ? c(1)
                                   : v(k);
    }
    return m;
  }

  /// The standard deviations of this model's parameters [px, 1] from the covariance of the
  /// adjusted parameters (`covariance`, in the order of the θ indices `parameter_index`, as
  /// Report::parameters and Report::parameter_index) at the adjusted interior orientation `io`
  /// on `grid`; NaN for the parameters held. fx, cx, cy are f, x0, y0 over the pixel size; fy =
  /// f·(fy/fx)/PS takes the variance of both:
  ///   σ²(fy) = (fy/fx·σ_f)² + (f·σ_a)² + 2·(fy/fx)·f·σ_fa, over PS².
  std::vector<double> std_devs(const std::vector<int>& parameter_index,
                               const Eigen::MatrixXd& covariance,
                               const InteriorOrientation<double>& io, const PixelGrid& grid) const {
    const auto at = [&](int k) {  // the position of interior entry k among the adjusted ones
      for (std::size_t a = 0; a < parameter_index.size(); ++a)
        if (parameter_index[a] == kNumEop + k) return Eigen::Index(a);
      return Eigen::Index(-1);
    };
    const auto var = [&](Eigen::Index a, Eigen::Index b) {
      return a < 0 || b < 0 ? 0.0 : covariance(a, b);
    };
    const double ps = grid.pixel_size, aspect = io.forward_distortion.aspect;
    std::vector<double> out(params.size(), std::numeric_limits<double>::quiet_NaN());
    for (std::size_t j = 0; j < params.size(); ++j) {
      const int k = slot(j);
      const Eigen::Index a = at(k);
      if (k == kAspect) {
        const Eigen::Index f = at(kF);
        if (a < 0 && f < 0) continue;
        const double v =
            aspect * aspect * var(f, f) + io.f * io.f * var(a, a) + 2 * aspect * io.f * var(f, a);
        out[j] = std::sqrt(std::max(v, 0.0)) / ps;
      } else if (a >= 0) {
        out[j] = std::sqrt(covariance(a, a)) / (k == kF || k == kPpx || k == kPpy ? ps : 1.0);
      }
    }
    return out;
  }

  /// The interior parameters (IopIndex) that `estimate NAMES` adjusts beside this model, set in
  /// `flags`, or the message saying what is wrong. The names are the model's own (f, or fx and
  /// fy together; cx cy; its coefficients), and f x0 y0 of the photogrammetric camera: f of a
  /// model with fx and fy is their common scale, fy/fx held (OpenCV's CALIB_FIX_ASPECT_RATIO),
  /// x0 y0 are cx cy, fov_omega is FOV's omega. fx or fy alone is refused: fx fy adjusts both.
  std::string estimate(const std::vector<std::string>& names,
                       std::array<bool, kNumIop>& flags) const {
    auto model = parameter_names(*info);
    model.resize(params.size());  // OpenCV's distCoeffs: those given
    const auto named = [&](const char* n) {
      return std::find(names.begin(), names.end(), n) != names.end();
    };
    if (!single_focal() && named("fx") != named("fy") && !named("f"))
      return std::string("`estimate`: ") + (named("fx") ? "fx" : "fy") + " alone: " + info->name +
             " adjusts fx and fy together (`estimate fx fy`), or their common scale with fy/fx "
             "held (`estimate f`)";
    for (const std::string& n : names) {
      int k = n == "x0"                           ? kPpx
              : n == "y0"                         ? kPpy
              : n == "f"                          ? kF
              : n == iop_names[kFov] && info->fov ? kFov
                                                  : -1;
      for (std::size_t j = 0; k < 0 && j < model.size(); ++j)
        if (model[j] == n) k = slot(j);
      if (k < 0) {
        std::string known = single_focal() ? "f" : "f (or fx fy)";
        for (std::size_t j = single_focal() ? 1 : 2; j < model.size(); ++j) known += " " + model[j];
        return "`estimate`: `" + n + "` is not a parameter of " + info->name + " (known: " + known +
               "; x0 y0 for cx cy)";
      }
      if (flags[std::size_t(k)])
        return "`estimate`: `" + n +
               "` names a parameter already named (f and fx are one, x0 and cx, y0 and cy)";
      flags[std::size_t(k)] = true;
    }
    return {};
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
  if (m->fov && !(std::abs(params[4]) < 3.141592653589793))
    return "the field of view omega of FOV must lie within (-pi, pi) [rad]";
  return {};
}

}  // namespace resection
