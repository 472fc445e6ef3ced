#pragma once
/// \file io.hpp
/// The observation-file reader, usable by any tool (not only the CLI).
///
/// Format (one item per line; comments run from '#' to the end of the line):
///   f 153.010                     principal distance [mm] (required, > 0)
///   pp 0 0                        principal point x0 y0 [mm] (default 0 0)
///   sigma 0.40                    std dev of the photo coordinates [mm]: σ, or σx σy
///                                 (absent: unit weights, relative precision)
///   approx X0 Y0 Z0 ω φ κ         approximation: [m] and [degrees] (optional: without it the
///                                 closed-form start of closed_form.hpp is used)
///   radial K1 [K2 [K3]]           lens distortion (InteriorOrientation): mm⁻², mm⁻⁴, mm⁻⁶
///   decentering P1 P2             [mm⁻¹]
///   affinity B1 B2                [unitless]                        (absent: zero)
///   image W H PS                  the rows give (column, row) in pixels of an image of W × H px
///                                 of PS mm (PixelGrid); `sigma` and sx sy are then in px
///   sigma_ground σ | σX σY σZ     std devs of the ground coordinates [m] (0, the default: fixed)
///   prior X0 Y0 Z0 ω φ κ          priors (GNSS/IMU) [m, degrees], `-` for none, with
///   prior_sigma sX0 … sκ          their std devs [m, degrees]
///   fix NAME…                     hold X0 Y0 Z0 omega phi kappa (any subset) at `approx`
///   estimate NAME…                self-calibrate f x0 y0 K1 K2 K3 P1 P2 B1 B2 (any subset)
///   allow CHECK…                  switch off plausibility checks: upward_view, wide_angle,
///                                 narrow_angle, any_pixel_size, outside_image
///                                 (io/plausibility.hpp)
///   columns NAME…                 the fields of the point rows (before the first row): id x y
///                                 X Y Z (required), sx sy [mm or px], rxy, sX sY sZ [m], use
///                                 (control, check or off); `-` in an optional field: not given
///   ID x y X Y Z                  a point row: any id that is not a keyword, x y [mm], X Y Z [m]
///   photo NAME                    starts the block of one image of a file of several images
/// Numbers take '.' or ',' as the decimal separator (the source document's table writes
/// 153,010); fields are separated by spaces or tabs; CRLF line ends, a UTF-8 byte-order mark
/// and trailing comments are accepted; a line holds at most kMaxLineLength bytes (a longer one
/// ends the reading: the whole file's error, as for binary data). The reader
/// never throws (not even when memory runs out): it returns a ReadResult whose
/// error, if any, names the file, the line and the point. docs/file-format.md describes the
/// format for users.
///
/// The reader's stages live in io/: the line sources (texts, streams in chunks), the lexer
/// (bytes, comments, tokens, numbers), the keyword table, the point rows and the `photo` blocks.

#include <iosfwd>
#include <string>
#include <string_view>

#include "config.hpp"
#include "observation_file.hpp"

namespace resection {

/// Parses the text of an observation file of one image; `source` names it in messages.
RESECTION_INLINE ReadResult parse_observations(std::string_view text, const std::string& source);

/// Reads a stream line by line and parses it; `source` names it in messages. The stream is
/// never held whole: memory is bounded by the longest line (kMaxLineLength) and what the image
/// keeps, and binary or endless input stops at its first bad line.
RESECTION_INLINE ReadResult read_observations(std::istream& in, const std::string& source);

/// Opens and parses the file at `path`.
RESECTION_INLINE ReadResult read_observation_file(const std::string& path);

/// Parses a file that may hold several images. A line `photo NAME` starts the block of an image
/// (its `approx`, priors, `fix` and point rows; point ids are unique within an image); the lines
/// before the first `photo` line are shared by all images (f, pp, distortion, image, sigma,
/// sigma_ground, columns, estimate), and a block may give any of them again for its image. A
/// file without `photo` lines is one image, named `source`. Errors are found in file order,
/// and reading stops at the first that concerns the whole file (ImagesResult::error): one in a
/// `photo` line or in a line before the first `photo` line (the shared lines; in a file without
/// blocks, any line). An error in a block, or at the end of the only image, is that image's.
RESECTION_INLINE ImagesResult parse_images(std::string_view text, const std::string& source);

/// Reads a stream line by line as a file of one or several images (parse_images(); memory as
/// read_observations()).
RESECTION_INLINE ImagesResult read_images(std::istream& in, const std::string& source);

/// Opens and parses the file at `path` as a file of one or several images (parse_images()).
RESECTION_INLINE ImagesResult read_image_file(const std::string& path);

}  // namespace resection

#ifndef RESECTION_PRECOMPILED
#include "impl/io_inl.hpp"
#endif
