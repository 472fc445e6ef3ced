#pragma once
// The --csv point table of resect: one row per point of every input, photo coordinates,
// residuals and minimal detectable biases in millimetres, and in pixels for an input in pixels.

#include <cmath>
#include <ostream>
#include <resection/io.hpp>
#include <resection/resection.hpp>
#include <string>
#include <string_view>

#include "outcome.hpp"
#include "text.hpp"

namespace resect {

/// A text field of the CSV (a file or image name, a point id; RFC 4180): quoted when it holds a
/// comma, a quote or a line break; one that begins with `=`, `+`, `-`, `@`, a tab or a CR gets a
/// leading `'`, so that a spreadsheet shows it as text instead of running it as a formula
/// (OWASP's advice against CSV injection).
inline std::string csv_field(const std::string& text) {
  const bool formula =
      !text.empty() && std::string_view("=+-@\t\r").find(text[0]) != std::string_view::npos;
  const std::string s = formula ? "'" + text : text;
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

/// The header of the --csv point table: the file and the image (its `photo` name; empty for a
/// file of one image), the photo coordinates, residuals and ∇ in mm; for an input in pixels,
/// its observed column and row, v and ∇ in pixels too.
inline const char* const kCsvHeader =
    "file,image,id,x,y,vx,vy,r_x,r_y,w_x,w_y,mdb_x,mdb_y,use,col,row,vx_px,vy_px,mdb_x_px,"
    "mdb_y_px\n";

/// The rows of one image's point table for --csv, in the order control, check, off points:
/// x y observed [mm]; vx vy = F(Xa) − Lb [mm] (of a removed point: its misclosure against the
/// final orientation; of a check point: d = projected − measured); r, w (or τ with --tau: the
/// statistic the flags use is w_x/w_y's place), ∇ [mm] for the points of the final adjustment;
/// use = control, removed, check or off. Empty fields: not defined for that point.
inline void write_csv_rows(std::ostream& os, const std::string& file, const std::string& image,
                           const resection::ObservationFile& data, const Outcome& out) {
  const auto& pb = data.problem;
  const auto& sc = out.screening;
  const auto& r = sc.report;
  const auto& q = sc.quality;
  const PointRecords records(data, out);
  // v of a converged estimate, usable or not (the status says whether to use it)
  const bool has_v = r.has_estimate();
  const auto idx = final_index(out, pb.points.size());
  const resection::Collinearity<double> cam(r.estimate, r.interior);
  auto num = [](double v) {  // CSV: always a decimal point
    return std::isfinite(v) ? detail::format_all("%.9g", v) : std::string();
  };
  const std::string name = csv_field(file) + ',' + csv_field(image);
  // col, row, vx_px, vy_px, mdb_x_px, mdb_y_px: empty for an input in mm
  auto pixel_fields = [&](const Eigen::Vector2d& x, const Eigen::Vector2d& v,
                          const Eigen::Vector2d& mdb) {
    if (!data.pixels) return std::string(",,,,,");
    const Eigen::Vector2d c = data.pixels->pixel(x), dv = data.pixels->pixel_difference(v);
    const double ps = data.pixels->pixel_size;
    return num(c(0)) + ',' + num(c(1)) + ',' + num(dv(0)) + ',' + num(dv(1)) + ',' +
           num(mdb(0) / ps) + ',' + num(mdb(1) / ps);
  };
  const Eigen::Vector2d none = Eigen::Vector2d::Constant(std::nan(""));
  for (std::size_t i = 0; i < pb.points.size(); ++i) {
    const auto& pt = pb.points[i];
    const std::size_t k = std::size_t(idx[i]);
    const bool kept = idx[i] >= 0;
    Eigen::Vector2d v = Eigen::Vector2d::Constant(std::nan(""));
    if (has_v && kept && k < r.residuals.size())
      v = r.residuals[k];
    else if (has_v)
      v = cam(pt.ground) - pt.image;
    os << name << ',' << csv_field(pt.id) << ',' << num(pt.image(0)) << ',' << num(pt.image(1))
       << ',' << num(v(0)) << ',' << num(v(1));
    Eigen::Vector2d mdb = none;
    if (q.computed && kept) {
      const auto pq = records[k];
      mdb = pq.mdb;
      for (const double x :
           {pq.redundancy(0), pq.redundancy(1), pq.w(0), pq.w(1), pq.mdb(0), pq.mdb(1)})
        os << ',' << num(x);
    } else {
      os << ",,,,,,";
    }
    os << ',' << (kept ? "control" : "removed") << ',' << pixel_fields(pt.image, v, mdb) << '\n';
  }
  std::vector<Eigen::Vector2d> d(pb.check_points.size(), Eigen::Vector2d::Constant(std::nan("")));
  for (const auto& c : r.check_points)
    if (c.index < d.size()) d[c.index] = c.difference;
  for (std::size_t i = 0; i < pb.check_points.size(); ++i) {
    const auto& pt = pb.check_points[i];
    os << name << ',' << csv_field(pt.id) << ',' << num(pt.image(0)) << ',' << num(pt.image(1))
       << ',' << num(d[i](0)) << ',' << num(d[i](1)) << ",,,,,,,check,"
       << pixel_fields(pt.image, d[i], none) << '\n';
  }
  for (const auto& pt : data.off_points)
    os << name << ',' << csv_field(pt.id) << ',' << num(pt.image(0)) << ',' << num(pt.image(1))
       << ",,,,,,,,,off," << pixel_fields(pt.image, none, none) << '\n';
}

}  // namespace resect
