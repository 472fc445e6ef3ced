#pragma once
/// \file impl/outliers_inl.hpp
/// The definitions of outliers.hpp: data snooping, and robust estimation with its rejections
/// and re-admissions, each ending with a plain adjustment of the points kept.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "../collinearity.hpp"
#include "../detail/format.hpp"
#include "../outliers.hpp"
#include "../quality.hpp"
#include "../solve.hpp"
#include "../statistics.hpp"
#include "quality_inl.hpp"
#include "solve_inl.hpp"

namespace resection {
namespace detail {

/// The problem with only the points `keep` (indices into problem.points), weights back to 1.
template <typename Scalar>
Problem<Scalar> subproblem(const Problem<Scalar>& problem, const std::vector<std::size_t>& keep) {
  Problem<Scalar> p = problem;
  p.points.clear();
  for (const std::size_t i : keep) {
    p.points.push_back(problem.points[i]);
    p.points.back().weight = Scalar(1);
  }
  return p;
}

inline const char* coordinate_name(int k) {
  return k == 0 ? "x" : "y";
}

/// solve() from *approximation, or from the closed-form start when it is null.
template <typename Scalar>
Report<Scalar> solve_from(const Problem<Scalar>& problem,
                          const ExteriorOrientation<Scalar>* approximation,
                          const Options<Scalar>& options) {
  if (approximation != nullptr) return solve(problem, *approximation, options);
  if constexpr (std::is_floating_point<Scalar>::value) {
    return solve(problem, options);
  } else {
    Report<Scalar> r;
    r.status = Status::invalid_input;
    r.message = "an approximation is needed for this scalar type";
    return r;
  }
}

/// s.report becomes the adjustment of `s.problem` from *approximation (or the closed-form start
/// when null), and s.rounds counts it. After the first round the report keeps the first round's
/// approximation and approximation_source: a screening reports where it started, not the
/// previous round's estimate it went on from.
template <typename Scalar>
void next_round(Screening<Scalar>& s, const ExteriorOrientation<Scalar>* approximation,
                const Options<Scalar>& options) {
  const bool first = s.rounds == 0;
  const ExteriorOrientation<Scalar> start = s.report.approximation;
  const ApproximationSource source = s.report.approximation_source;
  s.report = solve_from(s.problem, approximation, options);
  ++s.rounds;
  if (first) return;
  s.report.approximation = start;
  s.report.approximation_source = source;
}

/// Adjusts and assesses `s.problem`, from *approximation (or the closed-form start when null);
/// false when unusable.
template <typename Scalar>
bool adjust(Screening<Scalar>& s, const ExteriorOrientation<Scalar>* approximation,
            const Options<Scalar>& options, const QualityOptions<Scalar>& qoptions) {
  Options<Scalar> o = options;
  o.store_residuals = true;
  next_round(s, approximation, o);
  s.quality = assess(s.problem, s.report, qoptions);
  return s.report.usable();
}

/// The message of data snooping once it has stopped.
template <typename Scalar>
std::string snooping_message(const Screening<Scalar>& s) {
  if (!s.report.usable())
    return "the adjustment failed after removing " + std::to_string(s.rejected.size()) +
           " point(s): " + s.report.message;
  if (s.rejected.empty() && !(s.quality.critical > 0))  // no critical value: r = 0 without σ
    return "nothing can be tested (no redundancy): nothing removed";
  if (s.rejected.empty())
    return "no observation beyond the critical value " +
           format_number(double(s.quality.critical), "%.2f") + ": nothing removed";
  return "removed " + std::to_string(s.rejected.size()) +
         " point(s); no observation of the final adjustment is beyond the critical value " +
         format_number(double(s.quality.critical), "%.2f");
}

/// Stops the screening `s` with Status::screening_failed and the message `why` + `advice`.
template <typename Scalar>
Screening<Scalar>& screening_failed(Screening<Scalar>& s, const std::string& why,
                                    const char* advice) {
  s.report.status = Status::screening_failed;
  s.report.message = why + ": " + advice;
  s.quality = Quality<Scalar>();  // of an adjustment that is no answer: not computed
  s.message = s.report.message;
  return s;
}

/// Whether the photo coordinates of `problem` have unit weights: no `sigma`, and not every point
/// with its own σ (Report::relative_precision).
template <typename Scalar>
bool unit_weights(const Problem<Scalar>& problem) {
  if (problem.sigma_given) return false;
  for (const auto& p : problem.points)
    if (std::isnan(p.sigma(0))) return true;
  return false;
}

/// Without an a-priori σ (unit weights: σ = 1 mm is implied, not given) the closed-form start's
/// inliers are the points within inlier_threshold·1 mm of its best pose, a threshold that says
/// nothing about the data: the consensus then takes the data's own scale instead, the inliers of
/// the best pose being the points within inlier_threshold·σ̂ of it, σ̂ = 1.4826·median |v| over
/// the coordinates of the points outside its triple (the MAD, which the blunders do not move;
/// the triple fits exactly), at least min_threshold_mm·f/150, and in front of the camera; with
/// fewer than 8 points outside the triple the scale is not judged.
inline void rescale_consensus(const Problem<double>& problem, ClosedFormResult& cf) {
  if (!unit_weights(problem)) return;
  const ClosedFormOptions defaults;
  const Collinearity<double> cam(cf.best.pose, problem.interior);
  std::vector<double> v, a;
  for (std::size_t i = 0; i < problem.points.size(); ++i) {
    const auto& p = problem.points[i];
    const Vector2<double> r = cam(p.ground) - p.image;
    const bool in_front = cam.image_frame(p.ground)(2) < 0;
    v.push_back(in_front ? r.norm() : std::numeric_limits<double>::infinity());
    if (std::find(cf.best.triple.begin(), cf.best.triple.end(), i) == cf.best.triple.end())
      a.push_back(std::abs(r(0))), a.push_back(std::abs(r(1)));
  }
  if (a.size() < 16) return;  // fewer than 8 points to judge the scale by: keep the 5 mm
  std::nth_element(a.begin(), a.begin() + std::ptrdiff_t(a.size() / 2), a.end());
  const double threshold = std::max(defaults.inlier_threshold * 1.4826 * a[a.size() / 2],
                                    defaults.min_threshold_mm * problem.interior.f / 150.0);
  for (std::size_t i = 0; i < v.size(); ++i) cf.inlier[i] = v[i] <= threshold;
}

/// The closed-form start whose consensus judges the data (closed_form.hpp, RANSAC: the inliers of
/// its best three-point pose; without an a-priori σ on the data's own scale,
/// rescale_consensus()), or nothing when there is none to judge by: no pose found, another
/// scalar type than double (the start is computed in double), or self-calibration (the start
/// sees only the approximate interior orientation, so its consensus would measure that).
template <typename Scalar>
std::optional<ClosedFormResult> consensus_start(const Problem<Scalar>& problem) {
  if constexpr (!std::is_same<Scalar, double>::value) {
    return std::nullopt;
  } else {
    if (std::find(problem.estimate.begin(), problem.estimate.end(), true) != problem.estimate.end())
      return std::nullopt;
    ClosedFormResult cf = closed_form_start(problem);
    if (!cf.ok) return std::nullopt;
    rescale_consensus(problem, cf);
    return cf;
  }
}

/// The consensus of the closed-form start of one problem (consensus_start()), computed when it
/// is first asked for and then kept: a screening asks for it up to three times (is the first
/// fit dragged? which points are outside? how many agree?), each a RANSAC over the triples.
/// It keeps a reference to the problem, which must outlive it.
template <typename Scalar>
class Consensus {
 public:
  explicit Consensus(const Problem<Scalar>& problem) : problem_(problem) {}
  const Problem<Scalar>& problem() const { return problem_; }
  /// The closed-form start, or nothing (consensus_start()).
  const std::optional<ClosedFormResult>& start() const {
    if (!done_) cf_ = consensus_start(problem_), done_ = true;
    return cf_;
  }

 private:
  const Problem<Scalar>& problem_;
  mutable bool done_ = false;
  mutable std::optional<ClosedFormResult> cf_;
};

/// How many points agree with the consensus of the closed-form start (consensus_start()), or n
/// when there is none. Unlike the flags of a least-squares adjustment, which one gross blunder
/// spreads over every point, the consensus of minimal subsets tells a few blunders (most points
/// agree) from a systematic error (no pose fits most of them).
template <typename Scalar>
std::size_t consensus(const Consensus<Scalar>& c) {
  const auto& cf = c.start();
  if (!cf) return c.problem().points.size();
  return std::size_t(std::count(cf->inlier.begin(), cf->inlier.end(), true));
}

/// Whether screening may go on with `removed` points removed so far and `agree` points of n in
/// the consensus; otherwise s is marked screening_failed (see
/// QualityOptions::max_removed_share and systematic_share). `what`: "data snooping" or
/// "robust estimation".
template <typename Scalar>
bool within_screening_limits(Screening<Scalar>& s, const QualityOptions<Scalar>& q, std::size_t n,
                             std::size_t agree, std::size_t removed, const char* what) {
  if (systematic(q, n - agree, n)) {
    screening_failed(s,
                     std::string(what) + " stopped: the best pose from three points agrees with " +
                         std::to_string(agree) + " of " + std::to_string(n) +
                         " points only (the consensus of the closed-form start)",
                     kSystematicAdvice);
    return false;
  }
  const std::size_t most = max_removed(q, n);
  if (removed > most) {
    screening_failed(
        s,
        std::string(what) + " stopped: it would remove " + std::to_string(removed) + " of " +
            std::to_string(n) + " points, more than the " + std::to_string(most) +
            " it may (max_removed_share " + format_number(double(q.max_removed_share), "%g") + ")",
        "so many points that do not fit are more than blunders usually are: a systematic "
        "error, the wrong minimum, or more blunders than screening can safely remove — check "
        "the units, swapped columns (E and N, x and y), f, the principal point and the point "
        "identification (--max-removed-share allows more)");
    return false;
  }
  return true;
}

/// σx, σy of point i of a problem (its own, or the problem's).
template <typename Scalar>
Vector2<Scalar> point_sigma(const Problem<Scalar>& problem, std::size_t i) {
  return image_covariance(problem, i).diagonal().cwiseSqrt();
}

/// Σ|v|² over the points flagged in `inlier`, at `pose` [mm²].
template <typename Scalar>
Scalar sum_squared_residual(const Problem<Scalar>& problem, const std::vector<bool>& inlier,
                            const ExteriorOrientation<Scalar>& pose) {
  const Collinearity<Scalar> cam(pose, problem.interior);
  Scalar sum(0);
  for (std::size_t i = 0; i < problem.points.size(); ++i)
    if (inlier[i]) sum += (cam(problem.points[i].ground) - problem.points[i].image).squaredNorm();
  return sum;
}

/// What the closed-form consensus says of an adjustment `report` of all points: how many points
/// it keeps (`known` false when there is no consensus), and whether the adjustment was dragged
/// away by the others: the points it keeps fit the adjustment with an RMS residual more than
/// kDraggedFactor times the one of their own adjustment (from the consensus pose; each taken
/// with its redundancy: Σv²/2k at the adjustment, Σv²/(2k − 6) in their own fit). A
/// gross blunder pulls a least-squares fit away from every point, so that no test of its
/// residuals may find it; an error common to all points (σ too small, a systematic error)
/// spoils both fits alike.
inline constexpr double kDraggedFactor = 3;
struct ConsensusView {
  bool known = false;        ///< there is a consensus (consensus_start())
  std::size_t agree = 0;     ///< the points it keeps
  std::vector<bool> inlier;  ///< per point, kept
  bool dragged = false;      ///< the adjustment was dragged away by the others
};

template <typename Scalar>
ConsensusView consensus_view(const Consensus<Scalar>& c, const Report<Scalar>& report) {
  const Problem<Scalar>& problem = c.problem();
  ConsensusView view;
  const auto& cf = c.start();
  if (!cf) return view;
  view.known = true;
  view.inlier = cf->inlier;
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < view.inlier.size(); ++i)
    if (view.inlier[i]) keep.push_back(i);
  view.agree = keep.size();
  if (keep.size() == problem.points.size() || keep.size() < 4 || !report.has_estimate())
    return view;
  Options<Scalar> o;
  o.store_residuals = false;
  o.store_history = false;
  const Report<Scalar> own =
      solve(subproblem(problem, keep), cf->best.pose.template cast<Scalar>(), o);
  if (!own.usable()) return view;
  // The scale of the inliers' residuals: in their own fit Σv²/(2k − u), u = 6 unknowns; at the
  // adjustment of all points, which was not fitted to them alone, Σv²/(2k).
  const Scalar k2 = Scalar(2 * keep.size());
  const Scalar own_scale = sum_squared_residual(problem, view.inlier, own.estimate) / (k2 - 6);
  const Scalar all_scale = sum_squared_residual(problem, view.inlier, report.estimate) / k2;
  using std::sqrt;
  view.dragged = sqrt(all_scale) > Scalar(kDraggedFactor) * sqrt(own_scale) &&
                 sqrt(all_scale) > Scalar(1e-9) * problem.interior.f;
  return view;
}

/// Without an a-priori σ (with one, poor_fit() judges the fit): whether the first adjustment of
/// all points was dragged away by points the closed-form consensus rejects (consensus_view()).
template <typename Scalar>
bool dragged_by_outliers(const Consensus<Scalar>& c, const Report<Scalar>& report) {
  return report.usable() && report.relative_precision && consensus_view(c, report).dragged;
}

/// Without an a-priori σ: the scale of the photo residuals [mm], σ̂0 times the σ of the unit
/// weights (1 mm, or 1 px of an `image`: Problem::image_sigma); 0 with σ or without redundancy.
template <typename Scalar>
Scalar residual_scale(const Problem<Scalar>& problem, const Report<Scalar>& report) {
  using std::sqrt;
  if (!report.usable() || !report.relative_precision || report.precision.redundancy <= 0)
    return Scalar(0);
  return sqrt(report.precision.sigma0_squared) * problem.image_sigma.maxCoeff();
}

/// Without an a-priori σ: residual_scale() as a share of the photo's extent (the largest
/// distance of a control point from the principal point); 0 with σ, without redundancy or
/// extent.
template <typename Scalar>
Scalar relative_sigma0(const Problem<Scalar>& problem, const Report<Scalar>& report) {
  const Scalar scale = residual_scale(problem, report);
  if (!(scale > Scalar(0))) return Scalar(0);  // with σ: no pass over the points
  const Vector2<Scalar> pp(problem.interior.x0, problem.interior.y0);
  Scalar extent(0);
  for (const auto& p : problem.points) extent = std::max<Scalar>(extent, (p.image - pp).norm());
  return extent > Scalar(0) ? scale / extent : Scalar(0);
}

/// Without an a-priori σ: a fit worse than any photo is measured (Options::max_relative_sigma0).
template <typename Scalar>
bool implausibly_coarse(const Problem<Scalar>& problem, const Options<Scalar>& options,
                        const Report<Scalar>& report) {
  return relative_sigma0(problem, report) > options.max_relative_sigma0;
}

/// What implausibly_coarse() found, in a phrase.
template <typename Scalar>
std::string coarse_fit_text(const Problem<Scalar>& problem, const Report<Scalar>& report) {
  const double share = double(relative_sigma0(problem, report));
  const double scale = double(residual_scale(problem, report));
  return "the photo residuals' scale (no σ given: σ̂0 of the unit weights) " +
         format_number(scale, "%.3g") + " mm is " + format_number(100 * share, "%.2g") +
         " % of the photo's extent (" + format_number(scale / share, "%.4g") +
         " mm from the principal point to the farthest point): no photo is measured that "
         "poorly";
}

/// A usable first adjustment of all points whose fit the blunders spoilt: far worse than σ says
/// (poor_fit(), with an a-priori σ), or without one dragged away by the points the consensus
/// rejects (dragged_by_outliers()).
template <typename Scalar>
bool fit_spoilt(const Consensus<Scalar>& c, const Options<Scalar>& options,
                const Report<Scalar>& report) {
  return (!report.relative_precision && poor_fit(options, report)) ||
         implausibly_coarse(c.problem(), options, report) || dragged_by_outliers(c, report);
}

/// After a failed or spoilt first adjustment: the points that disagree with the closed-form
/// consensus (at most max_removed of them) removed into s.rejected, and *start set to the
/// consensus pose; false when there is no consensus to go by (consensus_start()), no point
/// outside it, or too many.
template <typename Scalar>
bool remove_consensus_outliers(const Consensus<Scalar>& c, const QualityOptions<Scalar>& q,
                               Screening<Scalar>& s, ExteriorOrientation<Scalar>* start) {
  using std::abs;
  const Problem<Scalar>& problem = c.problem();
  const auto& cf = c.start();
  if (!cf) return false;
  const std::size_t n = problem.points.size();
  std::vector<std::size_t> keep, out;
  for (std::size_t i = 0; i < n; ++i) (cf->inlier[i] ? keep : out).push_back(i);
  if (out.empty() || out.size() > max_removed(q, n)) return false;
  const ExteriorOrientation<Scalar> pose = cf->best.pose.template cast<Scalar>();
  const Collinearity<Scalar> cam(pose, problem.interior);
  for (const std::size_t i : out) {
    const auto& p = problem.points[i];
    const Vector2<Scalar> u = (cam(p.ground) - p.image).cwiseQuotient(point_sigma(problem, i));
    Rejection<Scalar> rej;
    rej.index = i;
    rej.id = p.id;
    rej.coordinate = abs(u(1)) > abs(u(0)) ? 1 : 0;
    rej.statistic = u(rej.coordinate);
    rej.by_consensus = true;
    s.rejected.push_back(rej);
    s.weights[i] = Scalar(0);
  }
  s.kept = keep;
  s.problem = subproblem(problem, s.kept);
  *start = pose;
  s.from_consensus = true;
  return true;
}

template <typename Scalar>
Screening<Scalar> data_snooping(const Problem<Scalar>& problem,
                                const ExteriorOrientation<Scalar>* approximation,
                                const Options<Scalar>& options,
                                const QualityOptions<Scalar>& qoptions) {
  Screening<Scalar> s;
  for (std::size_t i = 0; i < problem.points.size(); ++i) s.kept.push_back(i);
  s.weights.assign(problem.points.size(), Scalar(1));
  s.problem = subproblem(problem, s.kept);
  ExteriorOrientation<Scalar> previous;
  const ExteriorOrientation<Scalar>* start = approximation;
  const std::size_t n = problem.points.size();
  std::size_t agree = n;
  const Consensus<Scalar> c(problem);
  for (bool restarted = false;; restarted = true) {
    bool restart = false;
    while (adjust(s, start, options, qoptions)) {
      // The first adjustment of all points fits far worse than σ says or was dragged away:
      // start again from the consensus (below), before removing anything, when it leaves out
      // few enough points; more than the limits allow, and snooping stops.
      if (!restarted && s.rounds == 1 && fit_spoilt(c, options, s.report)) {
        if ((restart = remove_consensus_outliers(c, qoptions, s, &previous))) break;
        agree = consensus(c);
        if (!within_screening_limits(s, qoptions, n, agree, n - agree, "data snooping")) return s;
      }
      const auto& q = s.quality;
      const std::size_t worst = std::size_t(q.worst_point);
      // the worst point is flagged when its statistic is beyond the critical value
      if (q.worst_point < 0 || !(std::fabs(q.worst_statistic) > q.critical)) break;
      const int r = s.report.precision.redundancy;
      const auto& pt = s.problem.points[worst];
      if (r - 2 < 1) {
        s.refused = true;
        s.message = describe_point(pt) + " has " + (q.tau_test ? "tau" : "w") + "_" +
                    coordinate_name(q.worst_coordinate) + " = " +
                    format_number(double(q.worst_statistic), "%.2f") + " beyond " +
                    format_number(double(q.critical), "%.2f") + ", but with redundancy " +
                    std::to_string(r) +
                    " a blunder cannot be located (removing a point would leave " +
                    std::to_string(r - 2) + "): nothing was removed; add control points";
        return s;
      }
      if (s.rounds == 1) agree = consensus(c);  // once, at the first flagged point
      if (!within_screening_limits(s, qoptions, n, agree, s.rejected.size() + 1, "data snooping"))
        return s;
      Rejection<Scalar> rej;
      rej.index = s.kept[worst];
      rej.id = pt.id;
      rej.coordinate = q.worst_coordinate;
      rej.statistic = q.worst_statistic;
      s.rejected.push_back(rej);
      s.weights[rej.index] = Scalar(0);
      s.kept.erase(s.kept.begin() + std::ptrdiff_t(worst));
      s.problem = subproblem(problem, s.kept);
      previous = s.report.estimate;
      start = &previous;
    }
    // The first adjustment of all points failed: once, start again from the consensus.
    restart = restart || (!restarted && s.rounds == 1 && !s.report.usable() &&
                          remove_consensus_outliers(c, qoptions, s, &previous));
    if (!restart) break;
    start = &previous;
  }
  s.message = snooping_message(s);
  return s;
}

/// u_i of an adjustment of `problem`: the point's larger |v|/σ, and (when not null) its
/// coordinate.
template <typename Scalar>
Scalar standardised(const Problem<Scalar>& problem, const Report<Scalar>& report, std::size_t i,
                    int* coordinate) {
  const Vector2<Scalar> u = report.residuals[i].cwiseAbs().cwiseQuotient(point_sigma(problem, i));
  if (coordinate != nullptr) *coordinate = u(1) > u(0) ? 1 : 0;
  return u.maxCoeff();
}

/// The state of robust estimation between its steps.
template <typename Scalar>
struct RobustRun {
  Screening<Scalar>& s;
  const Consensus<Scalar>& consensus;  ///< of the input problem (s.problem's points, weights 1)
  Options<Scalar> options;             // with store_residuals
  ExteriorOrientation<Scalar> previous;
  const ExteriorOrientation<Scalar>* start;
  const char* restart = nullptr;  // why the IRLS restarted from the consensus, or null

  /// One weighted adjustment of s.problem; the next one starts from its estimate.
  bool weighted() {
    next_round(s, start, options);
    if (s.report.usable()) {
      previous = s.report.estimate;
      start = &previous;
    }
    return s.report.usable();
  }
};

/// Without an a-priori σ the fewest points whose median residual is taken as their scale.
inline constexpr std::size_t kMinRobustScalePoints = 8;

/// Without an a-priori σ (unit weights) the residuals have no scale to be standardised by:
/// after the first, unweighted adjustment the photo σ of the robust run becomes the robust
/// estimate σ̂ = 1.4826·median |v| over all coordinates (the median absolute deviation, which
/// one blunder in many does not move), and stays fixed through the reweighting.
template <typename Scalar>
void robust_scale(Screening<Scalar>& s, const std::vector<Vector2<Scalar>>& residuals) {
  using std::abs;
  if (!s.report.relative_precision) return;
  std::vector<Scalar> a;
  a.reserve(2 * residuals.size());
  for (const auto& v : residuals) a.push_back(abs(v(0))), a.push_back(abs(v(1)));
  if (a.size() < 2 * kMinRobustScalePoints) return;  // refused by robust_adjustment()
  std::nth_element(a.begin(), a.begin() + std::ptrdiff_t(a.size() / 2), a.end());
  const Scalar mad = Scalar(1.4826) * a[a.size() / 2];
  if (mad > Scalar(0)) s.problem.image_sigma.setConstant(mad);
}

/// When the adjustment of all points failed, or fits far worse than its σ says (poor_fit()),
/// one gross blunder may have pulled it away from every point: the IRLS then starts from the
/// consensus of the closed-form start instead (consensus_start(), MSAC over three-point poses),
/// with its pose as the approximation and the weights ψ(u) of the residuals there (without an
/// a-priori σ, standardised by their MAD as in robust_scale()). False when there is no consensus.
template <typename Scalar>
bool start_from_consensus(const RobustOptions<Scalar>& robust, RobustRun<Scalar>& run,
                          const char* why) {
  auto& s = run.s;
  const auto& cf = run.consensus.start();
  if (!cf) return false;
  run.previous = cf->best.pose.template cast<Scalar>();
  run.start = &run.previous;
  run.restart = why;
  s.from_consensus = true;
  const Collinearity<Scalar> cam(run.previous, s.problem.interior);
  std::vector<Vector2<Scalar>> v;
  v.reserve(s.problem.points.size());
  for (const auto& p : s.problem.points) v.push_back(cam(p.ground) - p.image);
  robust_scale(s, v);
  for (std::size_t i = 0; i < v.size(); ++i)
    s.problem.points[i].weight = robust_weight(
        robust, Scalar(v[i].cwiseAbs().cwiseQuotient(point_sigma(s.problem, i)).maxCoeff()));
  return true;
}

/// IRLS: weighted adjustments, each followed by new weights ψ(u_i), until the weights change
/// by at most weight_tolerance (*converged) or max_iterations; false when one failed.
template <typename Scalar>
bool reweight(RobustRun<Scalar>& run, const RobustOptions<Scalar>& robust, bool* converged) {
  using std::abs;
  using std::fmax;
  auto& s = run.s;
  *converged = false;
  while (s.rounds < robust.max_iterations) {
    const bool first = s.rounds == 0;
    const bool usable = run.weighted();
    if (first && !usable && start_from_consensus(robust, run, "failed")) continue;
    if (first && !s.report.relative_precision && poor_fit(run.options, s.report) &&
        start_from_consensus(robust, run, "fit far worse than its sigma says"))
      continue;
    if (first && dragged_by_outliers(run.consensus, s.report) &&
        start_from_consensus(robust, run, "was dragged away by the points the consensus rejects"))
      continue;
    if (!usable) return false;
    if (first) robust_scale(s, s.report.residuals);
    Scalar change(0);
    for (std::size_t i = 0; i < s.problem.points.size(); ++i) {
      const Scalar p = robust_weight(robust, standardised(s.problem, s.report, i, nullptr));
      change = fmax(change, abs(p - s.problem.points[i].weight));
      s.problem.points[i].weight = p;
    }
    if (change <= robust.weight_tolerance) {
      *converged = true;
      return true;
    }
  }
  return true;
}

/// The statistic that rejects a point after the IRLS: of each coordinate k of point i in the
/// last weighted adjustment, w_k = v_k / (σ_k·√r_k) with the unweighted σ_k and r_k its
/// redundancy number there (PointAssessor: r = p·qvv with the final weight), the larger one
/// (its coordinate into *coordinate). For a point of weight 1 this is Baarda's w of the plain
/// adjustment the result is tested by; a downweighted point's r tends to 1 and w to v/σ. An
/// observation controlled by nothing (r ≈ 0) is not tested.
template <typename Scalar>
Scalar rejection_statistic(const Screening<Scalar>& s, const PointAssessor<Scalar>& assessor,
                           std::size_t i, int* coordinate) {
  using std::abs;
  using std::sqrt;
  const Vector2<Scalar> r = assessor.tests(i).redundancy;
  const Vector2<Scalar> sigma = point_sigma(s.problem, i);
  Vector2<Scalar> w = Vector2<Scalar>::Zero();
  for (int k = 0; k < 2; ++k)
    if (r(k) > Scalar(1.5e-8)) w(k) = s.report.residuals[i](k) / (sigma(k) * sqrt(r(k)));
  *coordinate = abs(w(1)) > abs(w(0)) ? 1 : 0;
  return w(*coordinate);
}

/// The points of the last weighted adjustment whose rejection_statistic() exceeds `critical`:
/// into s.rejected (the others' indices are returned), with the final weights into s.weights.
template <typename Scalar>
std::vector<std::size_t> reject(const Problem<Scalar>& problem, Screening<Scalar>& s,
                                Scalar critical) {
  using std::abs;
  const std::size_t n = problem.points.size();
  s.weights.resize(n);
  const PointAssessor<Scalar> assessor(s.problem, s.report);
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < n; ++i) {
    s.weights[i] = s.problem.points[i].weight;
    int k = 0;
    const Scalar w = assessor.valid() ? rejection_statistic(s, assessor, i, &k) : Scalar(0);
    if (abs(w) > critical) {
      Rejection<Scalar> rej;
      rej.index = i;
      rej.id = problem.points[i].id;
      rej.coordinate = k;
      rej.statistic = w;
      s.rejected.push_back(rej);
    } else {
      keep.push_back(i);
    }
  }
  return keep;
}

/// The misclosure v = F(θ̂, X) − x [mm] of point i of `problem`, not in the adjustment
/// `report`, and its variance diag(Σ + B·Q·Bᵀ) [mm²] (·σ̂0² without an a-priori σ: the
/// adjustment's own scale): B = ∂F/∂θ of the adjusted parameters, from the general model's
/// Jacobian, and Q = N⁻¹ of all of them, so that a self-calibration's interior parameters and
/// their correlations with the pose count (the pose's 6×6 block alone overstates the variance
/// many times over).
template <typename Scalar>
Vector2<Scalar> misclosure(const Problem<Scalar>& problem, const Report<Scalar>& report,
                           std::size_t i, Vector2<Scalar>* variance) {
  using Model = GeneralModel<Scalar>;
  const auto& pt = problem.points[i];
  VectorTheta<Scalar> theta;
  theta << report.estimate.to_vector(), report.interior.to_vector();
  theta.template head<3>() -= pt.ground;  // reduced to the point itself: no digits lost
  typename Model::Jacobian J;
  Vector2<Scalar> F;
  Model::project(report.interior, theta, Vector3<Scalar>::Zero(), F, &J);
  const auto& idx = report.parameter_index;
  const auto& Q = report.parameters.covariance_apriori;
  Eigen::Matrix<Scalar, 2, Eigen::Dynamic, 0, 2, kNumTheta> B(2, Eigen::Index(idx.size()));
  for (std::size_t a = 0; a < idx.size(); ++a) B.col(Eigen::Index(a)) = J.col(idx[a]);
  const Scalar scale2 = report.relative_precision ? report.precision.sigma0_squared : Scalar(1);
  *variance =
      (image_covariance(problem, i).diagonal() + (B * Q * B.transpose()).diagonal()) * scale2;
  return F - pt.image;
}

/// Re-admission: a rejected point whose misclosure against the plain adjustment s.report is
/// within `critical`, tested as a check point (v/√(σ² + (B·Q·Bᵀ)_kk), misclosure()), was only
/// pulled out by the blunders' influence on the weighted solution: it goes back into `keep`.
/// True when any did.
template <typename Scalar>
bool readmit(const Problem<Scalar>& problem, Screening<Scalar>& s, Scalar critical,
             std::vector<std::size_t>& keep) {
  std::vector<Rejection<Scalar>> still;
  for (const auto& rej : s.rejected) {
    Vector2<Scalar> var;
    const Vector2<Scalar> v = misclosure(problem, s.report, rej.index, &var);
    const Scalar u = v.cwiseAbs().cwiseQuotient(var.cwiseSqrt()).maxCoeff();
    if (u <= critical)
      keep.push_back(rej.index);
    else
      still.push_back(rej);
  }
  if (still.size() == s.rejected.size()) return false;
  std::sort(keep.begin(), keep.end());
  s.rejected = still;
  return true;
}

template <typename Scalar>
Screening<Scalar> robust_adjustment(const Problem<Scalar>& problem,
                                    const ExteriorOrientation<Scalar>* approximation,
                                    const Options<Scalar>& options,
                                    const QualityOptions<Scalar>& qoptions,
                                    const RobustOptions<Scalar>& robust) {
  Screening<Scalar> s;
  for (std::size_t i = 0; i < problem.points.size(); ++i) s.kept.push_back(i);
  s.problem = subproblem(problem, s.kept);  // weights 1
  const Consensus<Scalar> c(problem);
  RobustRun<Scalar> run{s, c, options, ExteriorOrientation<Scalar>(), approximation};
  run.options.store_residuals = true;
  const std::size_t n = problem.points.size();
  if (unit_weights(problem) && n < kMinRobustScalePoints) {
    adjust(s, approximation, options, qoptions);  // the plain adjustment, to be shown
    return screening_failed(
        s,
        "robust estimation without an a-priori σ takes the scale of the residuals from their "
        "median (robust_scale()), which needs at least " +
            std::to_string(kMinRobustScalePoints) + " points; there are " + std::to_string(n),
        "give `sigma` (the measurements' standard deviation), or use data snooping "
        "(--snooping), which tests by Pope's τ with the data's own σ̂0");
  }
  bool converged = false;
  // The last weighted adjustment (with the final weights) decides the rejections.
  const bool weighted = reweight(run, robust, &converged) && run.weighted();
  s.settled = converged;
  if (!weighted) {
    s.message = "robust estimation: the weighted adjustment failed: " + s.report.message;
    return s;
  }
  const Scalar critical = Scalar(stats::normal_quantile(1 - double(qoptions.alpha0) / 2));
  std::vector<std::size_t> keep = reject(problem, s, critical);
  // The limits once before the final adjustment (far too many rejected is no blunder, and may
  // leave too few points to adjust), once after the re-admissions.
  if (s.rejected.size() > max_removed(qoptions, n) &&
      !within_screening_limits(s, qoptions, n, consensus(c), s.rejected.size(),
                               "robust estimation"))
    return s;
  const int irls_rounds = s.rounds;
  s.kept = keep;
  s.problem = subproblem(problem, s.kept);
  if (!adjust(s, run.start, options, qoptions)) {
    s.message = "robust estimation: the final adjustment without the " +
                std::to_string(s.rejected.size()) +
                " rejected point(s) failed: " + s.report.message;
    return s;
  }
  if (readmit(problem, s, critical, keep)) {
    s.kept = keep;
    s.problem = subproblem(problem, s.kept);
    run.previous = s.report.estimate;
    if (!adjust(s, &run.previous, options, qoptions)) {
      s.message = "robust estimation: the final adjustment failed: " + s.report.message;
      return s;
    }
  }
  // The rejections after the re-admissions against the limits (QualityOptions); and the plain
  // adjustment of the points kept must not flag any: then the weights isolated no blunder.
  const bool clean = s.quality.num_flagged == 0;
  if (!within_screening_limits(s, qoptions, n, s.rejected.empty() && clean ? n : consensus(c),
                               s.rejected.size(), "robust estimation"))
    return s;
  if (!clean)
    return screening_failed(
        s,
        "robust estimation ended with " + std::to_string(s.quality.num_flagged) +
            " point(s) still beyond the critical value in the plain adjustment of the " +
            std::to_string(s.problem.points.size()) + " points it kept",
        "the weights did not isolate the blunders; try data snooping, or check the data");
  s.message = std::string(to_string(robust.function)) + " weights, " + std::to_string(irls_rounds) +
              " weighted adjustments" + (converged ? "" : " (the weights did not settle)") +
              (run.restart != nullptr ? std::string(" from the consensus of the closed-form start "
                                                    "(the adjustment of all points ") +
                                            run.restart + ")"
                                      : std::string()) +
              ": rejected " + std::to_string(s.rejected.size()) +
              " point(s); the precision is that of a plain adjustment of the others";
  return s;
}

/// The message of reject_spoilt_fit(): what is wrong with the fit, what the consensus says.
template <typename Scalar>
std::string spoilt_fit_message(const Problem<Scalar>& problem, const Options<Scalar>& options,
                               const QualityOptions<Scalar>& qoptions, const Report<Scalar>& report,
                               const ConsensusView& view) {
  const int r = report.precision.redundancy;
  std::string why =
      report.relative_precision
          ? (view.dragged ? std::string("converged, but dragged away")
                          : "converged, but " + coarse_fit_text(problem, report))
          : "converged, but vᵀPv = " + format_number(double(report.precision.vtpv)) +
                " is more than " + format_number(double(options.fallback_vtpv_factor), "%g") +
                " times the 99.9 % bound χ²(" + std::to_string(r) +
                ") = " + format_number(stats::chi2_quantile(0.999, r), "%.4g") + " (σ̂0 = " +
                format_number(std::sqrt(double(report.precision.sigma0_squared)), "%.3g") + ")";
  if (!view.known)
    return why +
           ": gross blunders (--snooping, --robust) or a systematic error (check the units, "
           "swapped columns, f and the principal point)";
  const std::size_t n = problem.points.size();
  why += (report.relative_precision && view.dragged ? ": " : "; ") +
         std::string("the best pose from three points ") + "agrees with " +
         std::to_string(view.agree) + " of " + std::to_string(n) + " points";
  if (systematic(qoptions, n - view.agree, n)) return why + ": " + std::string(kSystematicAdvice);
  if (!view.dragged && report.relative_precision)
    return why +
           ", and those fit their own adjustment about as badly: an error common to every "
           "point, a systematic error — check the units, swapped columns (E and N, x and y), f "
           "and the principal point (give `sigma` if the measurements really are that coarse)";
  if (!view.dragged)
    return why +
           ", and those fit their own adjustment about as badly: an error common to every "
           "point — σ too small by about σ̂0 (give the measurements' real σ), a prior or "
           "weighted ground control that is off, or a systematic error (the units, swapped "
           "columns, f, the principal point)";
  std::string outside;
  std::size_t listed = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (!view.inlier[i] && listed < 20)
      outside += (outside.empty() ? "" : ", ") + problem.points[i].id, ++listed;
  if (n - view.agree > listed) outside += ", … (" + std::to_string(n - view.agree) + " in all)";
  return why + " (outside it: " + outside +
         "), and those fit their own adjustment more than 3 times better (RMS) than this one: "
         "gross blunders — check those points, or remove them with --snooping or --robust "
         "(library: data_snooping(), robust_adjustment())";
}

/// The end of every screening: without an a-priori σ, a final adjustment that fits worse than
/// any photo is measured (implausibly_coarse()) is no answer, whatever was removed.
template <typename Scalar>
Screening<Scalar> check_final_fit(Screening<Scalar> s, const Options<Scalar>& options) {
  if (implausibly_coarse(s.problem, options, s.report))
    screening_failed(s,
                     "the final adjustment of " + std::to_string(s.problem.points.size()) +
                         " points converged, but " + coarse_fit_text(s.problem, s.report),
                     kSystematicAdvice);
  return s;
}

/// A screening refused before it starts: the problem fails validate() (the screening resets the
/// weight factors and removes points, so it must not meet a bad point unseen), invalid_input or
/// too_few_points as solve() says; empty when the problem is valid.
template <typename Scalar>
std::optional<Screening<Scalar>> refused_input(const Problem<Scalar>& problem) {
  const Validation v = validate(problem);
  if (v.ok) return std::nullopt;
  Screening<Scalar> s;
  s.report.status = v.too_few_points ? Status::too_few_points : Status::invalid_input;
  s.report.message = v.message;
  s.report.point = v.point == static_cast<std::size_t>(-1) ? -1 : std::ptrdiff_t(v.point);
  s.message = v.message;
  return s;
}

}  // namespace detail

template <typename Scalar>
bool reject_spoilt_fit(const Problem<Scalar>& problem, const Options<Scalar>& options,
                       const QualityOptions<Scalar>& qoptions, Report<Scalar>& report) {
  if (!report.usable() || !detail::arrays_ok(problem)) return false;
  if (!problem.arrays.empty())
    return reject_spoilt_fit(detail::as_records(problem), options, qoptions, report);
  // With σ a fit far worse than σ says; without one only a dragged fit can be seen.
  if (!report.relative_precision && !detail::poor_fit(options, report)) return false;
  const bool coarse = detail::implausibly_coarse(problem, options, report);
  const detail::ConsensusView view =
      detail::consensus_view(detail::Consensus<Scalar>(problem), report);
  if (report.relative_precision && !view.dragged && !coarse) return false;
  report.message = detail::spoilt_fit_message(problem, options, qoptions, report, view);
  report.status = Status::poor_fit;
  return true;
}

template <typename Scalar>
Screening<Scalar> data_snooping(const Problem<Scalar>& problem,
                                const ExteriorOrientation<Scalar>& approximation,
                                const Options<Scalar>& options,
                                const QualityOptions<Scalar>& qoptions) {
  if (auto refused = detail::refused_input(problem)) return *refused;
  if (!problem.arrays.empty())  // the screening removes points: records
    return data_snooping(detail::as_records(problem), approximation, options, qoptions);
  return detail::check_final_fit(detail::data_snooping(problem, &approximation, options, qoptions),
                                 options);
}

template <typename Scalar>
Screening<Scalar> data_snooping(const Problem<Scalar>& problem, const Options<Scalar>& options,
                                const QualityOptions<Scalar>& qoptions) {
  if (auto refused = detail::refused_input(problem)) return *refused;
  if (!problem.arrays.empty()) return data_snooping(detail::as_records(problem), options, qoptions);
  return detail::check_final_fit(detail::data_snooping<Scalar>(problem, nullptr, options, qoptions),
                                 options);
}

template <typename Scalar>
Screening<Scalar> robust_adjustment(const Problem<Scalar>& problem,
                                    const ExteriorOrientation<Scalar>& approximation,
                                    const Options<Scalar>& options,
                                    const QualityOptions<Scalar>& qoptions,
                                    const RobustOptions<Scalar>& robust) {
  if (auto refused = detail::refused_input(problem)) return *refused;
  if (!problem.arrays.empty())
    return robust_adjustment(detail::as_records(problem), approximation, options, qoptions, robust);
  return detail::check_final_fit(
      detail::robust_adjustment(problem, &approximation, options, qoptions, robust), options);
}

template <typename Scalar>
Screening<Scalar> robust_adjustment(const Problem<Scalar>& problem, const Options<Scalar>& options,
                                    const QualityOptions<Scalar>& qoptions,
                                    const RobustOptions<Scalar>& robust) {
  if (auto refused = detail::refused_input(problem)) return *refused;
  if (!problem.arrays.empty())
    return robust_adjustment(detail::as_records(problem), options, qoptions, robust);
  return detail::check_final_fit(
      detail::robust_adjustment<Scalar>(problem, nullptr, options, qoptions, robust), options);
}

}  // namespace resection
