#pragma once
/// \file observation_file.hpp
/// What the observation-file reader (io.hpp) returns: the contents of a file (the problem, the
/// approximation, the pixel grid, the uses of the rows), the images of a file of several, and
/// the error that stopped the reading, naming the file and the line.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "camera_models.hpp"
#include "observations.hpp"
#include "orientation.hpp"

namespace resection {

/// What a point row is for (the `use` column).
enum class PointUse { control, check, off };

/// What went wrong while reading an observation file.
struct ReadError {
  enum class Kind {
    none,   ///< no error
    io,     ///< the file could not be opened or read
    parse,  ///< the contents are not a valid observation file
  };
  Kind kind = Kind::none;
  std::string file;     ///< the name the file was given as
  int line = 0;         ///< 1-based line number (0 for I/O errors)
  std::string message;  ///< what is wrong, naming the point id where there is one

  /// "FILE:LINE: message" (or "FILE: message" without a line).
  std::string what() const {
    return file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + message;
  }
};

/// `crs` and `heights`: the coordinate reference system of the ground coordinates.
struct GroundCrs {
  /// What `crs` gave (geodesy.hpp: CrsSpec::definition); empty: a Cartesian frame.
  std::string definition;
  std::string heights;   ///< what `heights` gave (CrsSpec::heights)
  int line = 0;          ///< the `crs` line (0: none)
  int heights_line = 0;  ///< the `heights` line (0: none)
  int dms_line = 0;      ///< the first row with a latitude or longitude in d:m:s (0: none)
  /// The hemisphere letters of the first two ground coordinates (X, Y; `approx` and `prior`
  /// the same): 'N' for N or S (a latitude), 'E' for E or W (a longitude), 0 none; and the
  /// first line with one.
  char hemisphere[2] = {0, 0};
  int hemisphere_line[2] = {0, 0};
  std::array<std::string, 2> hemisphere_what;  ///< "point ID" or "`approx`" of hemisphere_line
  std::string dms_what;                        ///< the same of dms_line
  int approx_line = 0;                         ///< the `approx` line (0: none)
  int prior_line = 0;                          ///< the `prior` line (0: none)
};

/// The contents of an observation file.
struct ObservationFile {
  /// Camera, weights, control points (problem.points) and check points (problem.check_points),
  /// each with its line number; photo coordinates and σ in mm (converted from px with `image`).
  Problem<double> problem;
  /// From `approx` (angles converted to radians); empty when the file has none.
  std::optional<ExteriorOrientation<double>> approximation;
  /// From `image`: the rows were pixels (column, row); empty when they were mm.
  std::optional<PixelGrid> pixels;
  /// From `camera`: the camera model of computer vision that problem.interior holds (with the
  /// grid of `image`); the rows were pixels of its convention.
  std::optional<CameraModel> camera;
  /// The image's id in the COLMAP model it came from (colmap.hpp: colmap_images()); empty for
  /// an observation file.
  std::optional<std::uint32_t> colmap_image_id;
  /// The rows with `use off`: read, checked, not used.
  std::vector<ControlPoint<double>> off_points;
  /// The `use` of every point row, in file order.
  std::vector<PointUse> uses;
  /// `allow upward_view`: set Options::allow_upward_view for this image.
  bool allow_upward_view = false;
  /// `crs`: the ground coordinates (of the control, check and off points, `approx` and
  /// `prior`) are in this CRS; problem.crs says so to the solver, which refuses them until
  /// geodesy.hpp's to_local_frame() has converted them into the local frame.
  GroundCrs crs;
  /// `refraction standard`: the line (0: none); the CLI corrects the photo coordinates for
  /// atmospheric refraction (refraction.hpp) before the adjustment.
  int refraction_line = 0;
  /// A plan: `columns` without `x y`, the point rows give only where the points are; their
  /// photo coordinates are the exact projection at the planned pose `approx` (required), for
  /// `resect simulate` to predict the precision of the image before it is taken.
  bool planned = false;
};

/// A parse result: `error.kind == none` and the data, or the first error found.
struct ReadResult {
  ObservationFile data;
  ReadError error;
  bool ok() const { return error.kind == ReadError::Kind::none; }
};

/// The column names `columns` accepts.
inline constexpr const char* kColumnNames[] = {"id", "x",   "y",  "X",  "Y",  "Z",  "sx",
                                               "sy", "rxy", "sX", "sY", "sZ", "use"};

/// One image of a file of several images: its name, where its block starts and what was read
/// (or the error of its block).
struct ImageBlock {
  std::string name;  ///< from its `photo NAME` line; the file's name when the file has none
  int line = 0;      ///< the line of its `photo` line (0: a file without `photo` lines)
  ReadResult read;   ///< the image's data, or the first error of its block
};

/// The images of one observation file: `error` is set (and `images` empty) when the file as a
/// whole cannot be used (it cannot be read, an error in the shared lines or in a `photo` line);
/// otherwise each image has its own result, so that one bad block does not stop the others.
struct ImagesResult {
  std::vector<ImageBlock> images;
  ReadError error;
  bool ok() const { return error.kind == ReadError::Kind::none; }
};

}  // namespace resection
