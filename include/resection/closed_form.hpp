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
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "collinearity.hpp"
#include "observations.hpp"
#include "orientation.hpp"
#include "p3p.hpp"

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

namespace detail {

/// splitmix64: a tiny, portable, seeded generator (the same triples on every platform).
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return std::size_t(next() % n); }
};

/// Two hypotheses are the same pose when their centres agree to 1e-3 of the scene's size and
/// their rotations to 1e-3 (Frobenius norm of the difference).
inline bool same_pose(const Hypothesis& a, const Hypothesis& b, double scale) {
  return (a.pose.position - b.pose.position).norm() <= 1e-3 * scale && (a.M - b.M).norm() <= 1e-3;
}

}  // namespace detail

/// The closed-form start for `problem` (≥ 3 points; with lens distortion, from the undistorted
/// photo points). Never throws.
template <typename Lazy = void>  // a template only so that it is compiled where it is called
ClosedFormResult closed_form_start(const Problem<double>& problem,
                                   const ClosedFormOptions& options = {}) {
  ClosedFormResult out;
  const std::size_t n = problem.points.size();
  if (n < 3) return out;
  const auto& io = problem.interior;
  if (io.distorted()) {  // the start is computed on the ideal (undistorted) photo points
    Problem<double> pinhole = problem;
    pinhole.check_points.clear();
    for (auto& p : pinhole.points) p.image = Eigen::Vector2d(io.x0, io.y0) + undistort(io, p.image);
    pinhole.interior = InteriorOrientation<double>{io.f, io.x0, io.y0};
    return closed_form_start(pinhole, options);
  }
  const double sigma = problem.sigma_given ? problem.image_sigma.maxCoeff() : 1.0;
  const double floor_mm = options.min_threshold_mm * io.f / 150.0;
  const double T = std::max(options.inlier_threshold, floor_mm / sigma);  // in σ
  const double T2 = T * T;
  std::vector<Eigen::Vector3d> f(n);
  for (std::size_t i = 0; i < n; ++i) f[i] = bearing(io, problem.points[i].image);
  // Scale of the scene for comparing poses.
  double scale = 0;
  for (const auto& p : problem.points)
    scale = std::max(scale, (p.ground - problem.points[0].ground).norm());

  // Hypotheses are scored on at most score_points points (spread evenly over the input), so
  // that the loop's cost does not grow with n; the best is counted on all of them at the end.
  std::vector<std::size_t> scored;
  const std::size_t m = std::min<std::size_t>(n, std::size_t(std::max(options.score_points, 8)));
  for (std::size_t k = 0; k < m; ++k) scored.push_back(k * n / m);
  auto score = [&](const ExteriorOrientation<double>& eo, Hypothesis& h) {
    const Collinearity<double> cam(eo, io);
    h.pose = eo;
    h.M = cam.rotation();
    h.cost = 0;
    h.inliers = 0;
    for (const std::size_t i : scored) {
      const auto& p = problem.points[i];
      const Eigen::Vector3d Q = cam.image_frame(p.ground);
      double e2 = T2;
      if (Q(2) < 0) {
        const double s = -io.f / Q(2);
        const Eigen::Vector2d v(io.x0 + s * Q(0) - p.image(0), io.y0 + s * Q(1) - p.image(1));
        e2 = std::min(T2, v.squaredNorm() / (sigma * sigma));
        h.inliers += e2 < T2;
      }
      h.cost += e2;
    }
  };
  auto consider = [&](const Hypothesis& h) {
    for (auto& k : out.kept)
      if (detail::same_pose(k, h, scale)) {
        if (h.cost < k.cost) k = h;
        return;
      }
    out.kept.push_back(h);
    std::sort(out.kept.begin(), out.kept.end(),
              [](const Hypothesis& a, const Hypothesis& b) { return a.cost < b.cost; });
    if (out.kept.size() > std::size_t(std::max(options.keep, 1))) out.kept.pop_back();
  };
  auto try_triple = [&](std::size_t i, std::size_t j, std::size_t k) {
    std::array<ExteriorOrientation<double>, 4> sols;
    const int m =
        p3p({f[i], f[j], f[k]},
            {problem.points[i].ground, problem.points[j].ground, problem.points[k].ground}, sols);
    for (int s = 0; s < m; ++s) {
      Hypothesis h;
      score(sols[std::size_t(s)], h);
      consider(h);
    }
    ++out.iterations;
  };

  if (n <= std::size_t(options.exhaustive_below)) {  // every triple
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        for (std::size_t k = j + 1; k < n; ++k) try_triple(i, j, k);
  } else {
    detail::SplitMix64 rng{options.seed};
    double needed = double(options.max_iterations);
    for (int it = 0;
         it < options.max_iterations && (double(it) < needed || it < options.min_iterations);
         ++it) {
      const std::size_t i = rng.below(n);
      std::size_t j = rng.below(n - 1);
      if (j >= i) ++j;
      std::size_t k = rng.below(n - 2);
      if (k >= std::min(i, j)) ++k;
      if (k >= std::max(i, j)) ++k;
      try_triple(i, j, k);
      if (!out.kept.empty()) {
        const double w = double(out.kept.front().inliers) / double(m);
        const double w3 = w * w * w;
        needed = w3 >= 1.0   ? 1.0
                 : w3 <= 0.0 ? double(options.max_iterations)
                             : std::log(1.0 - options.confidence) / std::log(1.0 - w3);
      }
    }
  }
  // A start must be confirmed by at least one point beyond its own triple (when there is one).
  if (out.kept.empty() || out.kept.front().inliers < int(std::min<std::size_t>(n, 4))) return out;
  out.best = out.kept.front();
  out.ok = true;
  out.inlier.resize(n);
  const Collinearity<double> cam(out.best.pose, io);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d Q = cam.image_frame(problem.points[i].ground);
    out.inlier[i] =
        Q(2) < 0 && (cam(problem.points[i].ground) - problem.points[i].image).norm() <= T * sigma;
  }
  return out;
}

}  // namespace resection
