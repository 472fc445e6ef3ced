#pragma once
// The text, JSON and CSV reports of resect. Positions in metres; photo coordinates and
// residuals in millimetres; angles of the text report in the --angles unit (text.hpp), of the
// JSON in degrees.

#include <charconv>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <resection/io.hpp>
#include <resection/resection.hpp>
#include <string>
#include <utility>
#include <vector>

#include "lang_pt.hpp"

namespace resect {

inline const char* const kSymbols[6] = {"X0", "Y0", "Z0", "ω ", "φ ", "κ "};

/// JSON keys of a weighted ground point's adjusted coordinates, residuals and std devs.
inline const char* const kAdjustedKeys[3] = {"X_adjusted", "Y_adjusted", "Z_adjusted"};
inline const char* const kResidualKeys[3] = {"vX", "vY", "vZ"};
inline const char* const kStdKeys[3] = {"sX", "sY", "sZ"};

/// What resect computed: the final adjustment (plain, after data snooping, or after robust
/// estimation) of the points it kept, with its quality control.
struct Outcome {
  enum class Mode { plain, snooping, robust };
  Mode mode = Mode::plain;
  resection::RobustOptions<double> robust;  ///< used when mode == robust
  /// For plain: all points kept (`kept` left empty: see final_index()), nothing rejected.
  resection::Screening<double> screening;
  /// The levels the quality was assessed with; its per-point records are not stored
  /// (QualityOptions::store_points false) but computed while writing (PointRecords).
  resection::QualityOptions<double> quality_options;
};

/// The problem of the final adjustment: the input's own in plain mode (not copied), the
/// screened one otherwise.
inline const resection::Problem<double>& final_problem_of(const resection::ObservationFile& data,
                                                          const Outcome& out) {
  return out.mode == Outcome::Mode::plain ? data.problem : out.screening.problem;
}

/// The quality records of the final adjustment's points: Quality::points when they were stored,
/// else computed one at a time (resection::PointAssessor; the same values) — so that a report of
/// 10⁶ points does not first write 176 MB of records to fresh memory. Use when
/// out.screening.quality.computed.
class PointRecords {
 public:
  PointRecords(const resection::ObservationFile& data, const Outcome& out)
      : quality_(out.screening.quality) {
    const auto& pb = final_problem_of(data, out);
    if (quality_.computed && quality_.points.size() != pb.points.size())
      assessor_.emplace(pb, out.screening.report, out.quality_options);
  }
  /// The record of point k of the final adjustment.
  resection::PointQuality<double> operator[](std::size_t k) const {
    return assessor_ ? assessor_->point(k) : quality_.points[k];
  }

 private:
  const resection::Quality<double>& quality_;
  std::optional<resection::PointAssessor<double>> assessor_;
};

/// For every input point, its index in the final adjustment, or −1 when it was removed; in
/// plain mode the point's own index (all kept: no table is built).
class FinalIndex {
 public:
  FinalIndex(const Outcome& out, std::size_t n) : plain_(out.mode == Outcome::Mode::plain) {
    if (plain_) return;
    index_.assign(n, -1);
    for (std::size_t j = 0; j < out.screening.kept.size(); ++j)
      index_[out.screening.kept[j]] = std::ptrdiff_t(j);
  }
  std::ptrdiff_t operator[](std::size_t i) const { return plain_ ? std::ptrdiff_t(i) : index_[i]; }

 private:
  bool plain_;
  std::vector<std::ptrdiff_t> index_;
};

/// final_index(out, n)[i]: input point i's index in the final adjustment (−1: removed); n is the
/// number of input points.
inline FinalIndex final_index(const Outcome& out, std::size_t n) {
  return FinalIndex(out, n);
}

/// A parameter value in the JSON's units: metres for positions, degrees for angles.
inline double report_units(int i, double v) {
  return i < 3 ? v : resection::rad_to_deg(v);
}

/// A parameter value of the text report: metres, or the --angles unit, with its unit.
inline std::string text_value(int i, double v, int decimals) {
  return i < 3 ? fmt("%.*f m", decimals, v) : angle_text(v, decimals);
}

/// Input lines of the camera and observation model beyond the seed's (distortion, pixels,
/// weighted ground, priors, fixed and estimated parameters); nothing for the seed's model.
inline void print_model_input(std::ostream& os, const resection::ObservationFile& data) {
  const auto& pb = data.problem;
  const auto& io = pb.interior;
  if (io.distorted())
    os << fmt(tr("  distortion                    K1 = %.6g, K2 = %.6g, K3 = %.6g, P1 = %.6g, "
                 "P2 = %.6g, B1 = %.6g, B2 = %.6g\n"),
              io.K1, io.K2, io.K3, io.P1, io.P2, io.B1, io.B2);
  if (data.pixels)
    os << fmt(tr("  pixel coordinates             image %g × %g px of %g mm; σ and rows in px\n"),
              data.pixels->width, data.pixels->height, data.pixels->pixel_size);
  int own_sigma = 0, weighted_ground = 0;
  for (const auto& p : pb.points) {
    own_sigma += !std::isnan(p.sigma(0)) || p.rho != 0;
    weighted_ground += !resection::ground_fixed(pb, p);
  }
  if (own_sigma > 0) os << fmt(tr("  own std devs of (x, y)        %d point(s)\n"), own_sigma);
  if (weighted_ground > 0)
    os << fmt(tr("  weighted ground control       %d point(s); default σX σY σZ = %g %g %g m\n"),
              weighted_ground, pb.ground_sigma(0), pb.ground_sigma(1), pb.ground_sigma(2));
  if (resection::num_priors(pb) > 0) {
    os << tr("  priors (± σ)                 ");
    for (int j = 0; j < 6; ++j)
      if (resection::has_prior(pb, j))
        os << " " << resection::eop_names[std::size_t(j)] << " = "
           << (j < 3 ? fmt("%.6g", pb.prior(j)) : angle_short(pb.prior(j), 6)) << " ± "
           << (j < 3 ? fmt("%.3g m", pb.prior_sigma(j))
                     : angle_short(pb.prior_sigma(j), 3) + angle_suffix());
    os << "\n";
  }
  std::string fixed, estimated;
  for (int j = 0; j < 6; ++j)
    if (pb.fixed[std::size_t(j)]) fixed += std::string(" ") + resection::eop_names[std::size_t(j)];
  for (int j = 0; j < resection::kNumIop; ++j)
    if (pb.estimate[std::size_t(j)])
      estimated += std::string(" ") + resection::iop_names[std::size_t(j)];
  if (!fixed.empty()) os << tr("  fixed at the approximation   ") << fixed << "\n";
  if (!estimated.empty()) os << tr("  self-calibration of          ") << estimated << "\n";
  if (!pb.check_points.empty() || !data.off_points.empty())
    os << fmt(tr("  check points                  %zu (not adjusted); points off: %zu\n"),
              pb.check_points.size(), data.off_points.size());
}

/// The adjusted interior orientation and the correlations of all parameters (self-calibration).
inline void print_interior(std::ostream& os, const resection::ObservationFile& data,
                           const resection::Report<double>& r) {
  const auto& pb = data.problem;
  bool any = false;
  for (bool e : pb.estimate) any = any || e;
  if (!any) return;
  os << tr("\nAdjusted interior orientation (± a-posteriori standard deviation; mm, mm⁻², ...)\n");
  const auto v = r.interior.to_vector();
  for (int k = 0; k < resection::kNumIop; ++k)
    if (pb.estimate[std::size_t(k)])
      os << fmt("  %-3s = %16.9g  ± %.4g\n", resection::iop_names[std::size_t(k)], v(k),
                r.iop_std_dev(k));
  os << tr("\nCorrelations of all adjusted parameters\n") << "      ";
  for (int a : r.parameter_index) os << fmt(" %7s", resection::theta_name(a));
  os << "\n";
  for (std::size_t a = 0; a < r.parameter_index.size(); ++a) {
    os << fmt("  %-5s", resection::theta_name(r.parameter_index[a]));
    for (std::size_t b = 0; b < r.parameter_index.size(); ++b)
      os << fmt(" %7.3f", r.parameters.correlation(Eigen::Index(a), Eigen::Index(b)));
    os << "\n";
  }
}

/// Weighted ground points: adjusted coordinates, residuals and standard deviations.
inline void print_ground_points(std::ostream& os, const resection::ObservationFile& data,
                                const Outcome& out) {
  const auto& r = out.screening.report;
  if (r.ground.empty()) return;
  os << tr(
      "\nWeighted ground points: adjusted [m], v = adjusted − observed [m], σ a posteriori [m]\n");
  os << "  id                   X              Y            Z       vX      vY      vZ      σX"
        "      σY      σZ\n";
  for (const auto& g : r.ground) {
    const auto& pt = final_problem_of(data, out).points[g.index];
    os << fmt("  %-12s %14.4f %14.4f %12.4f %7.4f %7.4f %7.4f %7.4f %7.4f %7.4f\n", pt.id.c_str(),
              g.adjusted(0), g.adjusted(1), g.adjusted(2), g.residual(0), g.residual(1),
              g.residual(2), g.std_dev(0), g.std_dev(1), g.std_dev(2));
  }
}

/// Check points: projected minus measured, and their RMS.
inline void print_check_points(std::ostream& os, const resection::ObservationFile& data,
                               const resection::Report<double>& r) {
  if (r.check_points.empty()) return;
  const auto& pb = data.problem;
  os << tr("\nCheck points (not adjusted): d = projected − measured [mm]")
     << (data.pixels ? tr(" and [px]") : "") << "\n";
  for (const auto& c : r.check_points) {
    os << fmt("  %-12s dx = %9.4f  dy = %9.4f", pb.check_points[c.index].id.c_str(),
              c.difference(0), c.difference(1));
    if (data.pixels) {
      const Eigen::Vector2d px = data.pixels->pixel_difference(c.difference);
      os << fmt("   (%.3f, %.3f) px", px(0), px(1));
    }
    os << "\n";
  }
  os << fmt(tr("  RMS: x %.4f mm, y %.4f mm over %zu check point(s)"), r.check_rms(0),
            r.check_rms(1), r.check_points.size());
  if (data.pixels)
    os << fmt(" (%.3f px, %.3f px)", r.check_rms(0) / data.pixels->pixel_size,
              r.check_rms(1) / data.pixels->pixel_size);
  os << "\n";
}

/// The priors' residuals and their test against the image data.
inline void print_priors(std::ostream& os, const resection::ObservationFile& data,
                         const Outcome& out) {
  const auto& pb = data.problem;
  if (resection::num_priors(pb) == 0) return;
  const auto& r = out.screening.report;
  const auto& t = out.screening.quality.prior;
  os << tr("\nPriors: v = adjusted − prior, w = v/σ_v\n");
  for (int j = 0; j < 6; ++j)
    if (resection::has_prior(pb, j))
      os << fmt("  %-6s v = %s   w = %8.3f\n", resection::eop_names[std::size_t(j)],
                (j < 3 ? fmt("%12.6f m", r.prior_residuals(j))
                       : angle_field(r.prior_residuals(j), 12, 6) + " " + angle_unit())
                    .c_str(),
                t.w(j));
  if (t.defined)
    os << fmt(tr("  test of the priors against the image data: T = %.4f, χ²(%d) bound %.3f: %s\n"),
              t.statistic, t.dof, t.critical,
              t.passed ? tr("passed") : tr("FAILED (the prior disagrees with the image data)"));
}

/// The quality-control section: global test, points, flags, correlations, screening.
inline void print_quality(std::ostream& os, const resection::ObservationFile& data,
                          const Outcome& out) {
  const auto& sc = out.screening;
  const auto& q = sc.quality;
  const auto& r = sc.report;
  const auto& pb = data.problem;
  os << tr("\nQuality control\n");
  const auto& g = q.global;
  if (g.defined)
    os << fmt(tr("  global test: vᵀPv/σ0² = %.4f, χ²(%d) bounds at α = %g: [%.3f, %.3f]: %s\n"),
              g.statistic, g.dof, g.alpha, g.lower, g.upper,
              g.passed ? tr("passed") : tr("FAILED"));
  else
    os << tr("  global test: no redundancy, nothing to test\n");
  const char* stat = q.tau_test ? "τ" : "w";
  os << fmt(tr("  %s-test of every observation: critical value %.3f (α0 = %g); minimal detectable "
               "bias with δ0 = %.4f (β = %g)\n"),
            q.tau_test ? tr("Pope's τ") : tr("Baarda's w"), q.critical, q.alpha0, q.delta0, q.beta);
  os << fmt("  id             r_x    r_y     %s_x     %s_y    ∇x [mm]  ∇y [mm]  ext [σ]%s\n", stat,
            stat, out.mode == Outcome::Mode::robust ? tr("  weight") : "");
  const auto idx = final_index(out, pb.points.size());
  const resection::Collinearity<double> cam(r.estimate, r.interior);
  const char* beyond = tr("  <- beyond critical");
  const PointRecords records(data, out);
  Row row(os);
  for (std::size_t i = 0; i < pb.points.size(); ++i) {
    const auto& pt = pb.points[i];
    const std::string weight =
        out.mode == Outcome::Mode::robust ? fmt("  %6.3f", sc.weights[i]) : std::string();
    if (idx[i] < 0) {
      const Eigen::Vector2d v = cam(pt.ground) - pt.image;
      row.raw(fmt(tr("  %-12s  removed: v = (%.4f, %.4f) mm from the final orientation%s\n"),
                  pt.id.c_str(), v(0), v(1), weight.c_str()));
      continue;
    }
    const auto pq = records[std::size_t(idx[i])];
    const auto& t = q.tau_test ? pq.tau : pq.w;
    row.text(pt.id, 12, 2)
        .num<6, 3>(pq.redundancy(0))
        .num<6, 3>(pq.redundancy(1))
        .num<8, 3>(t(0))
        .num<8, 3>(t(1))
        .num<9, 4>(pq.mdb(0))
        .num<8, 4>(pq.mdb(1))
        .num<8, 2>(pq.external_max)
        .raw(weight)
        .raw(pq.flagged ? beyond : "")
        .end();
  }
  row.flush();
  os << tr(
      "  (r: redundancy number; ∇: minimal detectable bias; ext: the largest effect of an "
      "undetected ∇ on a parameter, in units of its a-priori σ)\n");
  const std::size_t flagged = q.num_flagged;
  if (flagged == 0 && q.worst_point < 0)
    os << tr(
        "  no observation can be tested (every redundancy number is 0): a blunder would go "
        "unnoticed\n");
  else if (flagged == 0)
    os << fmt(tr("  no observation beyond the critical value; the largest |%s| is %.3f (point %s, "
                 "%s)\n"),
              stat, std::fabs(q.worst_statistic),
              final_problem_of(data, out).points[std::size_t(q.worst_point)].id.c_str(),
              q.worst_coordinate == 0 ? "x" : "y");
  else
    os << fmt(tr("  %zu point(s) beyond the critical value: a blunder is likely; try --snooping or "
                 "--robust\n"),
              flagged);
  for (const auto& f : q.high_correlations)
    os << fmt(tr("  high correlation ρ(%s, %s) = %.4f: "), resection::theta_name(f.i),
              resection::theta_name(f.j), f.rho)
       << comma_text(tr(f.why.c_str())) << "\n";
  if (out.mode != Outcome::Mode::plain) {
    os << "\n"
       << (out.mode == Outcome::Mode::snooping ? tr("Data snooping") : tr("Robust estimation"))
       << ": " << comma_text(sc.message) << "\n";
    for (const auto& rej : sc.rejected)
      os << fmt(tr("  %s point %s: %s_%s = %.3f\n"),
                out.mode == Outcome::Mode::snooping ? tr("removed") : tr("rejected"),
                rej.id.c_str(), out.mode == Outcome::Mode::snooping ? stat : "v/σ",
                rej.coordinate == 0 ? "x" : "y", rej.statistic);
    if (out.mode == Outcome::Mode::robust)
      os << fmt(tr("  weight function %s, c = %g (in units of σ)\n"),
                resection::to_string(out.robust.function),
                out.robust.function == resection::RobustFunction::huber ? out.robust.huber_c
                                                                        : out.robust.danish_c);
  }
}

/// The status line: the library's message in English; in Portuguese the status's own words
/// (and the library's message after them when the adjustment is not usable).
inline std::string status_text(const resection::Report<double>& r) {
  if (!style().portuguese)
    return r.usable() ? comma_text(r.message)
                      : std::string(resection::to_string(r.status)) + ": " + comma_text(r.message);
  std::string s = tr(resection::to_string(r.status));
  if (r.usable()) return s + fmt(tr(" after %d iteration(s)"), r.iterations);
  return s + " (" + resection::to_string(r.status) + "): " + comma_text(r.message);
}

/// Heading, pitch and roll (conventions.hpp) with their a-posteriori standard deviations.
inline void print_heading_pitch_roll(std::ostream& os, const resection::Report<double>& r) {
  const auto h = resection::heading_pitch_roll(r.estimate);
  const Eigen::Matrix3d C =
      resection::heading_pitch_roll_covariance(r.estimate, r.precision.covariance);
  os << tr(
      "\nHeading, pitch, roll (yaw-pitch-roll z-y-x of the camera as a vehicle: forward = "
      "image +y,\n  right = image +x, down = the viewing direction; ground frame taken as "
      "east-north-up)\n");
  const char* names[3] = {tr("heading"), tr("pitch  "), tr("roll   ")};
  const double v[3] = {h.heading, h.pitch, h.roll};
  for (int i = 0; i < 3; ++i) {
    const double sd = std::sqrt(C(i, i));
    os << "  " << names[i] << " = "
       << angle_field(v[i], style().angles == Style::Angles::dms ? 17 : 14, 7) << angle_suffix()
       << "  ± " << (std::isfinite(sd) ? angle_field(sd, 9, 6) + angle_suffix() : std::string("-"))
       << "\n";
  }
}

inline void print_text_report(std::ostream& os, const std::string& name,
                              const resection::ObservationFile& data,
                              const resection::Options<double>& options, const Outcome& out) {
  const auto& r = out.screening.report;
  const auto& final_problem = final_problem_of(data, out);
  const auto& pb = data.problem;
  os << "resect " << resection::version_string
     << tr(" - space resection by the parametric method (Gauss-Markov, La = F(Xa))\n\n");
  const auto& g = out.screening.quality.global;
  if (out.screening.quality.computed && g.defined && !g.passed)
    os << fmt(tr("WARNING: the global test fails: vᵀPv/σ0² = %.4f is outside [%.3f, %.3f] "
                 "(χ²(%d), α = %g): %s\n\n"),
              g.statistic, g.lower, g.upper, g.dof, g.alpha,
              g.statistic > g.upper
                  ? tr("the residuals are larger than σ predicts (a blunder, or σ too small)")
                  : tr("the residuals are smaller than σ predicts (σ too large?)"));
  os << tr("Input: ") << name << "\n";
  os << fmt(tr("  principal distance f          %.3f mm\n"), pb.interior.f);
  os << fmt(tr("  principal point x0, y0        %.3f mm, %.3f mm\n"), pb.interior.x0,
            pb.interior.y0);
  if (pb.sigma_given)
    os << fmt(tr("  a-priori std dev of (x, y)    σx = %.3f mm, σy = %.3f mm (σ0 = 1)\n"),
              pb.image_sigma(0), pb.image_sigma(1));
  else
    os << tr(
        "  a-priori std dev of (x, y)    none given: unit weights, the precision is relative\n");
  print_model_input(os, data);
  os << fmt(tr("  control points                %zu"), pb.points.size());
  if (final_problem.points.size() != pb.points.size())
    os << fmt(tr(", %zu after screening"), final_problem.points.size());
  os << fmt(tr(" (n = %d observations, u = %d unknowns, redundancy r = %d)\n"), r.num_observations,
            r.num_parameters, r.precision.redundancy);
  const auto& a = r.approximation;
  using Source = resection::ApproximationSource;
  const char* source = r.approximation_source == Source::given ? tr("given")
                       : r.approximation_source == Source::closed_form
                           ? tr("closed-form start (P3P + RANSAC), none given")
                       : r.approximation_source == Source::prior
                           ? tr("the prior (none given)")
                           : tr("closed-form start, after the given one failed");
  os << fmt(tr("  approximation                 %s\n"), source);
  if (a.to_vector().allFinite()) {
    os << fmt("                                X0 = %.3f m, Y0 = %.3f m, Z0 = %.3f m,\n",
              a.position(0), a.position(1), a.position(2));
    os << "                                ω = " << angle_text(a.omega, 6)
       << ", φ = " << angle_text(a.phi, 6) << ", κ = " << angle_text(a.kappa, 6) << "\n";
  }
  os << fmt(tr("  stopping rule                 |dX0|,|dY0|,|dZ0| <= %g m and |dω|,|dφ|,|dκ| <= %s "
               "(at most %d iterations)\n\n"),
            options.position_tolerance,
            (style().angles == Style::Angles::dms
                 ? dms(resection::rad_to_deg(options.angle_tolerance), 4)
                 : fmt("%g", angle_number(options.angle_tolerance)) + angle_suffix())
                .c_str(),
            options.gauss_newton.max_iterations);
  if (resection::num_unknowns(pb) > 0)
    for (bool e : pb.estimate)
      if (e) {
        os << fmt(tr("  (interior parameters: each correction moves the image by <= %g mm)\n\n"),
                  options.interior_tolerance);
        break;
      }

  os << fmt(tr("Iterations: corrections dX0 dY0 dZ0 [m], dω dφ dκ [%s]; vᵀPv after each "
               "correction\n"),
            angle_unit());
  const int aw = style().angles == Style::Angles::dms   ? 17  // width of an angle column
                 : style().angles == Style::Angles::rad ? 15
                                                        : 13;
  os << "   k          dX0          dY0          dZ0" << pad_left("dω", std::size_t(aw + 1))
     << pad_left("dφ", std::size_t(aw + 1)) << pad_left("dκ", std::size_t(aw + 1))
     << "          vᵀPv\n";
  if (!r.history.empty())
    os << fmt("   0  %*.6f\n", 51 + 3 * (aw + 1), r.history.front().vtpv_before);
  for (const auto& it : r.history) {
    os << fmt("%4d", it.number);
    for (int i = 0; i < 6; ++i)
      os << (i < 3 ? fmt(" %12.6f", it.correction(i)) : " " + angle_field(it.correction(i), aw, 9));
    os << fmt(" %13.6f\n", it.vtpv_after);
  }
  os << tr("\nStatus: ") << status_text(r) << "\n";
  for (const auto& note : r.notes) os << tr("Note: ") << comma_text(note) << "\n";
  if (!r.usable()) {
    if (out.mode != Outcome::Mode::plain) os << comma_text(out.screening.message) << "\n";
    return;
  }

  const auto& p = r.precision;
  const auto& e = r.estimate;
  const double v[6] = {e.position(0), e.position(1), e.position(2), e.omega, e.phi, e.kappa};
  os << tr("\nAdjusted exterior orientation (± a-posteriori standard deviation)\n");
  const char* fixed = tr("(fixed)");
  for (int i = 0; i < 3; ++i)
    os << (pb.fixed[std::size_t(i)]
               ? fmt("  %s = %14.4f m          %s\n", kSymbols[i], v[i], fixed)
               : fmt("  %s = %14.4f m          ± %9.4f m\n", kSymbols[i], v[i], p.std_dev(i)));
  const int ew = style().angles == Style::Angles::dms ? 17 : 14;  // width of an angle
  for (int i = 3; i < 6; ++i) {
    const bool fix = pb.fixed[std::size_t(i)];
    if (style().angles == Style::Angles::deg) {  // degrees, and ° ′ ″ beside them
      const double deg = resection::rad_to_deg(v[i]), sd = resection::rad_to_deg(p.std_dev(i));
      if (fix)
        os << fmt("  %s = %14.7f° = %s  %s\n", kSymbols[i], deg, pad_left(dms(deg), 16).c_str(),
                  fixed);
      else
        os << fmt("  %s = %14.7f° = %s  ± %9.6f° = %s\n", kSymbols[i], deg,
                  pad_left(dms(deg), 16).c_str(), sd, dms(sd, 1).c_str());
    } else {
      os << "  " << kSymbols[i] << " = " << angle_field(v[i], ew, 7) << angle_suffix() << "  "
         << (fix ? std::string(fixed) : "± " + angle_field(p.std_dev(i), 9, 6) + angle_suffix())
         << "\n";
    }
  }
  print_interior(os, data, r);

  for (std::size_t k = 0; k < r.alternatives.size(); ++k) {
    const auto& alt = r.alternatives[k];
    os << fmt(tr("  alternative %zu: X0 = %.4f m, Y0 = %.4f m, Z0 = %.4f m, ω = %s, φ = %s, "
                 "κ = %s, vᵀPv = %.6g\n"),
              k + 1, alt.eop.position(0), alt.eop.position(1), alt.eop.position(2),
              angle_text(alt.eop.omega, 7).c_str(), angle_text(alt.eop.phi, 7).c_str(),
              angle_text(alt.eop.kappa, 7).c_str(), alt.vtpv);
  }
  print_heading_pitch_roll(os, r);

  os << tr("\nVariance factor\n");
  os << fmt(tr("  vᵀPv = %.6f, redundancy r = n − u = %d\n"), p.vtpv, p.redundancy);
  if (p.redundancy > 0)
    os << fmt(tr("  σ̂0² = vᵀPv / r = %.6f (σ̂0 = %.6f)\n"), p.sigma0_squared,
              std::sqrt(p.sigma0_squared));
  else
    os << tr("  σ̂0² undefined: no redundancy\n");

  os << tr("\nStandard deviations\n");
  os << tr("              a posteriori (σ̂0²·N⁻¹)    a priori (σ0²·N⁻¹, σ0 = 1)\n");
  for (int i = 0; i < 6; ++i) {
    if (i < 3) {
      os << fmt("  %s [m]   %17.6f            %17.6f\n", kSymbols[i], p.std_dev(i),
                p.std_dev_apriori(i));
    } else {
      os << "  " << kSymbols[i] << " [" << angle_unit() << "]"
         << (style().angles == Style::Angles::deg ? "   " : " ") << angle_field(p.std_dev(i), 17, 6)
         << "            " << angle_field(p.std_dev_apriori(i), 17, 6) << "\n";
    }
  }
  if (r.relative_precision)
    os << tr("  (no sigma given: the a-priori column assumes σ = 1 mm and is not meaningful)\n");

  os << tr("\nCorrelation matrix\n") << "        X0       Y0       Z0       ω        φ        κ\n";
  for (int i = 0; i < 6; ++i) {
    os << "  " << kSymbols[i];
    for (int j = 0; j < 6; ++j) os << fmt(" %8.4f", p.correlation(i, j));
    os << "\n";
  }

  os << tr("\nResiduals v = F(Xa) − Lb and adjusted photo coordinates [mm]")
     << (data.pixels ? tr("; v in pixels (column, row)") : "") << "\n";
  os << tr("  id                 x          y         vx         vy      x adj      y adj")
     << (data.pixels ? "   vx [px]   vy [px]" : "") << "\n";
  Row row(os);
  for (std::size_t i = 0; i < final_problem.points.size(); ++i) {
    const auto& pt = final_problem.points[i];
    const auto& res = r.residuals[i];
    const auto adjusted = r.adjusted_observation(final_problem, i);
    row.text(pt.id, 12, 2)
        .num<10, 3>(pt.image(0))
        .num<10, 3>(pt.image(1))
        .num<10, 4>(res(0))
        .num<10, 4>(res(1))
        .num<10, 4>(adjusted(0))
        .num<10, 4>(adjusted(1));
    if (data.pixels) {
      const Eigen::Vector2d px = data.pixels->pixel_difference(res);
      row.num<9, 3>(px(0)).num<9, 3>(px(1));
    }
    row.end();
  }
  row.flush();
  print_ground_points(os, data, out);
  print_check_points(os, data, r);
  print_priors(os, data, out);
  print_quality(os, data, out);
}

/// A matrix as an array of rows.
template <typename Derived>
nlohmann::ordered_json rows_json(const Eigen::MatrixBase<Derived>& m) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (Eigen::Index k = 0; k < m.cols(); ++k) row.push_back(m(i, k));
    a.push_back(row);
  }
  return a;
}

/// The orientation in other conventions (conventions.hpp): M (object → image, rows), its unit
/// quaternion (w, x, y, z; w ≥ 0), OpenCV's rvec [rad] / tvec [m] and heading/pitch/roll
/// [degrees], each with its a-posteriori and a-priori covariance (rad², m²) carried over by the
/// Jacobian of the conversion.
inline nlohmann::ordered_json rotation_json(const resection::Report<double>& r) {
  using json = nlohmann::ordered_json;
  const auto& e = r.estimate;
  const auto& p = r.precision;
  const auto q = resection::quaternion_of(e);
  const auto cv = resection::to_opencv(e);
  const bool post = p.covariance.allFinite();  // a posteriori: undefined without redundancy
  json quat = {{"w", q.w()}, {"x", q.x()}, {"y", q.y()}, {"z", q.z()}};
  quat["covariance"] =
      post ? rows_json(resection::quaternion_covariance(e, p.covariance)) : json(nullptr);
  quat["covariance_apriori"] = rows_json(resection::quaternion_covariance(e, p.covariance_apriori));
  json opencv = {{"rvec", {cv.rvec(0), cv.rvec(1), cv.rvec(2)}},
                 {"tvec", {cv.tvec(0), cv.tvec(1), cv.tvec(2)}},
                 {"order", "rvec_x rvec_y rvec_z tvec_x tvec_y tvec_z"}};
  opencv["covariance"] =
      post ? rows_json(resection::opencv_covariance(e, p.covariance)) : json(nullptr);
  opencv["covariance_apriori"] = rows_json(resection::opencv_covariance(e, p.covariance_apriori));
  const auto h = resection::heading_pitch_roll(e);
  const Eigen::Matrix3d ch = resection::heading_pitch_roll_covariance(e, p.covariance);
  json hpr = {{"heading", resection::rad_to_deg(h.heading)},
              {"pitch", resection::rad_to_deg(h.pitch)},
              {"roll", resection::rad_to_deg(h.roll)}};
  hpr["std"] = post ? json{{"heading", resection::rad_to_deg(std::sqrt(ch(0, 0)))},
                           {"pitch", resection::rad_to_deg(std::sqrt(ch(1, 1)))},
                           {"roll", resection::rad_to_deg(std::sqrt(ch(2, 2)))}}
                    : json(nullptr);
  hpr["covariance"] = post ? rows_json(ch) : json(nullptr);
  hpr["covariance_apriori"] =
      rows_json(resection::heading_pitch_roll_covariance(e, p.covariance_apriori));
  hpr["definition"] =
      "degrees; R_nb = P*M^T*P = Rz(heading)*Ry(pitch)*Rx(roll), body frame x forward = image +y, "
      "y right = image +x, z down = viewing direction; navigation frame north-east-down with the "
      "ground frame taken as east-north-up; P = [[0,1,0],[1,0,0],[0,0,-1]]; covariances in rad^2";
  return json{{"M", rows_json(resection::rotation_matrix(e.omega, e.phi, e.kappa))},
              {"quaternion", quat},
              {"opencv", opencv},
              {"heading_pitch_roll", hpr}};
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
                                          const Outcome& out) {
  using json = nlohmann::ordered_json;
  const auto& sc = out.screening;
  const auto& r = sc.report;
  const auto& q = sc.quality;
  const PointRecords records(data, out);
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
  j["approximation"] =
      data.approximation ? eop_json(data.approximation->to_vector()) : json(nullptr);
  j["approximation_source"] = resection::to_string(r.approximation_source);
  j["start"] = r.approximation.to_vector().allFinite() ? eop_json(r.approximation.to_vector())
                                                       : json(nullptr);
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
  j["covariance"] = ok && p.covariance.allFinite() ? matrix_json(p.covariance) : json(nullptr);
  j["covariance_apriori"] = ok ? matrix_json(p.covariance_apriori) : json(nullptr);
  j["correlation"] = ok ? matrix_json(p.correlation) : json(nullptr);
  j["rotation"] = ok ? rotation_json(r) : json(nullptr);
  json alternatives = json::array();
  for (const auto& alt : r.alternatives)
    alternatives.push_back({{"eop", eop_json(alt.eop.to_vector())}, {"vtpv", alt.vtpv}});
  j["alternatives"] = alternatives;
  j["notes"] = r.notes;
  // Interior orientation as used (adjusted when estimated), and the estimated ones' std devs.
  const auto iov = r.interior.to_vector();
  json iop = json::object(), std_iop = json::object();
  for (int k = 0; k < resection::kNumIop; ++k) {
    iop[resection::iop_names[std::size_t(k)]] = iov(k);
    if (pb.estimate[std::size_t(k)])
      std_iop[resection::iop_names[std::size_t(k)]] = ok ? json(r.iop_std_dev(k)) : json(nullptr);
  }
  j["iop"] = iop;
  j["std_iop"] = std_iop;
  json names = json::array();
  for (int a : r.parameter_index) names.push_back(resection::theta_name(a));
  j["parameters"] = names;
  auto dyn = [&](const Eigen::MatrixXd& m) {
    if (!ok || m.size() == 0 || !m.allFinite()) return json(nullptr);
    json rows = json::array();
    for (Eigen::Index a = 0; a < m.rows(); ++a) {
      json row = json::array();
      for (Eigen::Index b = 0; b < m.cols(); ++b) row.push_back(m(a, b));
      rows.push_back(row);
    }
    return rows;
  };
  j["covariance_all"] = dyn(r.parameters.covariance);
  j["correlation_all"] = dyn(r.parameters.correlation);
  if (!pb.check_points.empty()) {
    json cps = json::array();
    for (const auto& c : r.check_points) {
      json o = {
          {"id", pb.check_points[c.index].id}, {"dx", c.difference(0)}, {"dy", c.difference(1)}};
      if (data.pixels) {
        const Eigen::Vector2d px = data.pixels->pixel_difference(c.difference);
        o["dx_px"] = px(0);
        o["dy_px"] = px(1);
      }
      cps.push_back(std::move(o));
    }
    j["check_points"] = {{"rms_x", ok ? json(r.check_rms(0)) : json(nullptr)},
                         {"rms_y", ok ? json(r.check_rms(1)) : json(nullptr)},
                         {"points", cps}};
  } else {
    j["check_points"] = nullptr;
  }
  if (resection::num_priors(pb) > 0) {
    json pr = json::object(), w = json::object();
    for (int k = 0; k < 6; ++k) {
      const bool has = resection::has_prior(pb, k) && ok;
      pr[resection::eop_names[std::size_t(k)]] =
          has ? json(report_units(k, r.prior_residuals(k))) : json(nullptr);
      w[resection::eop_names[std::size_t(k)]] =
          has && q.computed ? json(q.prior.w(k)) : json(nullptr);
    }
    j["prior_residuals"] = pr;
    j["prior_test"] = q.computed && q.prior.defined ? json{{"statistic", q.prior.statistic},
                                                           {"dof", q.prior.dof},
                                                           {"critical", q.prior.critical},
                                                           {"passed", q.prior.passed},
                                                           {"w", w}}
                                                    : json(nullptr);
  } else {
    j["prior_residuals"] = nullptr;
    j["prior_test"] = nullptr;
  }
  if (q.computed) {
    j["global_test"] = {{"statistic", q.global.statistic}, {"dof", q.global.dof},
                        {"lower", q.global.lower},         {"upper", q.global.upper},
                        {"alpha", q.global.alpha},         {"passed", q.global.passed}};
    j["test"] = {{"statistic", q.tau_test ? "tau" : "w"},
                 {"critical", q.critical},
                 {"alpha0", q.alpha0},
                 {"beta", q.beta},
                 {"delta0", q.delta0}};
    json flags = json::array();
    for (const auto& f : q.high_correlations)
      flags.push_back(
          {{"parameters", json::array({resection::theta_name(f.i), resection::theta_name(f.j)})},
           {"rho", f.rho},
           {"why", f.why}});
    j["high_correlations"] = flags;
  } else {
    j["global_test"] = nullptr;
    j["test"] = nullptr;
    j["high_correlations"] = nullptr;
  }
  if (out.mode != Outcome::Mode::plain) {
    j["screening"] = {
        {"method", out.mode == Outcome::Mode::snooping
                       ? std::string("snooping")
                       : std::string("robust_") + resection::to_string(out.robust.function)},
        {"message", sc.message},
        {"refused", sc.refused},
        {"rounds", sc.rounds}};
  }
  json rejected = json::array();
  for (const auto& rej : sc.rejected)
    rejected.push_back(
        {{"id", rej.id}, {"coordinate", rej.coordinate == 0 ? "x" : "y"}, {"w", rej.statistic}});
  j["rejected"] = rejected;
  json pts = json::array();
  const auto idx = final_index(out, pb.points.size());
  const resection::Collinearity<double> cam(r.estimate, r.interior);
  // For each point of the final adjustment, its entry in r.ground (−1: none): one lookup each.
  std::vector<std::ptrdiff_t> ground_of(final_problem_of(data, out).points.size(), -1);
  for (std::size_t gi = 0; gi < r.ground.size(); ++gi)
    if (r.ground[gi].index < ground_of.size()) ground_of[r.ground[gi].index] = std::ptrdiff_t(gi);
  for (std::size_t i = 0; i < pb.points.size(); ++i) {
    const auto& pt = pb.points[i];
    json o = {{"id", pt.id},       {"line", pt.line},     {"x", pt.image(0)},
              {"y", pt.image(1)},  {"X", pt.ground(0)},   {"Y", pt.ground(1)},
              {"Z", pt.ground(2)}, {"used", idx[i] >= 0}, {"use", "control"}};
    const std::size_t k = std::size_t(idx[i]);
    if (data.pixels) {
      const bool have = ok && idx[i] >= 0 && k < r.residuals.size();
      const Eigen::Vector2d px =
          have ? data.pixels->pixel_difference(r.residuals[k]) : Eigen::Vector2d::Zero();
      o["vx_px"] = have ? json(px(0)) : json(nullptr);
      o["vy_px"] = have ? json(px(1)) : json(nullptr);
    }
    if (ok && idx[i] >= 0 && k < ground_of.size() && ground_of[k] >= 0) {
      const auto& g = r.ground[std::size_t(ground_of[k])];
      const std::pair<const char* const*, const Eigen::Vector3d*> fields[] = {
          {kAdjustedKeys, &g.adjusted}, {kResidualKeys, &g.residual}, {kStdKeys, &g.std_dev}};
      for (const auto& [keys, value] : fields)
        for (int c = 0; c < 3; ++c) o[keys[c]] = (*value)(c);
    }
    if (ok && idx[i] >= 0 && k < r.residuals.size()) {
      const auto adjusted = r.adjusted_observation(final_problem_of(data, out), k);
      o["vx"] = r.residuals[k](0);
      o["vy"] = r.residuals[k](1);
      o["x_adjusted"] = adjusted(0);
      o["y_adjusted"] = adjusted(1);
    } else if (ok) {  // removed: its misclosure against the final orientation
      const Eigen::Vector2d v = cam(pt.ground) - pt.image;
      o["vx"] = v(0);
      o["vy"] = v(1);
      o["x_adjusted"] = nullptr;
      o["y_adjusted"] = nullptr;
    } else {
      for (const char* key : {"vx", "vy", "x_adjusted", "y_adjusted"}) o[key] = nullptr;
    }
    if (q.computed && idx[i] >= 0) {
      const auto pq = records[k];
      o["r_x"] = pq.redundancy(0);
      o["r_y"] = pq.redundancy(1);
      o["w_x"] = pq.w(0);
      o["w_y"] = pq.w(1);
      o["tau_x"] = pq.tau(0);
      o["tau_y"] = pq.tau(1);
      o["mdb_x"] = pq.mdb(0);
      o["mdb_y"] = pq.mdb(1);
      o["external_x"] = eop_json(pq.external.col(0));
      o["external_y"] = eop_json(pq.external.col(1));
      o["external_max"] = pq.external_max;
      o["flagged"] = pq.flagged;
    } else {
      for (const char* key : {"r_x", "r_y", "w_x", "w_y", "tau_x", "tau_y", "mdb_x", "mdb_y",
                              "external_x", "external_y", "external_max", "flagged"})
        o[key] = nullptr;
    }
    if (out.mode == Outcome::Mode::robust)
      o["weight"] = sc.weights.empty() ? json(nullptr) : json(sc.weights[i]);
    pts.push_back(std::move(o));
  }
  // Check and off points, with their use (their differences are under check_points).
  for (const auto* list : {&pb.check_points, &data.off_points})
    for (const auto& pt : *list)
      pts.push_back({{"id", pt.id},
                     {"line", pt.line},
                     {"x", pt.image(0)},
                     {"y", pt.image(1)},
                     {"X", pt.ground(0)},
                     {"Y", pt.ground(1)},
                     {"Z", pt.ground(2)},
                     {"used", false},
                     {"use", list == &pb.check_points ? "check" : "off"}});
  j["points"] = std::move(pts);
  return j;
}

/// A CSV field (RFC 4180): quoted when it holds a comma, a quote or a line break.
inline std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

/// The header of the --csv point table (photo coordinates, residuals and ∇ in mm).
inline const char* const kCsvHeader = "image,id,x,y,vx,vy,r_x,r_y,w_x,w_y,mdb_x,mdb_y,use\n";

/// The rows of one image's point table for --csv, in the order control, check, off points:
/// x y observed [mm]; vx vy = F(Xa) − Lb [mm] (of a removed point: its misclosure against the
/// final orientation; of a check point: d = projected − measured); r, w (or τ with --tau: the
/// statistic the flags use is w_x/w_y's place), ∇ [mm] for the points of the final adjustment;
/// use = control, removed, check or off. Empty fields: not defined for that point.
inline void write_csv_rows(std::ostream& os, const std::string& image,
                           const resection::ObservationFile& data, const Outcome& out) {
  const auto& pb = data.problem;
  const auto& sc = out.screening;
  const auto& r = sc.report;
  const auto& q = sc.quality;
  const PointRecords records(data, out);
  const bool ok = r.usable();
  const auto idx = final_index(out, pb.points.size());
  const resection::Collinearity<double> cam(r.estimate, r.interior);
  auto num = [](double v) {  // CSV: always a decimal point
    return std::isfinite(v) ? detail::format_all("%.9g", v) : std::string();
  };
  const std::string name = csv_field(image);
  for (std::size_t i = 0; i < pb.points.size(); ++i) {
    const auto& pt = pb.points[i];
    const std::size_t k = std::size_t(idx[i]);
    const bool kept = idx[i] >= 0;
    Eigen::Vector2d v = Eigen::Vector2d::Constant(std::nan(""));
    if (ok && kept && k < r.residuals.size())
      v = r.residuals[k];
    else if (ok)
      v = cam(pt.ground) - pt.image;
    os << name << ',' << csv_field(pt.id) << ',' << num(pt.image(0)) << ',' << num(pt.image(1))
       << ',' << num(v(0)) << ',' << num(v(1));
    if (q.computed && kept) {
      const auto pq = records[k];
      for (const double x :
           {pq.redundancy(0), pq.redundancy(1), pq.w(0), pq.w(1), pq.mdb(0), pq.mdb(1)})
        os << ',' << num(x);
    } else {
      os << ",,,,,,";
    }
    os << ',' << (kept ? "control" : "removed") << '\n';
  }
  std::vector<Eigen::Vector2d> d(pb.check_points.size(), Eigen::Vector2d::Constant(std::nan("")));
  for (const auto& c : r.check_points)
    if (c.index < d.size()) d[c.index] = c.difference;
  for (std::size_t i = 0; i < pb.check_points.size(); ++i) {
    const auto& pt = pb.check_points[i];
    os << name << ',' << csv_field(pt.id) << ',' << num(pt.image(0)) << ',' << num(pt.image(1))
       << ',' << num(d[i](0)) << ',' << num(d[i](1)) << ",,,,,,,check\n";
  }
  for (const auto& pt : data.off_points)
    os << name << ',' << csv_field(pt.id) << ',' << num(pt.image(0)) << ',' << num(pt.image(1))
       << ",,,,,,,,,off\n";
}

/// `resect simulate`: predicted against empirical precision of the file's configuration.
inline void print_simulation(std::ostream& os, const std::string& name,
                             const resection::ObservationFile& data,
                             const resection::SimulationOptions<double>& so,
                             const resection::SimulationReport<double>& s) {
  const auto& pb = data.problem;
  os << "Simulation of " << name << ": " << s.runs << " noisy realisations (seed " << so.seed
     << "), each adjusted from the truth\n";
  os << fmt(
      "  truth: the adjusted orientation of the file, X0 Y0 Z0 = %.4f %.4f %.4f m,\n"
      "         omega phi kappa = %.6f %.6f %.6f°; its points and camera as given\n",
      s.truth.position.x(), s.truth.position.y(), s.truth.position.z(),
      resection::rad_to_deg(s.truth.omega), resection::rad_to_deg(s.truth.phi),
      resection::rad_to_deg(s.truth.kappa));
  os << "  noise: " << pb.points.size() << " control points, photo coordinates with "
     << (pb.sigma_given ? fmt("σx σy = %g %g mm", pb.image_sigma(0), pb.image_sigma(1))
                        : std::string("unit weights (no sigma given: σ = 1 mm)"))
     << " (or each point's own)";
  if ((pb.ground_sigma.array() > 0).any())
    os << fmt(", ground σX σY σZ = %g %g %g m", pb.ground_sigma(0), pb.ground_sigma(1),
              pb.ground_sigma(2));
  if (resection::num_priors(pb) > 0) os << ", priors with their prior_sigma";
  os << "\n  usable adjustments: " << s.usable_runs << " of " << s.runs << "\n";
  for (std::size_t k = 0; k < s.failures.size(); ++k)
    if (s.failures[k] > 0)
      os << "    " << resection::to_string(resection::Status(k)) << ": " << s.failures[k] << "\n";
  os << "\nPrecision (angles in degrees): predicted = a-priori sqrt(diag(σ0²·N⁻¹)) at the truth;\n"
        "empirical = std dev of the estimates over the usable runs\n";
  os << "  parameter       predicted σ       empirical σ   empirical/predicted     mean error\n";
  for (std::size_t a = 0; a < s.parameter_index.size(); ++a) {
    const int j = s.parameter_index[a];
    const bool angle = j >= 3 && j < resection::kNumEop;
    const double k = angle ? resection::rad_to_deg(1.0) : 1.0;
    const char* unit = j < 3 ? "m" : angle ? "°" : j == resection::kNumEop ? "mm" : "";
    const int i = int(a);
    os << fmt("  %-6s %-3s %17.6g %17.6g %21.4f %14.3g\n", resection::theta_name(j), unit,
              k * s.predicted_std_dev(i), k * s.empirical_std_dev(i),
              s.empirical_std_dev(i) / s.predicted_std_dev(i), k * s.mean_error(i));
  }
  double worst = 0;
  int wi = 0, wj = 0;
  const int u = int(s.parameter_index.size());
  for (int i = 0; i < u; ++i)
    for (int j = i + 1; j < u; ++j) {
      const double d = std::abs(s.empirical_correlation(i, j) - s.predicted_correlation(i, j));
      if (d > worst) worst = d, wi = i, wj = j;
    }
  if (u > 1)
    os << fmt("  correlations: largest |empirical − predicted| = %.3f (%s, %s: %.3f vs %.3f)\n",
              worst, resection::theta_name(s.parameter_index[std::size_t(wi)]),
              resection::theta_name(s.parameter_index[std::size_t(wj)]),
              s.empirical_correlation(wi, wj), s.predicted_correlation(wi, wj));
  if (s.redundancy > 0) {
    os << fmt("  mean σ̂0² = %.4f (expected 1; r = %d)\n", s.mean_sigma0_squared, s.redundancy);
    os << fmt("  global test rejected %.2f %% of the runs (expected α = %.2f %%)\n",
              100 * s.rejection_rate, 100 * s.alpha);
  } else {
    os << "  no redundancy (r = 0): σ̂0² and the global test are not defined\n";
  }
  os << "\nThe empirical σ agree with the predicted ones within a few per cent when the model is\n"
        "nearly linear over the noise; a larger ratio means the geometry is too weak for it.\n";
}

}  // namespace resect
