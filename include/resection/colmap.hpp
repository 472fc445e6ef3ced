#pragma once
/// \file colmap.hpp
/// COLMAP's sparse models (cameras, images, points3D; text `.txt` or binary `.bin`, as COLMAP
/// writes them), read and written, and each registered image as a resection problem: its 2D
/// points that see a 3D point, in the pixels of its camera model (camera_models.hpp), with the
/// 3D points as fixed control and the stored pose as the approximation.
///
/// COLMAP's conventions: a camera model's pixels put the centre of the top-left pixel at
/// (0.5, 0.5); an image's pose is its cam_from_world, qvec (w, x, y, z) and tvec with
/// X_cam = R(qvec)·X + tvec in the camera frame of computer vision (conventions.hpp:
/// ColmapPose); a 2D point without a 3D point has point3D_id = 2⁶⁴ − 1 (−1 in the text files).
/// The model's frame is COLMAP's, arbitrary (not the height up): the problems allow an upward
/// view.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "camera_models.hpp"
#include "config.hpp"
#include "conventions.hpp"
#include "observation_file.hpp"

namespace resection {

/// The point3D_id of a 2D point that sees no 3D point.
inline constexpr std::uint64_t kColmapNoPoint = std::numeric_limits<std::uint64_t>::max();

/// A camera of a COLMAP model: its model and parameters (pixels, COLMAP's convention) and the
/// image size [px].
struct ColmapCamera {
  CameraModel model;
  std::uint64_t width = 0, height = 0;
  std::uint32_t id = 0;
};

/// A 2D point of an image: (x, y) [px] and the 3D point it sees (kColmapNoPoint: none).
struct ColmapPoint2D {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  std::uint64_t point3D_id = kColmapNoPoint;
};

/// A registered image: its pose (cam_from_world: qvec w x y z, tvec), camera, name, 2D points.
struct ColmapImage {
  Eigen::Vector4d qvec = Eigen::Vector4d(1, 0, 0, 0);  ///< w x y z
  Eigen::Vector3d tvec = Eigen::Vector3d::Zero();
  std::string name;
  std::vector<ColmapPoint2D> points2D;
  std::uint32_t id = 0;
  std::uint32_t camera_id = 0;
};

/// One observation of a 3D point: the image and the index of its 2D point there.
struct ColmapTrackElement {
  std::uint32_t image_id = 0;
  std::uint32_t point2D_idx = 0;
};

/// A 3D point: position [model units], colour, mean reprojection error [px], track.
struct ColmapPoint3D {
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  std::vector<ColmapTrackElement> track;
  std::uint64_t id = 0;
  double error = 0;
  std::array<std::uint8_t, 3> rgb = {0, 0, 0};
};

/// A COLMAP sparse model, in the order of its files.
struct ColmapModel {
  std::vector<ColmapCamera> cameras;
  std::vector<ColmapImage> images;
  std::vector<ColmapPoint3D> points;
  bool binary = false;  ///< read from (and written back as) .bin files; else .txt
};

/// A read model, or the first error: the file, the line (text) or 0, and what is wrong (for a
/// binary file, the byte at which it is).
struct ColmapRead {
  ColmapModel model;
  ReadError error;
  bool ok() const { return error.kind == ReadError::Kind::none; }
};

/// Reads the model in directory `dir`: cameras.bin, images.bin and points3D.bin when
/// cameras.bin is there, else cameras.txt, images.txt and points3D.txt. Never throws; a
/// truncated or malformed file, an unknown camera model, an image of an unknown camera or a 2D
/// point of an unknown 3D point is an error naming the file and the line or byte.
RESECTION_INLINE ColmapRead read_colmap(const std::string& dir);

/// Writes `model` into directory `dir` (which must exist) in its format (ColmapModel::binary),
/// as COLMAP writes it. The message of an error, or an empty string.
RESECTION_INLINE std::string write_colmap(const ColmapModel& model, const std::string& dir);

/// How a COLMAP image becomes a resection problem.
struct ColmapProblemOptions {
  /// The a-priori standard deviation of every 2D point [px] (COLMAP stores none).
  double sigma_px = 1.0;
  /// The nominal pixel size [mm] of the photo frame (PixelGrid): it only scales the mm of the
  /// reports; the pose does not depend on it.
  double pixel_size = 0.001;
};

/// Every image of `model` as an image of a file of photo blocks (ImageBlock: its name, line 0,
/// and its ObservationFile, or the error that keeps it from being solved): the camera model on
/// a grid of the camera's size, each 2D point that sees a 3D point as a control point with id
/// the 3D point's (a second sighting of one 3D point in the same image gets `#2`, a third `#3`,
/// …: each is an observation), the stored pose as the approximation, ObservationFile::
/// allow_upward_view and colmap_image_id set (an identity pose is none: the closed-form start
/// takes its place). An image with fewer than 3 such points is a problem of them, which solve()
/// reports as too_few_points; an image whose camera or 3D points the model does not have, or a
/// 2D point where its camera model cannot be inverted, is an error of its own (the others are
/// not affected).
RESECTION_INLINE ImagesResult colmap_images(const ColmapModel& model,
                                            const ColmapProblemOptions& options = {});

}  // namespace resection

#ifndef RESECTION_PRECOMPILED
#include "impl/colmap_inl.hpp"
#endif
