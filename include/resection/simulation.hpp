#pragma once
/// \file simulation.hpp
/// Monte-Carlo simulation of a resection: how precise will it be with these control points and
/// this camera? simulate() projects the points with a known ("true") orientation, draws the
/// noise that the problem's weights describe, adjusts every realisation and compares the
/// empirical scatter of the estimates with the precision the adjustment predicts, σ0²·N⁻¹.
///
/// The observations drawn in each run are those of the Gauss–Markov model solve() adjusts:
///  - every control point's photo coordinates: the exact projection F(truth) plus e ~ N(0, Σ_i),
///    Σ_i = [σx², ρσxσy; ρσxσy, σy²] its own (or the problem's) covariance [mm];
///  - every weighted ground coordinate (σ > 0): the true one plus N(0, σ²) [m];
///  - every prior: the true parameter plus N(0, σ_p²) [m, rad].
/// Each run has its own generator, seeded by (seed, run), so that the result does not depend on
/// the number of threads.

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "batch.hpp"
#include "collinearity.hpp"
#include "solve.hpp"
#include "statistics.hpp"

namespace resection {

/// Settings of simulate(); every field has a default.
template <typename Scalar = double>
struct SimulationOptions {
  int runs = 1000;              ///< noisy realisations adjusted
  std::uint64_t seed = 1;       ///< generator seed; run k uses std::seed_seq{seed, k}
  int threads = 1;              ///< threads of parallel_for() (0: hardware_threads())
  Scalar alpha = Scalar(0.05);  ///< two-sided level of the global test counted in rejection_rate
};

/// What simulate() found. Vectors and matrices follow parameter_index (θ indices, theta_name():
/// the exterior parameters not fixed, then the estimated interior ones); units m, rad, mm, ...
template <typename Scalar = double>
struct SimulationReport {
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  /// converged when the noise-free adjustment (the prediction) is usable; otherwise its status,
  /// and nothing else is computed.
  Status status = Status::invalid_input;
  std::string message = "not simulated";
  std::vector<int> parameter_index;
  ExteriorOrientation<Scalar> truth;     ///< the true exterior orientation (input)
  InteriorOrientation<Scalar> interior;  ///< the true interior orientation (the problem's)
  int redundancy = 0;                    ///< r = n − u of every run
  /// Predicted: a-priori std devs √diag(σ0²·N⁻¹) and correlations at the truth.
  Vector predicted_std_dev;
  Matrix predicted_correlation;
  int runs = 0;         ///< realisations drawn
  int usable_runs = 0;  ///< realisations whose adjustment was usable (the statistics use these)
  /// Mean error (estimate − truth; angle differences wrapped into (−π, π]) and the empirical std
  /// devs and correlations of the estimates, over the usable runs.
  Vector mean_error;
  Vector empirical_std_dev;
  Matrix empirical_correlation;
  Scalar mean_sigma0_squared = std::numeric_limits<Scalar>::quiet_NaN();  ///< mean σ̂0² (→ 1)
  /// Share of the usable runs whose global test (vᵀPv outside [χ²(r; α/2), χ²(r; 1 − α/2)])
  /// rejects; it should be close to alpha.
  Scalar rejection_rate = std::numeric_limits<Scalar>::quiet_NaN();
  Scalar alpha = std::numeric_limits<Scalar>::quiet_NaN();
  /// The status of each run that was not usable, counted (index: Status).
  std::vector<int> failures;

  bool ok() const { return status == Status::converged; }
};

namespace detail {

/// One run's result: the error of every adjusted parameter, σ̂0² and the global test.
template <typename Scalar>
struct SimulationRun {
  Eigen::Matrix<Scalar, kNumTheta, 1> error = Eigen::Matrix<Scalar, kNumTheta, 1>::Zero();
  Scalar sigma0_squared = Scalar(0);
  bool rejected = false;
  Status status = Status::invalid_input;
};

/// The error of parameter θ_j of `r` against the truth (angles wrapped).
template <typename Scalar>
Scalar parameter_error(const Report<Scalar>& r, const ExteriorOrientation<Scalar>& eo,
                       const InteriorOrientation<Scalar>& io, int j) {
  if (j >= kNumEop) return r.interior.to_vector()(j - kNumEop) - io.to_vector()(j - kNumEop);
  const Scalar d = r.estimate.to_vector()(j) - eo.to_vector()(j);
  return j >= kOmega ? wrap_angle(d) : d;
}

}  // namespace detail

/// The noise-free problem of `problem` at the orientation `truth` (interior: the problem's):
/// every control point's photo coordinates replaced by their projection [mm], every prior by the
/// true value; check points unchanged.
template <typename Scalar>
Problem<Scalar> noise_free_problem(const Problem<Scalar>& problem,
                                   const ExteriorOrientation<Scalar>& truth) {
  Problem<Scalar> exact = problem;
  for (auto& p : exact.points) p.image = project(truth, problem.interior, p.ground);
  for (int j = 0; j < kNumEop; ++j)
    if (has_prior(problem, j)) exact.prior(j) = truth.to_vector()(j);
  return exact;
}

/// Simulates `options.runs` realisations of `problem` with the true orientation `truth` (and
/// the problem's interior orientation and ground coordinates as true values), adjusting each with
/// solve(·, truth, solve_options), and compares empirical with predicted precision. With unit
/// weights (no σ given) the noise is that of σ = 1 mm, as the weights say.
template <typename Scalar>
SimulationReport<Scalar> simulate(const Problem<Scalar>& problem,
                                  const ExteriorOrientation<Scalar>& truth,
                                  const SimulationOptions<Scalar>& options = {},
                                  const Options<Scalar>& solve_options = {}) {
  using std::sqrt;
  SimulationReport<Scalar> out;
  out.truth = truth;
  out.interior = problem.interior;
  out.alpha = options.alpha;
  out.failures.assign(std::size_t(Status::undetermined_parameters) + 1, 0);
  if (options.runs < 2) {
    out.message = "at least 2 runs are needed";
    return out;
  }
  Options<Scalar> so = solve_options;
  so.store_history = false;
  so.closed_form_fallback = false;  // every run starts at the truth: a fallback is not needed
  const Problem<Scalar> exact = noise_free_problem(problem, truth);
  const Report<Scalar> ref = solve(exact, truth, so);
  out.status = ref.status;
  out.message = ref.message;
  if (!ref.usable()) return out;
  out.parameter_index = ref.parameter_index;
  out.redundancy = ref.precision.redundancy;
  const int u = int(ref.parameter_index.size());
  const auto& pred = ref.parameters;
  out.predicted_std_dev = pred.std_dev_apriori;
  out.predicted_correlation = pred.correlation;
  so.store_residuals = false;

  const Scalar lower = out.redundancy > 0
                           ? Scalar(stats::chi2_quantile(double(options.alpha) / 2, out.redundancy))
                           : Scalar(0);
  const Scalar upper =
      out.redundancy > 0
          ? Scalar(stats::chi2_quantile(1 - double(options.alpha) / 2, out.redundancy))
          : std::numeric_limits<Scalar>::infinity();
  std::vector<detail::SimulationRun<Scalar>> runs(std::size_t(options.runs));
  parallel_for(runs.size(), options.threads == 0 ? hardware_threads() : options.threads,
               [&](std::size_t k) {
                 std::seed_seq seq{std::uint64_t(options.seed), std::uint64_t(k)};
                 std::mt19937_64 rng(seq);
                 std::normal_distribution<double> gauss(0.0, 1.0);
                 auto g = [&] { return Scalar(gauss(rng)); };
                 Problem<Scalar> noisy = exact;
                 for (auto& p : noisy.points) {
                   // e = L·z with L the Cholesky factor of Σ_i.
                   const Matrix2<Scalar> S = image_covariance(exact, p);
                   const Scalar l00 = sqrt(S(0, 0)), l10 = S(1, 0) / l00;
                   const Scalar l11 = sqrt(S(1, 1) - l10 * l10);
                   const Scalar z0 = g(), z1 = g();
                   p.image += Vector2<Scalar>(l00 * z0, l10 * z0 + l11 * z1);
                   const Vector3<Scalar> sg = ground_sigma(exact, p);
                   for (int c = 0; c < 3; ++c)
                     if (sg(c) > Scalar(0)) p.ground(c) += sg(c) * g();
                 }
                 for (int j = 0; j < kNumEop; ++j)
                   if (has_prior(exact, j)) noisy.prior(j) += exact.prior_sigma(j) * g();
                 const Report<Scalar> r = solve(noisy, truth, so);
                 auto& run = runs[k];
                 run.status = r.status;
                 if (!r.usable()) return;
                 for (int a = 0; a < u; ++a)
                   run.error(a) = detail::parameter_error(r, truth, problem.interior,
                                                          ref.parameter_index[std::size_t(a)]);
                 run.sigma0_squared = r.precision.sigma0_squared;
                 const Scalar t = r.precision.vtpv;  // / σ0², σ0 = 1
                 run.rejected = out.redundancy > 0 && (t < lower || t > upper);
               });

  out.runs = options.runs;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> sum = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>::Zero(u);
  Scalar s0 = 0;
  int rejected = 0;
  for (const auto& run : runs) {
    if (run.status != Status::converged) {
      ++out.failures[std::size_t(run.status)];
      continue;
    }
    ++out.usable_runs;
    sum += run.error.head(u);
    s0 += run.sigma0_squared;
    rejected += run.rejected ? 1 : 0;
  }
  if (out.usable_runs < 2) {
    out.status = Status::numerical_failure;
    out.message = "fewer than 2 of the simulated adjustments were usable";
    return out;
  }
  const Scalar m = Scalar(out.usable_runs);
  out.mean_error = sum / m;
  typename SimulationReport<Scalar>::Matrix C = SimulationReport<Scalar>::Matrix::Zero(u, u);
  for (const auto& run : runs) {
    if (run.status != Status::converged) continue;
    const Eigen::Matrix<Scalar, Eigen::Dynamic, 1> d = run.error.head(u) - out.mean_error;
    C.noalias() += d * d.transpose();
  }
  C /= (m - 1);
  out.empirical_std_dev = C.diagonal().cwiseSqrt();
  out.empirical_correlation =
      C.array() / (out.empirical_std_dev * out.empirical_std_dev.transpose()).array();
  out.mean_sigma0_squared = out.redundancy > 0 ? s0 / m : std::numeric_limits<Scalar>::quiet_NaN();
  out.rejection_rate =
      out.redundancy > 0 ? Scalar(rejected) / m : std::numeric_limits<Scalar>::quiet_NaN();
  out.message = std::to_string(out.usable_runs) + " of " + std::to_string(out.runs) +
                " simulated adjustments usable";
  return out;
}

}  // namespace resection
