#pragma once
// The report of `resect simulate`: the precision the adjustment predicts against the one
// observed over simulated observations of the file's configuration.

#include <ostream>
#include <resection/io.hpp>
#include <resection/resection.hpp>
#include <string>

#include "text.hpp"

namespace resect {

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
