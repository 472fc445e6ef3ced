#pragma once
// The text and JSON reports of resect. Angles are printed in degrees (and as ° ′ ″); positions
// in metres; photo coordinates and residuals in millimetres.

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <ostream>
#include <resection/resection.hpp>
#include <string>

namespace resect {

/// printf into a std::string.
template <typename... Args>
std::string fmt(const char* format, Args... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, args...);
  return buf;
}

/// s right-aligned in `width` characters (UTF-8 code points, not bytes).
inline std::string pad_left(const std::string& s, std::size_t width) {
  std::size_t chars = 0;
  for (const char c : s) chars += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  return chars >= width ? s : std::string(width - chars, ' ') + s;
}

/// Degrees as ±D° MM′ SS.ss″ (decimals: digits of the seconds).
inline std::string dms(double deg, int decimals = 2) {
  if (!std::isfinite(deg)) return "nan";
  const bool negative = deg < 0;
  const double scale = std::pow(10.0, decimals);
  // Round once, in units of the last printed digit of the seconds, so 59.999″ carries over.
  const double total = std::round(std::fabs(deg) * 3600.0 * scale);
  const double per_degree = 3600.0 * scale, per_minute = 60.0 * scale;
  const long long d = static_cast<long long>(total / per_degree);
  const double rest = total - static_cast<double>(d) * per_degree;
  const long long m = static_cast<long long>(rest / per_minute);
  const double s = (rest - static_cast<double>(m) * per_minute) / scale;
  return fmt("%s%lld° %02lld′ %0*.*f″", negative ? "-" : "", d, m, decimals + 3, decimals, s);
}

inline const char* const kSymbols[6] = {"X0", "Y0", "Z0", "ω ", "φ ", "κ "};

/// A parameter value in report units: metres for positions, degrees for angles.
inline double report_units(int i, double v) {
  return i < 3 ? v : resection::rad_to_deg(v);
}

inline void print_text_report(std::ostream& os, const std::string& name,
                              const resection::ObservationFile& data,
                              const resection::Options<double>& options,
                              const resection::Report<double>& r) {
  using resection::rad_to_deg;
  const auto& pb = data.problem;
  const auto& a = *data.approximation;
  os << "resect " << resection::version_string
     << " - space resection by the parametric method (Gauss-Markov, La = F(Xa))\n\n";
  os << "Input: " << name << "\n";
  os << fmt("  principal distance f          %.3f mm\n", pb.interior.f);
  os << fmt("  principal point x0, y0        %.3f mm, %.3f mm\n", pb.interior.x0, pb.interior.y0);
  if (pb.sigma_given)
    os << fmt("  a-priori std dev of (x, y)    σx = %.3f mm, σy = %.3f mm (σ0 = 1)\n",
              pb.image_sigma(0), pb.image_sigma(1));
  else
    os << "  a-priori std dev of (x, y)    none given: unit weights, the precision is relative\n";
  os << fmt(
      "  control points                %d (n = %d observations, u = %d unknowns, "
      "redundancy r = %d)\n",
      r.num_points, r.num_observations, r.num_parameters, r.precision.redundancy);
  os << fmt("  approximation                 X0 = %.3f m, Y0 = %.3f m, Z0 = %.3f m,\n",
            a.position(0), a.position(1), a.position(2));
  os << fmt("                                ω = %.6f°, φ = %.6f°, κ = %.6f°\n",
            rad_to_deg(a.omega), rad_to_deg(a.phi), rad_to_deg(a.kappa));
  os << fmt(
      "  stopping rule                 |dX0|,|dY0|,|dZ0| <= %g m and |dω|,|dφ|,|dκ| <= %g° "
      "(at most %d iterations)\n\n",
      options.position_tolerance, rad_to_deg(options.angle_tolerance),
      options.gauss_newton.max_iterations);

  os << "Iterations: corrections dX0 dY0 dZ0 [m], dω dφ dκ [°]; vᵀPv after each correction\n";
  os << "   k          dX0          dY0          dZ0            dω            dφ            dκ"
        "          vᵀPv\n";
  if (!r.history.empty()) os << fmt("   0  %90.6f\n", r.history.front().vtpv_before);
  for (const auto& it : r.history) {
    os << fmt("%4d", it.number);
    for (int i = 0; i < 6; ++i)
      os << (i < 3 ? fmt(" %12.6f", it.correction(i))
                   : fmt(" %13.9f", rad_to_deg(it.correction(i))));
    os << fmt(" %13.6f\n", it.vtpv_after);
  }
  if (r.usable())
    os << "\nStatus: " << r.message << "\n";
  else
    os << "\nStatus: " << resection::to_string(r.status) << ": " << r.message << "\n";
  if (!r.usable()) return;

  const auto& p = r.precision;
  const auto& e = r.estimate;
  const double v[6] = {e.position(0), e.position(1), e.position(2), e.omega, e.phi, e.kappa};
  os << "\nAdjusted exterior orientation (± a-posteriori standard deviation)\n";
  for (int i = 0; i < 3; ++i)
    os << fmt("  %s = %14.4f m          ± %9.4f m\n", kSymbols[i], v[i], p.std_dev(i));
  for (int i = 3; i < 6; ++i) {
    const double deg = rad_to_deg(v[i]), sd = rad_to_deg(p.std_dev(i));
    os << fmt("  %s = %14.7f° = %s  ± %9.6f° = %s\n", kSymbols[i], deg,
              pad_left(dms(deg), 16).c_str(), sd, dms(sd, 1).c_str());
  }

  os << "\nVariance factor\n";
  os << fmt("  vᵀPv = %.6f, redundancy r = n − u = %d\n", p.vtpv, p.redundancy);
  if (p.redundancy > 0)
    os << fmt("  σ̂0² = vᵀPv / r = %.6f (σ̂0 = %.6f)\n", p.sigma0_squared,
              std::sqrt(p.sigma0_squared));
  else
    os << "  σ̂0² undefined: no redundancy\n";

  os << "\nStandard deviations\n";
  os << "              a posteriori (σ̂0²·N⁻¹)    a priori (σ0²·N⁻¹, σ0 = 1)\n";
  for (int i = 0; i < 6; ++i) {
    const char* unit = i < 3 ? "m" : "°";
    os << fmt("  %s [%s]   %17.6f            %17.6f\n", kSymbols[i], unit,
              report_units(i, p.std_dev(i)), report_units(i, p.std_dev_apriori(i)));
  }
  if (r.relative_precision)
    os << "  (no sigma given: the a-priori column assumes σ = 1 mm and is not meaningful)\n";

  os << "\nCorrelation matrix\n        X0       Y0       Z0       ω        φ        κ\n";
  for (int i = 0; i < 6; ++i) {
    os << "  " << kSymbols[i];
    for (int j = 0; j < 6; ++j) os << fmt(" %8.4f", p.correlation(i, j));
    os << "\n";
  }

  os << "\nResiduals v = F(Xa) − Lb and adjusted photo coordinates [mm]\n";
  os << "  id                 x          y         vx         vy      x adj      y adj\n";
  for (std::size_t i = 0; i < pb.points.size(); ++i) {
    const auto& pt = pb.points[i];
    const auto& res = r.residuals[i];
    const auto adjusted = r.adjusted_observation(pb, i);
    os << fmt("  %-12s %10.3f %10.3f %10.4f %10.4f %10.4f %10.4f\n", pt.id.c_str(), pt.image(0),
              pt.image(1), res(0), res(1), adjusted(0), adjusted(1));
  }
}

/// A 6-vector as {"X0": .., ...} in report units (m, degrees).
inline nlohmann::ordered_json eop_json(const resection::Vector6<double>& v) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (int i = 0; i < 6; ++i) j[resection::eop_names[std::size_t(i)]] = report_units(i, v(i));
  return j;
}

/// A 6×6 matrix as an array of rows.
inline nlohmann::ordered_json matrix_json(const resection::Matrix6<double>& m) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (int i = 0; i < 6; ++i) {
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (int j = 0; j < 6; ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

inline nlohmann::ordered_json json_report(const std::string& name,
                                          const resection::ObservationFile& data,
                                          const resection::Report<double>& r) {
  using json = nlohmann::ordered_json;
  const auto& pb = data.problem;
  const auto& p = r.precision;
  json j;
  j["status"] = resection::to_string(r.status);
  j["message"] = r.message;
  j["usable"] = r.usable();
  j["input"] = {{"file", name},
                {"f", pb.interior.f},
                {"x0", pb.interior.x0},
                {"y0", pb.interior.y0},
                {"sigma", pb.sigma_given ? json::array({pb.image_sigma(0), pb.image_sigma(1)})
                                         : json(nullptr)}};
  j["relative_precision"] = r.relative_precision;
  j["approximation"] = eop_json(data.approximation->to_vector());
  j["iterations"] = r.iterations;
  json hist = json::array();
  for (const auto& it : r.history)
    hist.push_back({{"iteration", it.number},
                    {"correction", eop_json(it.correction)},
                    {"vtpv_before", it.vtpv_before},
                    {"vtpv_after", it.vtpv_after}});
  j["history"] = hist;
  // The estimate and its precision only when usable; otherwise null, with the iterate where the
  // solver stopped in `last_iterate` (never to be taken as an answer).
  const bool ok = r.usable();
  j["eop"] = ok ? eop_json(r.estimate.to_vector()) : json(nullptr);
  j["last_iterate"] = ok ? json(nullptr) : eop_json(r.estimate.to_vector());
  j["std"] = ok ? eop_json(p.std_dev) : json(nullptr);
  j["std_apriori"] = ok ? eop_json(p.std_dev_apriori) : json(nullptr);
  j["sigma0_squared"] = ok ? json(p.sigma0_squared) : json(nullptr);
  j["redundancy"] = p.redundancy;
  j["num_observations"] = r.num_observations;
  j["num_parameters"] = r.num_parameters;
  j["vtpv"] = ok ? json(p.vtpv) : json(nullptr);
  j["rcond"] = r.rcond;
  j["covariance"] = ok ? matrix_json(p.covariance) : json(nullptr);
  j["covariance_apriori"] = ok ? matrix_json(p.covariance_apriori) : json(nullptr);
  j["correlation"] = ok ? matrix_json(p.correlation) : json(nullptr);
  json pts = json::array();
  for (std::size_t i = 0; i < pb.points.size(); ++i) {
    const auto& pt = pb.points[i];
    json o = {{"id", pt.id},       {"line", pt.line},   {"x", pt.image(0)}, {"y", pt.image(1)},
              {"X", pt.ground(0)}, {"Y", pt.ground(1)}, {"Z", pt.ground(2)}};
    if (r.usable() && i < r.residuals.size()) {
      const auto adjusted = r.adjusted_observation(pb, i);
      o["vx"] = r.residuals[i](0);
      o["vy"] = r.residuals[i](1);
      o["x_adjusted"] = adjusted(0);
      o["y_adjusted"] = adjusted(1);
    } else {
      o["vx"] = o["vy"] = o["x_adjusted"] = o["y_adjusted"] = nullptr;
    }
    pts.push_back(o);
  }
  j["points"] = pts;
  return j;
}

}  // namespace resect
