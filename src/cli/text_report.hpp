#pragma once
// The text report of resect: input, iterations, adjusted orientation, precision, residuals and
// quality control. Positions in metres; photo coordinates and residuals in millimetres; angles
// in the --angles unit (text.hpp).

#include <algorithm>
#include <cmath>
#include <ostream>
#include <resection/io.hpp>
#include <resection/resection.hpp>
#include <string>

#include "colmap_pose.hpp"
#include "lang_pt.hpp"
#include "lang_pt_messages.hpp"
#include "outcome.hpp"

namespace resect {

inline const char* const kSymbols[6] = {"X0", "Y0", "Z0", "ω ", "φ ", "κ "};

/// A camera model as the file writes it: "NAME P1 P2 …" (10 significant digits).
inline std::string camera_text(const resection::CameraModel& m) {
  std::string s = m.info->name;
  for (const double v : m.params) s += fmt(" %.10g", v);
  return s;
}

/// Input lines of the general model (distortion, pixels, weighted ground, priors, fixed and
/// estimated parameters); nothing for the plain collinearity model.
inline void print_model_input(std::ostream& os, const resection::ObservationFile& data) {
  const auto& pb = data.problem;
  const auto& io = pb.interior;
  if (data.camera) {
    const bool colmap = data.camera->info->convention == resection::PixelConvention::colmap;
    os << fmt(colmap ? tr("  camera model                  %s (COLMAP's pixels: the centre of "
                          "the top-left pixel at (0.5, 0.5))\n")
                     : tr("  camera model                  %s (OpenCV's pixels: the centre of "
                          "the top-left pixel at (0, 0))\n"),
              camera_text(*data.camera).c_str());
  } else if (io.distorted()) {
    os << fmt(tr("  distortion                    K1 = %.6g, K2 = %.6g, K3 = %.6g, P1 = %.6g, "
                 "P2 = %.6g, B1 = %.6g, B2 = %.6g\n"),
              io.K1, io.K2, io.K3, io.P1, io.P2, io.B1, io.B2);
  }
  if (data.pixels)
    os << fmt(tr("  pixel coordinates             image %g × %g px of %g mm; σ and rows in px\n"),
              data.pixels->width, data.pixels->height, data.pixels->pixel_size);
  int own_sigma = 0, weighted_ground = 0;
  for (std::size_t i = 0; i < pb.points.size(); ++i) {
    own_sigma += !std::isnan(pb.points[i].sigma(0)) || pb.points[i].rho != 0;
    weighted_ground += !resection::ground_fixed(pb, i);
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
    if (pb.estimate[std::size_t(j)]) estimated += std::string(" ") + data.problem.interior.name(j);
  if (!fixed.empty()) os << tr("  fixed at the approximation   ") << fixed << "\n";
  if (!estimated.empty()) os << tr("  self-calibration of          ") << estimated << "\n";
  if (!pb.check_points.empty() || !data.off_points.empty())
    os << fmt(tr("  check points                  %zu (not adjusted); points off: %zu\n"),
              pb.check_points.size(), data.off_points.size());
}

/// The distortion where it is largest in the image (corner_distortion()), in µm and pixels.
inline void print_corner_distortion(std::ostream& os, const resection::ObservationFile& data,
                                    const resection::Report<double>& r) {
  const auto c = corner_distortion(data, r.interior);
  if (!c) return;
  if (c->folds)
    os << tr(
        "  WARNING: the camera model cannot be inverted at an image corner: its distortion "
        "folds over before it (or, for a fisheye, the corner lies beyond 90°), so the model "
        "holds only over the points (add points near the corners, or estimate fewer "
        "coefficients)\n");
  if ((c->magnitude == 0 && c->folds) || c->fisheye) return;
  os << fmt(c->at_corner ? tr("  distortion at the image corner (r = %.3f mm): |Δ| = %.1f µm")
                         : tr("  distortion at the farthest point (r = %.3f mm): |Δ| = %.1f µm"),
            c->radius, 1000 * c->magnitude);
  if (data.pixels) os << fmt(tr(" = %.2f px"), c->magnitude / data.pixels->pixel_size);
  os << "\n";
}

/// A self-calibration in the camera model's own parameters: each with its a-posteriori σ̂ (px
/// for fx fy cx cy, unitless for the coefficients) or "held", then the model's line.
inline void print_camera_adjusted(std::ostream& os, const resection::ObservationFile& data,
                                  const resection::Report<double>& r, bool apriori) {
  const auto& cam = *data.camera;
  const auto m = cam.with_interior(r.interior, *data.pixels);
  const auto sd = cam.std_devs(r.parameter_index,
                               apriori ? r.parameters.covariance_apriori : r.parameters.covariance,
                               r.interior, *data.pixels);
  const auto names = resection::parameter_names(*m.info);
  const auto& e = data.problem.estimate;
  os << fmt(apriori ? tr("  as the camera model %s (± a-priori σ; px, the coefficients unitless)\n")
                    : tr("  as the camera model %s (± a-posteriori σ̂; px, the coefficients "
                         "unitless)\n"),
            m.info->name);
  for (std::size_t j = 0; j < m.params.size(); ++j) {
    const int k = cam.slot(j);  // fy = f·(fy/fx)/PS moves with either
    const bool adjusted =
        e[std::size_t(k)] || (k == resection::kAspect && e[std::size_t(resection::kF)]);
    os << fmt("    %-5s = %16.10g", names[j].c_str(), m.params[j])
       << (!adjusted           ? tr("  held")
           : std::isnan(sd[j]) ? "  ± -"
                               : fmt("  ± %.4g", sd[j]))
       << "\n";
  }
  os << fmt(tr("  as the file writes it: camera %s\n"), camera_text(m).c_str());
}

/// The adjusted interior orientation (self-calibration): each parameter with its test against
/// the value given (q.interior, when the quality was assessed), the distortion at the image's
/// corner, a warning when the unknowns approach the observations, and the correlations of all
/// parameters (the only correlation matrix then printed).
inline void print_interior(std::ostream& os, const resection::ObservationFile& data,
                           const resection::Report<double>& r,
                           const resection::Quality<double>& q) {
  const auto& pb = data.problem;
  bool any = false;
  for (bool e : pb.estimate) any = any || e;
  if (!any) return;
  // without redundancy the data cannot show their own precision: σ0²·N⁻¹, as for the pose
  const bool apriori = r.precision.redundancy == 0 && !r.relative_precision;
  os << fmt(tr("\nAdjusted interior orientation (± %s; %s)\n"),
            apriori ? tr("a-priori standard deviation σ0²·N⁻¹: without redundancy the data "
                         "cannot show their own precision")
                    : tr("a-posteriori standard deviation"),
            data.camera ? tr("f x0 y0 in mm, the camera model's fy/fx and coefficients unitless")
                        : tr("mm, mm⁻², ..."));
  if (!q.interior.empty())
    os << fmt(tr("  each tested against the value given, p₀: t = (p − p₀)/σ̂, critical value "
                 "t(%d; 1 − α/2) = %.3f (α = %g)\n"),
              r.precision.redundancy, q.interior.front().critical, q.interior.front().alpha);
  const auto v = r.interior.to_vector();
  for (int k = 0; k < resection::kNumIop; ++k) {
    if (!pb.estimate[std::size_t(k)]) continue;
    const double sd = apriori ? r.iop_std_dev_apriori(k) : r.iop_std_dev(k);
    os << fmt("  %-*s = %16.9g  ", data.camera ? 5 : 3, data.problem.interior.name(k), v(k))
       << (std::isnan(sd) ? std::string("± -         ") : fmt("± %-10.4g", sd));
    for (const auto& t : q.interior)
      if (t.parameter == k)
        os << fmt(tr("  given %-10.6g t = %8.2f  %s"), t.given, t.statistic,
                  t.significant ? tr("significant") : tr("not significant (could be held at p₀)"));
    os << "\n";
  }
  const auto& e = pb.estimate;
  if (data.camera && !data.camera->single_focal() && e[resection::kF] && !e[resection::kAspect])
    os << fmt(tr("  %-5s = %16.9g  held (`estimate f`: fx and fy scale together)\n"), "fy/fx",
              v(resection::kAspect));
  if (data.camera && data.pixels) print_camera_adjusted(os, data, r, apriori);
  print_corner_distortion(os, data, r);
  const int u = r.precision.redundancy > 0 ? int(r.parameter_index.size()) : 0;
  if (u > 0 && r.precision.redundancy < u)
    os << fmt(tr("  WARNING: the redundancy r = %d is less than the u = %d unknowns: the "
                 "self-calibration rests on few observations; add control points, at more depths "
                 "and over the whole image\n"),
              r.precision.redundancy, u);
  os << tr("\nCorrelations of all adjusted parameters\n") << "      ";
  for (int a : r.parameter_index)
    os << fmt(" %7s", resection::theta_name(a, data.problem.interior));
  os << "\n";
  for (std::size_t a = 0; a < r.parameter_index.size(); ++a) {
    os << fmt("  %-5s", resection::theta_name(r.parameter_index[a], data.problem.interior));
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
  os << tr(
      "  id                   X              Y            Z       vX      vY      vZ      σX"
      "      σY      σZ\n");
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

/// The table of the quality control: per point r, w (or τ), ∇ and the external reliability (a
/// removed point: its misclosure against the final orientation).
inline void print_point_tests(std::ostream& os, const resection::ObservationFile& data,
                              const Outcome& out) {
  const auto& sc = out.screening;
  const auto& q = sc.quality;
  const auto& r = sc.report;
  const auto& pb = data.problem;
  const char* stat = q.tau_test ? "τ" : "w";
  const bool px = data.pixels.has_value();  // ∇ and misclosures in pixels too
  os << fmt(tr("  id             r_x    r_y     %s_x     %s_y    ∇x [mm]  ∇y [mm]  ext [σ]%s%s\n"),
            stat, stat, px ? "  ∇x [px]  ∇y [px]" : "",
            out.mode == Outcome::Mode::robust ? tr("  weight") : "");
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
      const std::string in_px =
          px ? fmt(tr(" = (%.2f, %.2f) px"), data.pixels->pixel_difference(v)(0),
                   data.pixels->pixel_difference(v)(1))
             : std::string();
      row.raw(fmt(tr("  %-12s  removed: v = (%.4f, %.4f) mm%s from the final orientation%s\n"),
                  pt.id.c_str(), v(0), v(1), in_px.c_str(), weight.c_str()));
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
        .num<8, 2>(pq.external_max);
    if (px)
      row.num<9, 2>(pq.mdb(0) / data.pixels->pixel_size)
          .num<8, 2>(pq.mdb(1) / data.pixels->pixel_size);
    row.raw(weight).raw(pq.flagged ? beyond : "").end();
  }
  row.flush();
  if (out.screening.report.relative_precision)  // ∇ and ext measured with σ̂0 (quality.hpp)
    os << tr(
        "  (r: redundancy number; ∇: minimal detectable bias with σ̂0 for the unknown σ; ext: the "
        "largest effect of an undetected ∇ on a parameter, in units of its a-posteriori σ)\n");
  else
    os << tr(
        "  (r: redundancy number; ∇: minimal detectable bias; ext: the largest effect of an "
        "undetected ∇ on a parameter, in units of its a-priori σ)\n");
}

/// What the tests found: the largest statistic or the flagged points, the high correlations.
inline void print_findings(std::ostream& os, const resection::ObservationFile& data,
                           const Outcome& out) {
  const auto& q = out.screening.quality;
  const char* stat = q.tau_test ? "τ" : "w";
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
  else if (out.mode == Outcome::Mode::plain &&
           resection::systematic(out.quality_options, flagged,
                                 final_problem_of(data, out).points.size()))
    os << fmt(tr("  %zu point(s) beyond the critical value: one gross blunder spreads over every "
                 "point of a least-squares fit, and a systematic error (units, swapped columns, "
                 "f, the principal point) flags them all too; --snooping or --robust tell the "
                 "two apart\n"),
              flagged);
  else if (out.mode == Outcome::Mode::plain)
    os << fmt(tr("  %zu point(s) beyond the critical value: a blunder is likely; try --snooping or "
                 "--robust\n"),
              flagged);
  else
    os << fmt(tr("  %zu point(s) beyond the critical value\n"), flagged);
  for (const auto& f : q.high_correlations)
    os << fmt(tr("  high correlation ρ(%s, %s) = %.4f: "),
              resection::theta_name(f.i, data.problem.interior),
              resection::theta_name(f.j, data.problem.interior), f.rho)
       << comma_text(tr(f.why.c_str())) << "\n";
}

/// Whether `word` (a word of a library message, with the punctuation around it) is the id of
/// one of the image's points: "point 1.5 (line 18)" keeps its id's dot under --decimal-comma.
inline bool is_point_id(std::string_view word, const resection::ObservationFile& data) {
  while (!word.empty() && word.front() == '(') word.remove_prefix(1);
  while (!word.empty() && std::string_view(",;:)").find(word.back()) != std::string_view::npos)
    word.remove_suffix(1);
  for (const auto* list : {&data.problem.points, &data.problem.check_points, &data.off_points})
    for (const auto& p : *list)
      if (p.id == word) return true;
  return false;
}

/// A library message in the text report: in its language (tr_message()), with decimal commas
/// (comma_text()) in every word but the points' ids.
inline std::string report_message(const std::string& english,
                                  const resection::ObservationFile& data) {
  std::string s = tr_message(english);
  if (!style().decimal_comma) return s;
  std::string out;
  for (std::size_t at = 0; at < s.size();) {
    const std::size_t space = std::min(s.find(' ', at), s.size());
    const std::string word = s.substr(at, space - at);
    // only a word with a dot can change, and only then are the ids looked through
    out += word.find('.') == std::string::npos || is_point_id(word, data) ? word : comma_text(word);
    if (space < s.size()) out += ' ';
    at = space + 1;
  }
  return out;
}

/// What data snooping or robust estimation did, in a sentence: the library's (Screening::
/// message), or in Portuguese one made from the Screening's fields; an unusable end in
/// Portuguese refers to the status line, which gives its reason.
inline std::string screening_summary(const resection::ObservationFile& data, const Outcome& out) {
  const auto& sc = out.screening;
  if (!style().portuguese) return report_message(sc.message, data);
  const auto& q = sc.quality;
  if (!sc.report.usable()) return tr("stopped without an answer: see the status above");
  const std::string consensus =
      sc.from_consensus ? tr(", from the consensus of the closed-form start") : "";
  if (out.mode == Outcome::Mode::robust)
    return fmt(tr("%s weights, %d adjustments%s%s: %zu point(s) rejected; the precision is that "
                  "of a plain adjustment of the others"),
               resection::to_string(out.robust.function), sc.rounds, consensus.c_str(),
               sc.settled ? "" : tr(" (the weights did not settle)"), sc.rejected.size());
  if (sc.refused)
    return fmt(tr("%s_%s = %.2f of point %s is beyond the critical value %.2f, but with "
                  "redundancy %d a blunder cannot be located: nothing was removed; add control "
                  "points"),
               q.tau_test ? "τ" : "w", q.worst_coordinate == 0 ? "x" : "y", q.worst_statistic,
               sc.problem.points[std::size_t(q.worst_point)].id.c_str(), q.critical,
               sc.report.precision.redundancy);
  if (sc.rejected.empty() && !(q.critical > 0))
    return tr("nothing can be tested (no redundancy): nothing removed");
  if (sc.rejected.empty())
    return fmt(tr("no observation beyond the critical value %.2f: nothing removed"), q.critical);
  return fmt(tr("%zu point(s) removed%s; no observation of the final adjustment is beyond the "
                "critical value %.2f"),
             sc.rejected.size(), consensus.c_str(), q.critical);
}

/// Data snooping or robust estimation: what it did and the points it removed.
inline void print_screening(std::ostream& os, const resection::ObservationFile& data,
                            const Outcome& out) {
  const auto& sc = out.screening;
  if (out.mode == Outcome::Mode::plain) return;
  const bool snooping = out.mode == Outcome::Mode::snooping;
  os << "\n"
     << (snooping ? tr("Data snooping") : tr("Robust estimation")) << ": "
     << screening_summary(data, out) << "\n";
  for (const auto& rej : sc.rejected)
    os << fmt(snooping ? tr("  removed point %s: %s_%s = %.3f\n")
                       : tr("  rejected point %s: %s_%s = %.3f\n"),
              rej.id.c_str(),
              rej.by_consensus ? "v/σ"
              : snooping       ? (sc.quality.tau_test ? "τ" : "w")
                               : "w",
              rej.coordinate == 0 ? "x" : "y", rej.statistic)
       << (rej.by_consensus ? tr("    (against the closed-form consensus: the adjustment of all "
                                 "points failed)\n")
                            : "");
  if (out.mode == Outcome::Mode::robust)
    os << fmt(tr("  weight function %s, c = %g (in units of σ)\n"),
              resection::to_string(out.robust.function),
              out.robust.function == resection::RobustFunction::huber ? out.robust.huber_c
                                                                      : out.robust.danish_c);
}

/// The quality-control section: global test, points, flags, correlations, screening.
inline void print_quality(std::ostream& os, const resection::ObservationFile& data,
                          const Outcome& out) {
  const auto& q = out.screening.quality;
  os << tr("\nQuality control\n");
  if (out.screening.report.precision.redundancy == 0) {
    // Nothing to test, and the redundancy numbers, w, ∇ and correlations of a determined
    // problem say nothing about the data.
    os << tr(
        "  no redundancy (r = 0): the data cannot show their own precision, nor a blunder; "
        "nothing is tested\n");
    print_screening(os, data, out);
    return;
  }
  const auto& g = q.global;
  if (g.defined)
    os << fmt(tr("  global test: vᵀPv/σ0² = %.4f, χ²(%d) bounds at α = %g: [%.3f, %.3f]: %s\n"),
              g.statistic, g.dof, g.alpha, g.lower, g.upper,
              g.passed ? tr("passed") : tr("FAILED"));
  else if (g.relative)
    os << tr(
        "  global test: not made: no a-priori σ was given (`sigma`), so vᵀPv has no expected "
        "value; the observations are tested by τ, with the data's own σ̂0\n");
  else
    os << tr("  global test: no redundancy, nothing to test\n");
  os << fmt(tr("  %s-test of every observation: critical value %.3f (α0 = %g); minimal detectable "
               "bias with δ0 = %.4f (β = %g)\n"),
            q.tau_test ? tr("Pope's τ") : tr("Baarda's w"), q.critical, q.alpha0, q.delta0, q.beta);
  print_point_tests(os, data, out);
  print_findings(os, data, out);
  print_screening(os, data, out);
}

/// The status line: the library's message in English; in Portuguese the status's own words
/// (and the library's message, translated, after them when the adjustment is not usable).
inline std::string status_text(const resection::Report<double>& r,
                               const resection::ObservationFile& data) {
  if (!style().portuguese)
    return r.usable() ? report_message(r.message, data)
                      : std::string(resection::to_string(r.status)) + ": " +
                            report_message(r.message, data);
  std::string s = tr(resection::to_string(r.status));
  if (r.usable())
    return s + fmt(tr(r.iterations == 1 ? " after %d iteration" : " after %d iterations"),
                   r.iterations);
  return s + " (" + resection::to_string(r.status) + "): " + report_message(r.message, data);
}

/// The covariance of the estimate the report shows beside it [m, rad]: σ̂0²·N⁻¹; without
/// redundancy, when the data cannot show their own precision, the a-priori σ0²·N⁻¹ if σ was
/// given (none, NaN, if not).
inline const resection::Matrix6<double>& shown_covariance(const resection::Report<double>& r) {
  const auto& p = r.precision;
  return p.redundancy == 0 && !r.relative_precision ? p.covariance_apriori : p.covariance;
}

/// Heading, pitch and roll (conventions.hpp) of `e` with their standard deviations from `cov`,
/// under `title`.
inline void print_heading_pitch_roll(std::ostream& os,
                                     const resection::ExteriorOrientation<double>& e,
                                     const resection::Matrix6<double>& cov, const char* title) {
  const auto h = resection::heading_pitch_roll(e);
  const Eigen::Matrix3d C = resection::heading_pitch_roll_covariance(e, cov);
  os << title;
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

/// The warning above everything when the global test fails.
inline void print_global_warning(std::ostream& os, const Outcome& out) {
  const auto& g = out.screening.quality.global;
  if (!out.screening.quality.computed || !g.defined || g.passed) return;
  os << fmt(tr("WARNING: the global test fails: vᵀPv/σ0² = %.4f is outside [%.3f, %.3f] "
               "(χ²(%d), α = %g): %s\n\n"),
            g.statistic, g.lower, g.upper, g.dof, g.alpha,
            g.statistic > g.upper
                ? tr("the residuals are larger than σ predicts (a blunder, or σ too small)")
                : tr("the residuals are smaller than σ predicts (σ too large?)"));
}

/// The approximation the adjustment started from: where it came from, and its values.
inline void print_approximation(std::ostream& os, const resection::Report<double>& r) {
  const auto& a = r.approximation;
  using Source = resection::ApproximationSource;
  const char* source = r.approximation_source == Source::given ? tr("given")
                       : r.approximation_source == Source::closed_form
                           ? tr("closed-form start (P3P + RANSAC), none given")
                       : r.approximation_source == Source::prior
                           ? tr("the prior (none given)")
                           : tr("closed-form start, after the given one failed");
  os << fmt(tr("  approximation                 %s\n"), source);
  if (!a.to_vector().allFinite()) return;
  os << fmt("                                X0 = %.3f m, Y0 = %.3f m, Z0 = %.3f m,\n",
            a.position(0), a.position(1), a.position(2));
  os << "                                ω = " << angle_text(a.omega, 6)
     << ", φ = " << angle_text(a.phi, 6) << ", κ = " << angle_text(a.kappa, 6) << "\n";
}

/// The stopping rule of the iteration.
inline void print_stopping_rule(std::ostream& os, const resection::Problem<double>& pb,
                                const resection::Options<double>& options) {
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
}

/// The input section: camera, a-priori precision, model, points, approximation, stopping rule.
inline void print_input(std::ostream& os, const std::string& name,
                        const resection::ObservationFile& data,
                        const resection::Options<double>& options, const Outcome& out) {
  const auto& r = out.screening.report;
  const auto& pb = data.problem;
  os << tr("Input: ") << name << "\n";
  os << fmt(tr("  principal distance f          %.3f mm\n"), pb.interior.f);
  os << fmt(tr("  principal point x0, y0        %.3f mm, %.3f mm\n"), pb.interior.x0,
            pb.interior.y0);
  if (pb.sigma_given && data.pixels)  // given in px: shown in px first
    os << fmt(tr("  a-priori std dev of (x, y)    σx = %.3f px, σy = %.3f px (%.5f mm, %.5f mm; "
                 "σ0 = 1)\n"),
              pb.image_sigma(0) / data.pixels->pixel_size,
              pb.image_sigma(1) / data.pixels->pixel_size, pb.image_sigma(0), pb.image_sigma(1));
  else if (pb.sigma_given)
    os << fmt(tr("  a-priori std dev of (x, y)    σx = %.3f mm, σy = %.3f mm (σ0 = 1)\n"),
              pb.image_sigma(0), pb.image_sigma(1));
  else if (r.relative_precision)
    os << tr(
        "  a-priori std dev of (x, y)    none given: unit weights, the precision is relative\n");
  else  // every point has its own sx sy
    os << tr("  a-priori std dev of (x, y)    each point's own (sx sy columns)\n");
  print_model_input(os, data);
  os << fmt(tr("  control points                %zu"), pb.points.size());
  const std::size_t kept = final_problem_of(data, out).points.size();
  if (kept != pb.points.size())
    os << fmt(out.mode == Outcome::Mode::robust ? tr(", %zu after robust estimation")
                                                : tr(", %zu after data snooping"),
              kept);
  os << fmt(tr(" (n = %d observations, u = %d unknowns, redundancy r = %d)\n"), r.num_observations,
            r.num_parameters, r.precision.redundancy);
  print_approximation(os, r);
  print_stopping_rule(os, pb, options);
}

/// The iteration table: the corrections and vᵀPv after each.
inline void print_iterations(std::ostream& os, const resection::Report<double>& r) {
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
}

/// One adjusted angle with its standard deviation (or "(fixed)"); in degrees also in ° ′ ″.
inline void print_adjusted_angle(std::ostream& os, int i, double value, double sd, bool fixed) {
  const char* fixed_text = tr("(fixed)");
  if (style().angles != Style::Angles::deg) {
    const int ew = style().angles == Style::Angles::dms ? 17 : 14;  // width of an angle
    os << "  " << kSymbols[i] << " = " << angle_field(value, ew, 7) << angle_suffix() << "  "
       << (fixed               ? std::string(fixed_text)
           : std::isfinite(sd) ? "± " + angle_field(sd, 9, 6) + angle_suffix()
                               : std::string("± -"))
       << "\n";
    return;
  }
  const double deg = resection::rad_to_deg(value), sd_deg = resection::rad_to_deg(sd);
  if (fixed || !std::isfinite(sd))
    os << fmt("  %s = %14.7f° = %s  %s\n", kSymbols[i], deg, pad_left(dms(deg), 16).c_str(),
              fixed ? fixed_text : "± -");
  else
    os << fmt("  %s = %14.7f° = %s  ± %9.6f° = %s\n", kSymbols[i], deg,
              pad_left(dms(deg), 16).c_str(), sd_deg, dms(sd_deg, 1).c_str());
}

/// The adjusted exterior orientation with its a-posteriori standard deviations, the interior
/// parameters, the other minima found, and heading, pitch and roll.
inline void print_orientation(std::ostream& os, const resection::ObservationFile& data,
                              const resection::Report<double>& r,
                              const resection::Quality<double>& q) {
  const auto& pb = data.problem;
  const auto& p = r.precision;
  const auto& e = r.estimate;
  const double v[6] = {e.position(0), e.position(1), e.position(2), e.omega, e.phi, e.kappa};
  const bool none = p.redundancy == 0;
  const resection::Vector6<double> sd = shown_covariance(r).diagonal().cwiseSqrt();
  os << (!none ? tr("\nAdjusted exterior orientation (± a-posteriori standard deviation)\n")
         : r.relative_precision
             ? tr("\nAdjusted exterior orientation (no redundancy and no sigma: no standard "
                  "deviation can be given)\n")
             : tr("\nAdjusted exterior orientation (± a-priori standard deviation σ0²·N⁻¹: "
                  "without redundancy the data cannot show their own precision)\n"));
  for (int i = 0; i < 3; ++i)
    os << (pb.fixed[std::size_t(i)]
               ? fmt("  %s = %14.4f m          %s\n", kSymbols[i], v[i], tr("(fixed)"))
           : std::isfinite(sd(i))
               ? fmt("  %s = %14.4f m          ± %9.4f m\n", kSymbols[i], v[i], sd(i))
               : fmt("  %s = %14.4f m          ± -\n", kSymbols[i], v[i]));
  for (int i = 3; i < 6; ++i) print_adjusted_angle(os, i, v[i], sd(i), pb.fixed[std::size_t(i)]);
  print_interior(os, data, r, q);
  for (std::size_t k = 0; k < r.alternatives.size(); ++k) {
    const auto& alt = r.alternatives[k];
    os << fmt(tr("  alternative %zu: X0 = %.4f m, Y0 = %.4f m, Z0 = %.4f m, ω = %s, φ = %s, "
                 "κ = %s, vᵀPv = %.6g\n"),
              k + 1, alt.eop.position(0), alt.eop.position(1), alt.eop.position(2),
              angle_text(alt.eop.omega, 7).c_str(), angle_text(alt.eop.phi, 7).c_str(),
              angle_text(alt.eop.kappa, 7).c_str(), alt.vtpv);
  }
  // heading, pitch and roll take the ground frame as east-north-up, which COLMAP's is not
  if (!data.colmap_image_id)
    print_heading_pitch_roll(
        os, r.estimate, shown_covariance(r),
        tr("\nHeading, pitch, roll (yaw-pitch-roll z-y-x of the camera as a vehicle: forward = "
           "image +y,\n  right = image +x, down = the viewing direction; ground frame taken as "
           "east-north-up)\n"));
  print_colmap_pose(os, data, r);
}

/// Variance factor, standard deviations a posteriori and a priori, correlation matrix.
/// A variance factor with 6 decimals, or 6 significant digits when it is far from 1 (σ in a unit
/// a million times too large or small): never hundreds of digits.
inline std::string variance_number(double v) {
  return fmt(std::abs(v) >= 1e-4 && std::abs(v) < 1e6 ? "%.6f" : "%.6g", v);
}

inline void print_precision(std::ostream& os, const resection::Report<double>& r) {
  const auto& p = r.precision;
  os << tr("\nVariance factor\n");
  os << fmt(tr("  vᵀPv = %s, redundancy r = n − u = %d\n"), variance_number(p.vtpv).c_str(),
            p.redundancy);
  if (p.redundancy > 0)
    os << fmt(tr("  σ̂0² = vᵀPv / r = %s (σ̂0 = %s)\n"), variance_number(p.sigma0_squared).c_str(),
              variance_number(std::sqrt(p.sigma0_squared)).c_str());
  else
    os << tr("  σ̂0² undefined: no redundancy\n");

  os << tr("\nStandard deviations\n");
  os << tr("              a posteriori (σ̂0²·N⁻¹)    a priori (σ0²·N⁻¹, σ0 = 1)\n");
  // A standard deviation, or `-` where there is none (no redundancy).
  auto field = [](double sd, bool angle) {
    if (!std::isfinite(sd)) return pad_left("-", 17);
    return angle ? angle_field(sd, 17, 6) : fmt("%17.6f", sd);
  };
  for (int i = 0; i < 6; ++i) {
    const bool angle = i >= 3;
    os << "  " << kSymbols[i] << " [" << (angle ? angle_unit() : "m") << "]"
       << (!angle || style().angles == Style::Angles::deg ? "   " : " ")
       << field(p.std_dev(i), angle) << "            " << field(p.std_dev_apriori(i), angle)
       << "\n";
  }
  if (r.relative_precision)
    os << tr("  (no sigma given: the a-priori column assumes σ = 1 mm and is not meaningful)\n");

  // with a self-calibration the correlations of all parameters are printed instead
  for (const int a : r.parameter_index)
    if (a >= resection::kNumEop) return;
  os << tr("\nCorrelation matrix\n") << "        X0       Y0       Z0       ω        φ        κ\n";
  for (int i = 0; i < 6; ++i) {
    os << "  " << kSymbols[i];
    for (int j = 0; j < 6; ++j) os << fmt(" %8.4f", p.correlation(i, j));
    os << "\n";
  }
}

/// The residuals v = F(Xa) − Lb and the adjusted photo coordinates of the final adjustment's
/// points [mm], and v in pixels when the input is in pixels.
inline void print_residuals(std::ostream& os, const resection::ObservationFile& data,
                            const Outcome& out) {
  const auto& r = out.screening.report;
  const auto& final_problem = final_problem_of(data, out);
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
}

/// The whole text report of one input.
inline void print_text_report(std::ostream& os, const std::string& name,
                              const resection::ObservationFile& data,
                              const resection::Options<double>& options, const Outcome& out) {
  const auto& r = out.screening.report;
  os << "resect " << resection::version_string
     << tr(" - space resection by the parametric method (Gauss-Markov, La = F(Xa))\n\n");
  print_global_warning(os, out);
  print_input(os, name, data, options, out);
  print_iterations(os, r);
  os << tr("\nStatus: ") << status_text(r, data) << "\n";
  for (const auto& note : r.notes) os << tr("Note: ") << report_message(note, data) << "\n";
  if (!r.usable()) {
    if (out.mode != Outcome::Mode::plain) os << report_message(out.screening.message, data) << "\n";
    if (!r.has_estimate()) return;
    // Converged, but not to an answer: its numbers show why (the ± of a weak geometry, the
    // camera's place), under a heading that says not to use them.
    os << tr(
        "\nNOT USABLE (see the status): the converged estimate, shown to explain the "
        "status, not to be used\n");
    print_orientation(os, data, r, out.screening.quality);
    print_precision(os, r);
    if (r.residuals.size() == final_problem_of(data, out).points.size())
      print_residuals(os, data, out);
    return;
  }
  print_orientation(os, data, r, out.screening.quality);
  print_precision(os, r);
  print_residuals(os, data, out);
  print_ground_points(os, data, out);
  print_check_points(os, data, r);
  print_priors(os, data, out);
  print_quality(os, data, out);
}

}  // namespace resect
