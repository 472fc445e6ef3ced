#pragma once
/// \file closed_form.hpp
/// Approximations without approximations: the exterior orientation in closed form for any
/// geometry (near-vertical, oblique, close-range; κ anywhere), from minimal P3P solutions
/// (p3p.hpp) inside an MSAC/RANSAC loop over triples of points (Fischler & Bolles 1981; Torr &
/// Zisserman 2000), which also keeps gross blunders out of the start.
///
/// Each hypothesis is scored by the truncated cost Σ_i min(e_i²/σ², T²), with e_i the
/// reprojection error [mm] of point i (T² for points on or behind the camera) and T =
/// inlier_threshold (in σ); the loop stops after N = log(1 − confidence)/log(1 − w³) triples for
/// the best inlier ratio w so far (Fischler & Bolles), or after max_iterations. Triples are drawn
/// by a seeded generator: the result is reproducible. With few points (ClosedFormOptions::
/// exhaustive_below) every triple is tried.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "config.hpp"
#include "observations.hpp"
#include "orientation.hpp"

namespace resection {

/// Options of closed_form_start(); every field has a default.
struct ClosedFormOptions {
  /// A point is an inlier when its reprojection error is ≤ inlier_threshold·σ (σ of the
  /// problem, or 1 mm for unit weights) ...
  double inlier_threshold = 5.0;
  /// ... and never below this many mm·(f/150 mm) (photo coordinates are rarely better than 1 µm).
  double min_threshold_mm = 0.005;
  /// RANSAC stops when the probability of having drawn an all-inlier triple reaches this.
  double confidence = 0.9999;
  /// At most this many triples.
  int max_iterations = 2000;
  /// At least this many triples (to collect hypotheses for the alternatives).
  int min_iterations = 4;
  /// With at most this many points every triple is tried instead of random ones.
  int exhaustive_below = 5;
  /// Seed of the triple generator.
  std::uint64_t seed = 0x9E3779B97F4A7C15ull;
  /// Hypotheses are scored on at most this many points, spread evenly over the input.
  int score_points = 64;
  /// How many distinct hypotheses to keep (best first) for the search of alternatives.
  int keep = 4;
};

/// A pose hypothesis and its score.
struct Hypothesis {
  ExteriorOrientation<double> pose;
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();  ///< its rotation (object → image)
  double cost = 0;                                  ///< Σ min(e²/σ², T²)
  int inliers = 0;  ///< among the scored points (for `best`: among all points)
  /// The indices of the three points it was computed from (which it fits exactly: their
  /// residuals say nothing of the data's scale).
  std::array<std::size_t, 3> triple = {};
};

/// What closed_form_start() found.
struct ClosedFormResult {
  /// A hypothesis with min(n, 4) inliers was found (one beyond its triple); when false, `kept`
  /// may still hold unconfirmed candidates.
  bool ok = false;
  Hypothesis best;               ///< the best by cost
  std::vector<Hypothesis> kept;  ///< distinct hypotheses, best first (best included)
  std::vector<bool> inlier;      ///< per point, for `best`
  int iterations = 0;            ///< triples tried
};

/// The closed-form start for `problem` (≥ 3 points; with lens distortion, from the undistorted
/// photo points), computed in double. Never throws.
template <typename Scalar>
ClosedFormResult closed_form_start(const Problem<Scalar>& problem,
                                   const ClosedFormOptions& options = {});

#ifdef RESECTION_PRECOMPILED
extern template ClosedFormResult closed_form_start<double>(const Problem<double>&,
                                                           const ClosedFormOptions&);
#endif

}  // namespace resection

#ifndef RESECTION_PRECOMPILED
#include "impl/closed_form_inl.hpp"
#endif
