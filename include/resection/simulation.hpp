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
#include <limits>
#include <string>
#include <vector>

#include "config.hpp"
#include "solve.hpp"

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

/// The noise-free problem of `problem` at the orientation `truth` (interior: the problem's):
/// every control point's photo coordinates replaced by their projection [mm], every prior by the
/// true value; check points unchanged.
template <typename Scalar>
Problem<Scalar> noise_free_problem(const Problem<Scalar>& problem,
                                   const ExteriorOrientation<Scalar>& truth);

/// Simulates `options.runs` realisations of `problem` with the true orientation `truth` (and
/// the problem's interior orientation and ground coordinates as true values), adjusting each with
/// solve(·, truth, solve_options), and compares empirical with predicted precision. With unit
/// weights (no σ given) the noise is that of σ = 1 mm, as the weights say.
template <typename Scalar>
SimulationReport<Scalar> simulate(const Problem<Scalar>& problem,
                                  const ExteriorOrientation<Scalar>& truth,
                                  const SimulationOptions<Scalar>& options = {},
                                  const Options<Scalar>& solve_options = {});

#ifdef RESECTION_PRECOMPILED
extern template Problem<double> noise_free_problem<double>(const Problem<double>&,
                                                           const ExteriorOrientation<double>&);
extern template SimulationReport<double> simulate<double>(const Problem<double>&,
                                                          const ExteriorOrientation<double>&,
                                                          const SimulationOptions<double>&,
                                                          const Options<double>&);
#endif

}  // namespace resection

#ifndef RESECTION_PRECOMPILED
#include "impl/simulation_inl.hpp"
#endif
