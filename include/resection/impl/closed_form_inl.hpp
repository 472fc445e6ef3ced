#pragma once
/// \file impl/closed_form_inl.hpp
/// The definition of closed_form_start() (closed_form.hpp): P3P hypotheses from triples of
/// points, scored by the truncated cost on a spread subset of the points, in an MSAC loop.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "../closed_form.hpp"
#include "../collinearity.hpp"
#include "../distortion.hpp"
#include "../p3p.hpp"

namespace resection {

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

namespace detail {

/// One closed-form search of closed_form_start(), for a problem without distortion in double
/// (a class template only because the problem's type is: Scalar is double).
template <typename Scalar>
class ClosedFormSearch {
 public:
  ClosedFormSearch(const Problem<Scalar>& problem, const ClosedFormOptions& options)
      : problem_(problem), options_(options), pts_(points_of(problem)), n_(pts_.size()) {
    const auto& io = problem.interior;
    sigma_ = problem.sigma_given ? problem.image_sigma.maxCoeff() : 1.0;
    const double floor_mm = options.min_threshold_mm * io.f / 150.0;
    T_ = std::max(options.inlier_threshold, floor_mm / sigma_);  // in σ
    T2_ = T_ * T_;
    for (std::size_t i = 0; i < n_; ++i)  // the scale of the scene, for comparing poses
      scale_ = std::max(scale_, (pts_.ground[i] - pts_.ground[0]).norm());
    // Hypotheses are scored on at most score_points points (spread evenly over the input), so
    // that the loop's cost does not grow with n; the best is counted on all of them at the end.
    const std::size_t m = std::min<std::size_t>(n_, std::size_t(std::max(options.score_points, 8)));
    for (std::size_t k = 0; k < m; ++k) scored_.push_back(k * n_ / m);
  }

  /// Every triple (few points) or random ones until the MSAC stopping rule, then the inliers of
  /// the best.
  ClosedFormResult run() {
    if (n_ <= std::size_t(options_.exhaustive_below))
      every_triple();
    else
      random_triples();
    finish();
    return out_;
  }

 private:
  /// The truncated cost Σ min(e²/σ², T²) of pose eo over the scored points, and its inliers.
  void score(const ExteriorOrientation<double>& eo, Hypothesis& h) const {
    const auto& io = problem_.interior;
    const Collinearity<double> cam(eo, io);
    h.pose = eo;
    h.M = cam.rotation();
    h.cost = 0;
    h.inliers = 0;
    for (const std::size_t i : scored_) {
      const Eigen::Vector3d Q = cam.image_frame(pts_.ground[i]);
      double e2 = T2_;
      if (Q(2) < 0) {
        const double s = -io.f / Q(2);
        const Eigen::Vector2d v(io.x0 + s * Q(0) - pts_.image(i, 0),
                                io.y0 + s * Q(1) - pts_.image(i, 1));
        e2 = std::min(T2_, v.squaredNorm() / (sigma_ * sigma_));
        h.inliers += e2 < T2_;
      }
      h.cost += e2;
    }
  }

  /// Keeps h among the best options_.keep distinct hypotheses (the better of two equal poses).
  void consider(const Hypothesis& h) {
    for (auto& k : out_.kept)
      if (same_pose(k, h, scale_)) {
        if (h.cost < k.cost) k = h;
        return;
      }
    out_.kept.push_back(h);
    std::sort(out_.kept.begin(), out_.kept.end(),
              [](const Hypothesis& a, const Hypothesis& b) { return a.cost < b.cost; });
    if (out_.kept.size() > std::size_t(std::max(options_.keep, 1))) out_.kept.pop_back();
  }

  /// The P3P solutions of points i, j, k, each scored and considered.
  void try_triple(std::size_t i, std::size_t j, std::size_t k) {
    std::array<ExteriorOrientation<double>, 4> sols;
    const auto& io = problem_.interior;
    const int m = p3p<double>(
        {bearing(io, pts_.image[i]), bearing(io, pts_.image[j]), bearing(io, pts_.image[k])},
        {pts_.ground[i], pts_.ground[j], pts_.ground[k]}, sols);
    for (int s = 0; s < m; ++s) {
      Hypothesis h;
      score(sols[std::size_t(s)], h);
      h.triple = {i, j, k};
      consider(h);
    }
    ++out_.iterations;
  }

  void every_triple() {
    for (std::size_t i = 0; i < n_; ++i)
      for (std::size_t j = i + 1; j < n_; ++j)
        for (std::size_t k = j + 1; k < n_; ++k) try_triple(i, j, k);
  }

  /// Seeded random triples until N = log(1 − confidence)/log(1 − w³) for the best inlier ratio
  /// w so far (at least min_iterations, at most max_iterations).
  void random_triples() {
    SplitMix64 rng{options_.seed};
    double needed = double(options_.max_iterations);
    for (int it = 0;
         it < options_.max_iterations && (double(it) < needed || it < options_.min_iterations);
         ++it) {
      const std::size_t i = rng.below(n_);
      std::size_t j = rng.below(n_ - 1);
      if (j >= i) ++j;
      std::size_t k = rng.below(n_ - 2);
      if (k >= std::min(i, j)) ++k;
      if (k >= std::max(i, j)) ++k;
      try_triple(i, j, k);
      if (out_.kept.empty()) continue;
      const double w = double(out_.kept.front().inliers) / double(scored_.size());
      const double w3 = w * w * w;
      needed = w3 >= 1.0   ? 1.0
               : w3 <= 0.0 ? double(options_.max_iterations)
                           : std::log(1.0 - options_.confidence) / std::log(1.0 - w3);
    }
  }

  /// A start must be confirmed by at least one point beyond its own triple (when there is one):
  /// then `best` and its inliers among all points.
  void finish() {
    if (out_.kept.empty() || out_.kept.front().inliers < int(std::min<std::size_t>(n_, 4))) return;
    out_.best = out_.kept.front();
    out_.ok = true;
    out_.inlier.resize(n_);
    const Collinearity<double> cam(out_.best.pose, problem_.interior);
    for (std::size_t i = 0; i < n_; ++i) {
      const Eigen::Vector3d X = pts_.ground[i];
      out_.inlier[i] = cam.image_frame(X)(2) < 0 && (cam(X) - pts_.image[i]).norm() <= T_ * sigma_;
    }
  }

  const Problem<Scalar>& problem_;
  const ClosedFormOptions& options_;
  PointArrays<Scalar> pts_;
  std::size_t n_;
  double sigma_ = 1, T_ = 0, T2_ = 0, scale_ = 0;
  std::vector<std::size_t> scored_;  // the points hypotheses are scored on
  ClosedFormResult out_;
};

}  // namespace detail

template <typename Scalar>
ClosedFormResult closed_form_start(const Problem<Scalar>& problem,
                                   const ClosedFormOptions& options) {
  static_assert(std::is_floating_point<Scalar>::value,
                "the closed-form start is computed in double, from floating-point problems");
  if constexpr (!std::is_same<Scalar, double>::value) {
    return closed_form_start(cast_problem<double>(problem), options);
  } else {
    if (detail::num_points(problem) < 3) return ClosedFormResult();
    const auto& io = problem.interior;
    if (io.distorted()) {  // the start is computed on the ideal (undistorted) photo points
      Problem<double> pinhole = detail::as_records(problem);
      pinhole.check_points.clear();
      const Eigen::Vector2d pp(io.x0, io.y0);
      for (auto& p : pinhole.points) {
        // Where a forward distortion cannot be inverted (NaN), the observed point stands in
        // (the indices stay those of the problem; RANSAC treats it as any outlier).
        const Eigen::Vector2d ideal = undistort(io, p.image);
        if (ideal.allFinite()) p.image = pp + ideal;
      }
      pinhole.interior = InteriorOrientation<double>{io.f, io.x0, io.y0};
      return closed_form_start(pinhole, options);
    }
    return detail::ClosedFormSearch<double>(problem, options).run();
  }
}

}  // namespace resection
