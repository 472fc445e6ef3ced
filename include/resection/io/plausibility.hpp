#pragma once
/// \file io/plausibility.hpp
/// The reader's plausibility checks of a whole image: numbers that are valid one by one but
/// together say that something is in the wrong unit (a pixel size in µm, a principal point or
/// photo coordinates in pixels, f in metres or in µm). Each is an error naming the line and the
/// likely cause; a file that means it says `allow NAME` (kAllowNames).

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "../detail/format.hpp"
#include "keywords.hpp"
#include "read_state.hpp"

namespace resection::detail {

/// Plausible pixel sizes [mm]: 0.5 µm (small phone sensors are 0.56 µm) to 100 µm (thermal
/// cameras are 12–25 µm, scanned film 5–25 µm).
inline constexpr double kMinPixelSize = 0.0005;
inline constexpr double kMaxPixelSize = 0.1;
/// The widest plausible half field of view [degrees]: the widest rectilinear lenses made see
/// 67° from the axis at the corner (9 mm on a 36 × 24 mm sensor, 135° across the diagonal), and
/// a 180° fisheye's observed coordinates (r = f·θ) stay within atan(π/2) = 58°; beyond 75° f
/// or the photo coordinates are in the wrong unit (f in cm is a tenth of it: 15.3 for 153 mm).
inline constexpr double kMaxHalfFieldOfView = 75;
/// The narrowest plausible half field of view [degrees]: below it f is in µm or pixels, or the
/// photo coordinates in metres (a 1200 mm lens on a 36 mm sensor sees 0.9°, a satellite
/// camera about 1°; narrower is written `allow narrow_angle`).
inline constexpr double kMinHalfFieldOfView = 0.5;
/// How far outside the image (a share of its width or height) a measured point may lie.
inline constexpr double kImageMargin = 0.05;

/// With `image`: a pixel size outside [kMinPixelSize, kMaxPixelSize] mm.
inline std::string check_pixel_size(const ReadState& s, int* line) {
  const PixelGrid& g = *s.out.pixels;
  if (g.pixel_size >= kMinPixelSize && g.pixel_size <= kMaxPixelSize) return {};
  *line = keyword_line(s, "image");
  return "the pixel size " + format_number(g.pixel_size) + " mm is outside " +
         format_number(kMinPixelSize) + "–" + format_number(kMaxPixelSize) +
         " mm (0.5–100 µm): is it in µm (" + format_number(g.pixel_size) +
         " µm = " + format_number(g.pixel_size / 1000) +
         " mm)? `image W H PIXEL_SIZE` takes it in mm (`allow any_pixel_size` if it is right)";
}

/// With `image`: the principal point [mm from the image centre] outside the image.
inline std::string check_principal_point(const ReadState& s, int* line) {
  const PixelGrid& g = *s.out.pixels;
  const auto& io = s.out.problem.interior;
  const double half_w = g.width * g.pixel_size / 2, half_h = g.height * g.pixel_size / 2;
  if (std::abs(io.x0) <= half_w && std::abs(io.y0) <= half_h) return {};
  if (s.out.camera) {  // the camera model gave it, in pixels
    *line = keyword_line(s, "camera");
    return "the camera model's principal point (cx, cy) = (" + format_number(s.out.camera->cx()) +
           ", " + format_number(s.out.camera->cy()) + ") px lies outside the image of " +
           format_number(g.width) + " × " + format_number(g.height) +
           " px given by `image` (`allow outside_image` if it is right)";
  }
  *line = keyword_line(s, "pp");
  return "the principal point (" + format_number(io.x0) + ", " + format_number(io.y0) +
         ") mm lies outside the image (±" + format_number(half_w) + " mm × ±" +
         format_number(half_h) +
         " mm from its centre): is it in pixels? `pp` takes mm from the image centre; (column " +
         format_number(io.x0) + ", row " + format_number(io.y0) + ") would be (" +
         format_number((io.x0 - g.width / 2) * g.pixel_size) + ", " +
         format_number((g.height / 2 - io.y0) * g.pixel_size) +
         ") mm (`allow outside_image` if it is right)";
}

/// With `image`, before the rows are converted: a point whose (column, row) lies more than
/// kImageMargin of the image's size outside it.
inline std::string check_points_in_image(const ReadState& s, int* line) {
  const PixelGrid& g = *s.out.pixels;
  const double mw = kImageMargin * g.width, mh = kImageMargin * g.height;
  for (const auto* list : {&s.out.problem.points, &s.out.problem.check_points})
    for (const auto& p : *list) {
      const double c = p.image(0), r = p.image(1);
      if (c >= -mw && c <= g.width + mw && r >= -mh && r <= g.height + mh) continue;
      *line = p.line;
      return "point " + p.id + " lies at (column " + format_number(c) + ", row " +
             format_number(r) + "), outside the image of " + format_number(g.width) + " × " +
             format_number(g.height) +
             " px given by `image`: are its photo coordinates in mm, or the image's size "
             "wrong? (`allow outside_image` if it is right)";
    }
  return {};
}

/// The point farthest from the principal point and that distance r [mm] (null when none).
inline const ControlPoint<double>* farthest_point(const Problem<double>& pb, double* r_max) {
  const ControlPoint<double>* far = nullptr;
  *r_max = 0;
  for (const auto* list : {&pb.points, &pb.check_points})
    for (const auto& p : *list) {
      const double r = std::hypot(p.image(0) - pb.interior.x0, p.image(1) - pb.interior.y0);
      if (r > *r_max) *r_max = r, far = &p;
    }
  return far;
}

/// After the rows are in mm: a half field of view atan(r/f) beyond kMaxHalfFieldOfView, r the
/// largest distance of a point from the principal point.
inline std::string check_wide_angle(const ReadState& s, int* line) {
  const auto& pb = s.out.problem;
  double r_max = 0;
  const ControlPoint<double>* far = farthest_point(pb, &r_max);
  const double half_angle = rad_to_deg(std::atan2(r_max, pb.interior.f));
  if (far == nullptr || half_angle <= kMaxHalfFieldOfView) return {};
  *line = far->line;
  if (s.out.camera && !s.out.planned)
    return "point " + far->id + " is " + format_number(r_max / s.out.pixels->pixel_size) +
           " px from the principal point with the camera model's fx = " +
           format_number(s.out.camera->fx()) + " px: a half field of view of " +
           format_number(half_angle, "%.1f") + "° (over " + format_number(kMaxHalfFieldOfView) +
           "°): the camera's parameters or the rows are wrong (`allow wide_angle` if it is "
           "right)";
  if (s.out.planned)
    return "at the planned pose point " + far->id + " is seen " +
           format_number(half_angle, "%.1f") + "° off the optical axis (over " +
           format_number(kMaxHalfFieldOfView) +
           "°, wider than a lens sees): check `approx` and f (`allow wide_angle` if it is right)";
  return "point " + far->id + " is " + format_number(r_max) +
         " mm from the principal point with f = " + format_number(pb.interior.f) +
         " mm: a half field of view of " + format_number(half_angle, "%.1f") + "° (over " +
         format_number(kMaxHalfFieldOfView) +
         "°). f or the photo coordinates are in the wrong unit: pixel coordinates without an "
         "`image W H PIXEL_SIZE` line? f in metres, or in cm? (`allow wide_angle` if it is "
         "right)";
}

/// After the rows are in mm: a half field of view below kMinHalfFieldOfView, that of the image
/// (its half diagonal) with `image`, else that of three quarters of the control points (the
/// distance r from the principal point that 75 % of them do not exceed: one far point, a typo,
/// does not hide f in µm). None when the points are all at the principal point: the solver
/// names that.
inline std::string check_narrow_angle(const ReadState& s, int* line) {
  const auto& pb = s.out.problem;
  std::vector<double> radii;
  for (const auto& p : pb.points)
    radii.push_back(std::hypot(p.image(0) - pb.interior.x0, p.image(1) - pb.interior.y0));
  if (radii.empty()) return {};
  const std::size_t q = radii.size() * 3 / 4;
  std::nth_element(radii.begin(), radii.begin() + std::ptrdiff_t(q), radii.end());
  double r = radii[q];
  const auto& grid = s.out.pixels;
  if (grid) r = std::hypot(grid->width, grid->height) * grid->pixel_size / 2;
  const double half_angle = rad_to_deg(std::atan2(r, pb.interior.f));
  if (!(r > 0) || half_angle >= kMinHalfFieldOfView) return {};
  if (s.out.planned && !grid) {
    *line = keyword_line(s, "approx");
    return "at the planned pose the points lie within " + format_number(half_angle, "%.3g") +
           "° of the optical axis (under " + format_number(kMinHalfFieldOfView) +
           "°): check `approx` (is the camera that far away?) and f (`allow narrow_angle` if it "
           "is right)";
  }
  if (s.out.camera) {  // the camera model gave f, in pixels
    *line = keyword_line(s, "camera");
    return "the camera model's fx = " + format_number(s.out.camera->fx()) +
           " px on an image whose half diagonal is " + format_number(r / grid->pixel_size) +
           " px gives a half field of view of " + format_number(half_angle, "%.3g") + "° (under " +
           format_number(kMinHalfFieldOfView) +
           "°): is fx in the wrong unit? (`allow narrow_angle` if it is right)";
  }
  *line = keyword_line(s, "f");
  return std::string("f = ") + format_number(pb.interior.f) + " mm and " +
         (grid ? "an image whose half diagonal is " + format_number(r) + " mm"
               : "photo coordinates three quarters of which lie within " + format_number(r) +
                     " mm of the principal point") +
         " give a half field of view of " + format_number(half_angle, "%.3g") + "° (under " +
         format_number(kMinHalfFieldOfView) +
         "°). f or the photo coordinates are in the wrong unit: f in µm or in pixels (`f` "
         "takes mm)? photo coordinates in metres? (`allow narrow_angle` if it is right: a long "
         "telephoto or a satellite camera)";
}

/// The first implausible combination of the image's numbers (before the pixel rows are
/// converted when `pixel_rows`, else after), or empty; *line: the line it concerns.
inline std::string implausible(const ReadState& s, bool pixel_rows, int* line) {
  std::string why;
  if (pixel_rows) {
    if (!allows(s, Allow::any_pixel_size)) why = check_pixel_size(s, line);
    if (why.empty() && !allows(s, Allow::outside_image)) why = check_principal_point(s, line);
    // a plan's points have no rows yet: they are projected (and placed on the image) later
    if (why.empty() && !allows(s, Allow::outside_image) && !s.out.planned)
      why = check_points_in_image(s, line);
  } else {
    if (!allows(s, Allow::wide_angle)) why = check_wide_angle(s, line);
    if (why.empty() && !allows(s, Allow::narrow_angle)) why = check_narrow_angle(s, line);
  }
  return why;
}

}  // namespace resection::detail
