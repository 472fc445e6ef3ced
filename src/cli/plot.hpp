#pragma once
// resect --plot FILE.svg: the residual plot of every image, written with the standard library.
//
// One page per image, stacked top to bottom in one SVG document: the image frame (from the
// file's `image` line, else the extent of the points), every point with its id, its residual
// vector v = F(Xa) − Lb scaled up (a scale bar says by how much), control points coloured by
// their test statistic |w| (or |τ|), removed points crossed out with their misclosure, check
// points as triangles with d = projected − measured, points switched off as hollow circles.
// Image coordinates: x to the right, y up (the SVG's y axis points down: it is flipped here).
// Numbers are written with a decimal point whatever --decimal-comma says (SVG needs it).

#include <algorithm>
#include <cmath>
#include <ostream>
#include <resection/io.hpp>
#include <resection/resection.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "lang_pt.hpp"
#include "outcome.hpp"
#include "svg.hpp"

namespace resect {

/// One page of the plot: an image, what was read and what came out (data null: unreadable).
struct PlotPage {
  std::string label;                                 ///< "FILE" or "FILE, photo NAME"
  const resection::ObservationFile* data = nullptr;  ///< null when the image could not be read
  const Outcome* out = nullptr;                      ///< its outcome (data non-null)
  std::string error;                                 ///< why it could not be read
};

namespace detail {

constexpr double kPageWidth = 900;  ///< [SVG px]
constexpr double kPlotWidth = 800;  ///< the largest extent of the frame on the page [px]
constexpr double kMargin = 50;      ///< left and right of the frame [px]
constexpr double kHeader = 64;      ///< title lines above the frame [px]
constexpr double kFooter = 96;      ///< scale bar and legend below the frame [px]

/// Colours of the test-statistic classes and of the other uses.
inline const char* const kGood = "#1a9850";      ///< |w| below 2 (or below the critical value)
inline const char* const kWarn = "#f28e2b";      ///< up to the critical value
inline const char* const kBad = "#d7191c";       ///< beyond the critical value
inline const char* const kRemoved = "#7f7f7f";   ///< removed by screening, switched off
inline const char* const kCheck = "#2c7bb6";     ///< check points
inline const char* const kUntested = "#444444";  ///< no test statistic (redundancy number 0)

/// The height of a page [px] for a frame of w × h mm.
inline double page_height(double w, double h) {
  const double s = kPlotWidth / std::max(w, h);
  return kHeader + h * s + kFooter;
}

/// The frame of a page [mm]: the sensor of the `image` line, else the points' extent (10 %
/// margin); and its mapping to the page [px], x to the right and y up.
struct Frame {
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
  bool from_image = false;
  double w = 0, h = 0;       ///< extent [mm]
  double s = 0;              ///< px per mm
  double left = 0, top = 0;  ///< the frame's corner on the page [px]

  explicit Frame(const resection::ObservationFile& data) {
    if (data.pixels) {
      const Eigen::Vector2d a = data.pixels->photo({0, data.pixels->height});
      const Eigen::Vector2d b = data.pixels->photo({data.pixels->width, 0});
      x_min = a(0), y_min = a(1), x_max = b(0), y_max = b(1);
      from_image = true;
    } else {
      extent(data);
    }
    w = std::max(x_max - x_min, 1e-12), h = std::max(y_max - y_min, 1e-12);
    s = kPlotWidth / std::max(w, h);
    left = kMargin + (kPlotWidth - w * s) / 2, top = kHeader;
  }
  /// Whether the page can be drawn: photo coordinates near the largest double (a file with
  /// `allow wide_angle`) overflow the extent, and NaN would reach the SVG.
  bool drawable() const {
    return std::isfinite(x_min) && std::isfinite(x_max) && std::isfinite(y_min) &&
           std::isfinite(y_max) && std::isfinite(w) && std::isfinite(h) && s > 0 &&
           std::isfinite(w * s) && std::isfinite(h * s);
  }
  double px(double x) const { return left + (x - x_min) * s; }
  double py(double y) const { return top + (y_max - y) * s; }

 private:
  void extent(const resection::ObservationFile& data) {
    const auto& pb = data.problem;
    bool first = true;
    for (const auto* list : {&pb.points, &pb.check_points, &data.off_points})
      for (const auto& pt : *list) {
        if (!pt.image.allFinite()) continue;
        if (first) {
          x_min = x_max = pt.image(0), y_min = y_max = pt.image(1);
          first = false;
        }
        x_min = std::min(x_min, pt.image(0)), x_max = std::max(x_max, pt.image(0));
        y_min = std::min(y_min, pt.image(1)), y_max = std::max(y_max, pt.image(1));
      }
    const double pad = 0.1 * std::max({x_max - x_min, y_max - y_min, 1e-9});
    x_min -= pad, x_max += pad, y_min -= pad, y_max += pad;
  }
};

/// The vectors of a page [mm]: v = F(Xa) − Lb of every control point (of a removed one its
/// misclosure against the final orientation), d of every check point; NaN when there is none.
/// The largest of the adjusted and check points is drawn at 8 % of the frame's larger side; the
/// misclosure of a removed point (a blunder, often ten times as large) is cut at twice that.
struct Vectors {
  /// Whether vector a can be drawn: a length beyond the largest double (a check point near
  /// ±1e154 and beyond, with `allow wide_angle`) would put NaN into the SVG; such a vector
  /// becomes NaN, as one that is not there.
  static bool drawable(Eigen::Vector2d& a) {
    if (a.allFinite() && std::isfinite(a.norm())) return true;
    a = Eigen::Vector2d::Constant(std::nan(""));
    return false;
  }

  std::vector<Eigen::Vector2d> v, d;
  double bar = 0;  ///< the scale bar [mm of residual]; 0: nothing to draw
  double k = 0;    ///< drawn mm per residual mm

  Vectors(const resection::ObservationFile& data, const Outcome& out, const FinalIndex& idx,
          const Frame& f) {
    const auto& pb = data.problem;
    const auto& r = out.screening.report;
    const bool ok = r.usable();
    const resection::Collinearity<double> cam(r.estimate, r.interior);
    v.assign(pb.points.size(), Eigen::Vector2d::Constant(std::nan("")));
    double v_max = 0;
    for (std::size_t i = 0; i < pb.points.size() && ok; ++i) {
      const std::size_t j = std::size_t(idx[i]);
      v[i] = idx[i] >= 0 && j < r.residuals.size()
                 ? r.residuals[j]
                 : Eigen::Vector2d(cam(pb.points[i].ground) - pb.points[i].image);
      drawable(v[i]);
      if (v[i].allFinite() && idx[i] >= 0) v_max = std::max(v_max, v[i].norm());
    }
    d.assign(pb.check_points.size(), Eigen::Vector2d::Constant(std::nan("")));
    for (const auto& c : r.check_points)
      if (c.index < d.size() && ok) d[c.index] = c.difference;
    for (auto& di : d)
      if (drawable(di)) v_max = std::max(v_max, di.norm());
    // Residuals of zero (no redundancy: they are rounding noise) are not drawn at all.
    if (v_max < 1e-9) v_max = 0;
    bar = v_max > 0 ? nice_below(v_max) : 0;
    k = v_max > 0 ? 0.08 * std::max(f.w, f.h) / v_max : 0;
  }
};

/// One page of a readable image, drawn part by part.
class Page {
 public:
  Page(std::ostream& os, const resection::ObservationFile& data, const Outcome& out)
      : os_(os),
        data_(data),
        out_(out),
        q_(out.screening.quality),
        idx_(final_index(out, data.problem.points.size())),
        f_(data),
        vec_(data, out, idx_, f_),
        critical_(q_.computed ? q_.critical : 0),
        warn_(std::min(2.0, critical_)) {}

  /// The heading and the status line.
  void title(const std::string& heading) const {
    const auto& r = out_.screening.report;
    const double s0 = r.precision.redundancy > 0 ? std::sqrt(r.precision.sigma0_squared) : 0;
    os_ << "<text x=\"" << kMargin << "\" y=\"22\" class=\"title\">" << xml_escape(heading)
        << "</text>\n";
    std::string sub = r.usable()
                          ? fmt(tr("%s; σ̂0 = %s; %zu control points; residuals v = F(Xa) − Lb"),
                                tr(resection::to_string(r.status)),
                                (r.precision.redundancy > 0 ? fmt("%.4f", s0)
                                                            : std::string(tr("undefined (r = 0)")))
                                    .c_str(),
                                data_.problem.points.size())
                          : fmt(tr("not usable: %s"), tr(resection::to_string(r.status)));
    os_ << "<text x=\"" << kMargin << "\" y=\"44\">" << xml_escape(sub) << "</text>\n";
  }

  /// The frame and its axes through the principal point.
  void frame() const {
    const Frame& f = f_;
    os_ << "<rect class=\"frame" << (f.from_image ? "" : " extent") << "\" x=\"" << svg_num(f.left)
        << "\" y=\"" << svg_num(f.top) << "\" width=\"" << svg_num(f.w * f.s) << "\" height=\""
        << svg_num(f.h * f.s) << "\"/>\n";
    if (f.x_min < 0 && f.x_max > 0)
      os_ << "<line class=\"axis\" x1=\"" << svg_num(f.px(0)) << "\" y1=\"" << svg_num(f.top)
          << "\" x2=\"" << svg_num(f.px(0)) << "\" y2=\"" << svg_num(f.top + f.h * f.s) << "\"/>\n";
    if (f.y_min < 0 && f.y_max > 0)
      os_ << "<line class=\"axis\" x1=\"" << svg_num(f.left) << "\" y1=\"" << svg_num(f.py(0))
          << "\" x2=\"" << svg_num(f.left + f.w * f.s) << "\" y2=\"" << svg_num(f.py(0))
          << "\"/>\n";
    os_ << "<text x=\"" << svg_num(f.left + f.w * f.s - 4) << "\" y=\""
        << svg_num(f.top + f.h * f.s - 6) << "\" class=\"note\" text-anchor=\"end\">"
        << xml_escape(f.from_image
                          ? fmt(tr("image frame %g × %g mm"), f.w, f.h)
                          : fmt(tr("extent of the points %g × %g mm (no image line)"), f.w, f.h))
        << "</text>\n";
  }

  /// The control points: one <g class="point"> each with its id and vector, coloured by |w|
  /// (or |τ|); removed points crossed out.
  void control_points() {
    const auto& pb = data_.problem;
    const PointRecords records(data_, out_);
    for (std::size_t i = 0; i < pb.points.size(); ++i) {
      const auto& pt = pb.points[i];
      if (!pt.image.allFinite()) continue;
      const bool kept = idx_[i] >= 0;
      double t = 0;
      const char* colour = kept && q_.computed ? test_colour(records[std::size_t(idx_[i])], &t)
                           : kept              ? kGood
                                               : kRemoved;
      const Eigen::Vector2d& v = vec_.v[i];
      os_ << "<g class=\"point\" data-use=\"" << (kept ? "control" : "removed") << "\" data-id=\""
          << xml_escape(pt.id) << "\"><title>"
          << xml_escape(pt.id +
                        (v.allFinite() ? detail::format_all(": v = (%.4f, %.4f) mm", v(0), v(1))
                                       : std::string()) +
                        (kept && q_.computed && std::isfinite(t)
                             ? detail::format_all(", |%s| = %.3f", q_.tau_test ? "τ" : "w", t)
                             : std::string()))
          << "</title>";
      vector_line(pt.image(0), pt.image(1), v, colour, !kept);
      const double cx = f_.px(pt.image(0)), cy = f_.py(pt.image(1));
      os_ << "<circle cx=\"" << svg_num(cx) << "\" cy=\"" << svg_num(cy) << "\" r=\"4\" fill=\""
          << colour << "\"/>";
      if (!kept)
        os_ << "<path class=\"cross\" d=\"M" << svg_num(cx - 7) << "," << svg_num(cy - 7)
            << "l14,14m0,-14l-14,14\"/>";
      os_ << "<text x=\"" << svg_num(cx + 7) << "\" y=\"" << svg_num(cy - 7) << "\">"
          << xml_escape(pt.id) << "</text></g>\n";
    }
  }

  /// Check points as triangles with d = projected − measured; points switched off as hollow
  /// circles.
  void other_points() const {
    const auto& pb = data_.problem;
    for (std::size_t i = 0; i < pb.check_points.size(); ++i) {
      const auto& pt = pb.check_points[i];
      if (!pt.image.allFinite()) continue;
      const Eigen::Vector2d& d = vec_.d[i];
      const double cx = f_.px(pt.image(0)), cy = f_.py(pt.image(1));
      os_ << "<g class=\"point\" data-use=\"check\" data-id=\"" << xml_escape(pt.id) << "\"><title>"
          << xml_escape(pt.id + (d.allFinite()
                                     ? detail::format_all(": d = (%.4f, %.4f) mm", d(0), d(1))
                                     : std::string()))
          << "</title>";
      vector_line(pt.image(0), pt.image(1), d, kCheck, false);
      os_ << "<path fill=\"" << kCheck << "\" d=\"M" << svg_num(cx) << "," << svg_num(cy - 6)
          << "l5.2,9h-10.4z\"/><text x=\"" << svg_num(cx + 7) << "\" y=\"" << svg_num(cy - 7)
          << "\">" << xml_escape(pt.id) << "</text></g>\n";
    }
    for (const auto& pt : data_.off_points) {
      if (!pt.image.allFinite()) continue;
      const double cx = f_.px(pt.image(0)), cy = f_.py(pt.image(1));
      os_ << "<g class=\"point\" data-use=\"off\" data-id=\"" << xml_escape(pt.id) << "\"><title>"
          << xml_escape(pt.id) << "</title><circle cx=\"" << svg_num(cx) << "\" cy=\""
          << svg_num(cy) << "\" r=\"4\" fill=\"none\" stroke=\"" << kRemoved << "\"/><text x=\""
          << svg_num(cx + 7) << "\" y=\"" << svg_num(cy - 7) << "\">" << xml_escape(pt.id)
          << "</text></g>\n";
    }
  }

  /// The scale bar and the legend of the colours.
  void legend() const {
    double y = f_.top + f_.h * f_.s + 28;
    if (vec_.bar > 0) {
      const double len = vec_.bar * vec_.k * f_.s;
      os_ << "<line class=\"bar\" x1=\"" << kMargin << "\" y1=\"" << svg_num(y) << "\" x2=\""
          << svg_num(kMargin + len) << "\" y2=\"" << svg_num(y) << "\"/>";
      os_ << "<text x=\"" << svg_num(kMargin + len + 8) << "\" y=\"" << svg_num(y + 4) << "\">"
          << xml_escape(
                 data_.pixels
                     ? fmt(tr("residual of %g mm = %g px (vectors drawn %.0f× the image scale)"),
                           vec_.bar, vec_.bar / data_.pixels->pixel_size, vec_.k)
                     : fmt(tr("residual of %g mm (vectors drawn %.0f× the image scale)"), vec_.bar,
                           vec_.k))
          << "</text>\n";
    }
    y += 26;
    const std::string stat = q_.tau_test ? "τ" : "w";
    const std::pair<const char*, std::string> legend[] = {
        {kGood, fmt("|%s| ≤ %g", stat.c_str(), warn_)},
        {kWarn, fmt("%g < |%s| ≤ %.2f", warn_, stat.c_str(), critical_)},
        {kBad, fmt(tr("|%s| > %.2f (beyond critical)"), stat.c_str(), critical_)},
        {kRemoved, tr("removed / off")},
        {kCheck, tr("check point: d = projected − measured")},
        {kUntested, tr("no test (redundancy number 0)")}};
    double x = kMargin;
    for (const auto& [colour, text] : legend) {
      if (colour == kUntested && !untested_) continue;
      const double width = 14 + 7.0 * double(text.size()) * 0.8 + 18;
      if (x + width > kPageWidth - 10 && x > kMargin) x = kMargin, y += 20;  // the next row
      os_ << "<circle cx=\"" << svg_num(x + 5) << "\" cy=\"" << svg_num(y - 4)
          << "\" r=\"5\" fill=\"" << colour << "\"/><text x=\"" << svg_num(x + 14) << "\" y=\""
          << svg_num(y) << "\">" << xml_escape(text) << "</text>\n";
      x += width;
    }
  }

  double height() const { return page_height(f_.w, f_.h); }

 private:
  /// The colour of a kept point by its largest test statistic *t (NaN: nothing to test).
  const char* test_colour(const resection::PointQuality<double>& pq, double* t) {
    const auto& tt = q_.tau_test ? pq.tau : pq.w;
    *t = std::max(std::abs(tt(0)), std::abs(tt(1)));
    if (out_.screening.report.precision.redundancy == 0) *t = std::nan("");  // w is rounding
    untested_ = untested_ || !std::isfinite(*t);
    return !std::isfinite(*t) ? kUntested : *t > critical_ ? kBad : *t > warn_ ? kWarn : kGood;
  }

  /// The vector vv [mm] from (x, y) [mm], scaled by Vectors::k and cut at twice the longest.
  void vector_line(double x, double y, const Eigen::Vector2d& vv, const char* colour,
                   bool dashed) const {
    if (!vv.allFinite() || vec_.k <= 0) return;
    const double k = vec_.k;
    const double longest = 2 * 0.08 * std::max(f_.w, f_.h);  // [mm on the page's frame]
    const Eigen::Vector2d dv = k * vv.norm() > longest ? Eigen::Vector2d(vv * (longest / vv.norm()))
                                                       : Eigen::Vector2d(k * vv);
    os_ << "<line class=\"v" << (dashed ? " dashed" : "") << "\" stroke=\"" << colour << "\" x1=\""
        << svg_num(f_.px(x)) << "\" y1=\"" << svg_num(f_.py(y)) << "\" x2=\""
        << svg_num(f_.px(x + dv(0))) << "\" y2=\"" << svg_num(f_.py(y + dv(1)))
        << "\" marker-end=\"url(#a" << (colour + 1) << ")\"/>";
  }

  std::ostream& os_;
  const resection::ObservationFile& data_;
  const Outcome& out_;
  const resection::Quality<double>& q_;
  FinalIndex idx_;
  Frame f_;
  Vectors vec_;
  double critical_;        ///< the critical value of the test (0 when not computed)
  double warn_;            ///< the statistic above which a point is drawn as a warning
  bool untested_ = false;  ///< some point has no test statistic
};

/// Draws one page at vertical offset y0 [px]; returns its height.
inline double draw_page(std::ostream& os, const PlotPage& page, std::size_t number,
                        std::size_t total, double y0) {
  os << "<g class=\"page\" id=\"page-" << number << "\" transform=\"translate(0," << svg_num(y0)
     << ")\">\n";
  os << "<title>" << xml_escape(page.label) << "</title>\n";
  const std::string heading =
      fmt("%zu/%zu: ", number, total) + page.label;  // numbers here are counts: no comma
  if (page.data == nullptr || !Frame(*page.data).drawable()) {
    const std::string why =
        page.data == nullptr ? page.error : tr("the photo coordinates are too large to draw");
    os << "<text x=\"" << kMargin << "\" y=\"24\" class=\"title\">" << xml_escape(heading)
       << "</text>\n<text x=\"" << kMargin << "\" y=\"48\" class=\"error\">" << xml_escape(why)
       << "</text>\n</g>\n";
    return 80;
  }
  Page p(os, *page.data, *page.out);
  p.title(heading);
  p.frame();
  p.control_points();
  p.other_points();
  p.legend();
  os << "</g>\n";
  return p.height();
}

}  // namespace detail

/// The whole SVG document: every page, one under the other.
inline void write_svg(std::ostream& os, const std::vector<PlotPage>& pages) {
  std::string body;
  double height = 0;
  {
    std::ostringstream ss;
    for (std::size_t i = 0; i < pages.size(); ++i) {
      height += detail::draw_page(ss, pages[i], i + 1, pages.size(), height);
      height += 20;
    }
    body = ss.str();
  }
  os << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
     << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << detail::kPageWidth
     << "\" height=\"" << svg_num(height) << "\" viewBox=\"0 0 " << detail::kPageWidth << " "
     << svg_num(height) << "\" font-family=\"DejaVu Sans, Arial, sans-serif\" font-size=\"12\">\n"
     << "<title>resect: residual plot</title>\n"
     << "<defs>\n";
  // An arrow head in each colour (SVG 1.1 has no context-stroke), named "a" + the colour's hex.
  for (const char* colour : {detail::kGood, detail::kWarn, detail::kBad, detail::kRemoved,
                             detail::kCheck, detail::kUntested})
    os << "<marker id=\"a" << (colour + 1)
       << "\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" markerWidth=\"6\" "
          "markerHeight=\"6\" orient=\"auto\"><path d=\"M0,0L10,5L0,10z\" fill=\""
       << colour << "\"/></marker>\n";
  os << "<style>.title{font-size:15px;font-weight:bold}.error{fill:#d7191c}"
        ".frame{fill:#fbfbfb;stroke:#333;stroke-width:1.2}.extent{stroke-dasharray:6 4}"
        ".axis{stroke:#bbb;stroke-width:0.8}.v{stroke-width:1.8}.dashed{stroke-dasharray:4 3}"
        ".cross{stroke:#7f7f7f;stroke-width:1.5}.bar{stroke:#000;stroke-width:2.5}"
        ".note{fill:#666;font-size:11px}</style></defs>\n"
     << "<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n"
     << body << "</svg>\n";
}

}  // namespace resect
