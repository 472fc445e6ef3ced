#pragma once
/// \file impl/simulation_inl.hpp
/// The definitions of simulation.hpp: the noise-free problem, the noisy runs on the thread pool
/// and their statistics.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "../collinearity.hpp"
#include "../parallel.hpp"
#include "../simulation.hpp"
#include "../solve.hpp"
#include "../statistics.hpp"
#include "solve_inl.hpp"

namespace resection {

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

/// One noisy realisation k of the noise-free problem `exact` (its own generator, seeded by
/// (seed, k)), adjusted from the truth: its errors, σ̂0² and global test into run.
template <typename Scalar>
void simulation_run(const Problem<Scalar>& exact, const ExteriorOrientation<Scalar>& truth,
                    const SimulationOptions<Scalar>& options, const Options<Scalar>& so,
                    const Report<Scalar>& ref, Scalar lower, Scalar upper, std::size_t k,
                    SimulationRun<Scalar>& run) {
  using std::sqrt;
  std::seed_seq seq{std::uint64_t(options.seed), std::uint64_t(k)};
  std::mt19937_64 rng(seq);
  std::normal_distribution<double> gauss(0.0, 1.0);
  auto g = [&] { return Scalar(gauss(rng)); };
  Problem<Scalar> noisy = exact;
  for (std::size_t i = 0; i < noisy.points.size(); ++i) {
    auto& p = noisy.points[i];
    // e = L·z with L the Cholesky factor of Σ_i.
    const Matrix2<Scalar> S = image_covariance(exact, i);
    const Scalar l00 = sqrt(S(0, 0)), l10 = S(1, 0) / l00;
    const Scalar l11 = sqrt(S(1, 1) - l10 * l10);
    const Scalar z0 = g(), z1 = g();
    p.image += Vector2<Scalar>(l00 * z0, l10 * z0 + l11 * z1);
    const Vector3<Scalar> sg = ground_sigma(exact, i);
    for (int c = 0; c < 3; ++c)
      if (sg(c) > Scalar(0)) p.ground(c) += sg(c) * g();
  }
  for (int j = 0; j < kNumEop; ++j)
    if (has_prior(exact, j)) noisy.prior(j) += exact.prior_sigma(j) * g();
  const Report<Scalar> r = solve(noisy, truth, so);
  run.status = r.status;
  if (!r.usable()) return;
  for (std::size_t a = 0; a < ref.parameter_index.size(); ++a)
    run.error(Eigen::Index(a)) = parameter_error(r, truth, exact.interior, ref.parameter_index[a]);
  run.sigma0_squared = r.precision.sigma0_squared;
  const Scalar t = r.precision.vtpv;  // / σ0², σ0 = 1
  run.rejected = ref.precision.redundancy > 0 && (t < lower || t > upper);
}

/// The statistics of the runs into out: the failures counted, the mean error, the empirical
/// std devs and correlations, the mean σ̂0² and the rejection rate, over the usable runs.
template <typename Scalar>
void summarise_runs(const std::vector<SimulationRun<Scalar>>& runs, int u,
                    SimulationReport<Scalar>& out) {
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
    return;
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
}

}  // namespace detail

template <typename Scalar>
Problem<Scalar> noise_free_problem(const Problem<Scalar>& problem,
                                   const ExteriorOrientation<Scalar>& truth) {
  Problem<Scalar> exact = detail::as_records(problem);
  for (auto& p : exact.points) p.image = project(truth, problem.interior, p.ground);
  for (int j = 0; j < kNumEop; ++j)
    if (has_prior(problem, j)) exact.prior(j) = truth.to_vector()(j);
  return exact;
}

template <typename Scalar>
SimulationReport<Scalar> simulate(const Problem<Scalar>& problem,
                                  const ExteriorOrientation<Scalar>& truth,
                                  const SimulationOptions<Scalar>& options,
                                  const Options<Scalar>& solve_options) {
  SimulationReport<Scalar> out;
  out.truth = truth;
  out.interior = problem.interior;
  out.alpha = options.alpha;
  out.failures.assign(kNumStatus, 0);
  if (options.runs < 2) {
    out.message = "at least 2 runs are needed";
    return out;
  }
  if (!detail::arrays_ok(problem)) {  // unreadable arrays: no noise-free problem to make
    out.message = detail::arrays_shape_error(problem);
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
  out.predicted_std_dev = ref.parameters.std_dev_apriori;
  out.predicted_correlation = ref.parameters.correlation;
  so.store_residuals = false;
  const int r = out.redundancy;
  const Scalar lower =
      r > 0 ? Scalar(stats::chi2_quantile(double(options.alpha) / 2, r)) : Scalar(0);
  const Scalar upper = r > 0 ? Scalar(stats::chi2_quantile(1 - double(options.alpha) / 2, r))
                             : std::numeric_limits<Scalar>::infinity();
  std::vector<detail::SimulationRun<Scalar>> runs(std::size_t(options.runs));
  parallel_for(runs.size(), options.threads == 0 ? hardware_threads() : options.threads,
               [&](std::size_t k) {
                 detail::simulation_run(exact, truth, options, so, ref, lower, upper, k, runs[k]);
               });
  out.runs = options.runs;
  detail::summarise_runs(runs, int(ref.parameter_index.size()), out);
  return out;
}

}  // namespace resection
