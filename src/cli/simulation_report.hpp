#pragma once
// The report of `resect simulate`: the precision the adjustment predicts against the one
// observed over simulated observations of the file's configuration.

#include <nlohmann/json.hpp>
#include <ostream>
#include <resection/io.hpp>
#include <resection/resection.hpp>
#include <string>

#include "json_report.hpp"
#include "text.hpp"

namespace resect {

/// The predicted reliability of a configuration: the quality control of its exact observations
/// at the true orientation (noise_free_problem()), with the σ the simulation draws its noise
/// with as the a-priori σ (with unit weights σ = 1 mm): per control point its redundancy
/// numbers, the minimal detectable bias ∇ = δ0·σ/√r and its effect on the orientation.
inline resection::Quality<double> predicted_reliability(
    const resection::Problem<double>& truth_problem,
    const resection::ExteriorOrientation<double>& truth, const resection::Options<double>& options,
    resection::QualityOptions<double> qoptions) {
  resection::Problem<double> exact = resection::noise_free_problem(truth_problem, truth);
  exact.sigma_given = true;  // the a-priori σ: the one the noise is drawn with
  resection::Options<double> o = options;
  o.store_residuals = true;
  o.closed_form_fallback = false;
  const auto at_truth = resection::solve(exact, truth, o);
  qoptions.store_points = true;
  return resection::assess(exact, at_truth, qoptions);
}

/// The predicted reliability (predicted_reliability()) as a table: id, r_x, r_y, ∇x, ∇y [mm]
/// (and px with `image`), the largest effect on the orientation in its σ.
inline void print_reliability(std::ostream& os, const resection::ObservationFile& data,
                              const resection::Quality<double>& q) {
  if (!q.computed || q.points.size() != data.problem.points.size()) return;
  os << fmt(
      "\nPredicted reliability at the truth: the smallest blunder the w-test finds with "
      "probability\nβ = %g at α0 = %g, ∇ = δ0·σ/√r with δ0 = %.4f; ext: its largest effect on "
      "a parameter [σ]\n",
      q.beta, q.alpha0, q.delta0);
  os << "  id             r_x    r_y    ∇x [mm]  ∇y [mm]"
     << (data.pixels ? "  ∇x [px]  ∇y [px]" : "") << "  ext [σ]\n";
  for (std::size_t i = 0; i < q.points.size(); ++i) {
    const auto& pq = q.points[i];
    os << fmt("  %-12s %6.3f %6.3f %10.4f %8.4f", data.problem.points[i].id.c_str(),
              pq.redundancy(0), pq.redundancy(1), pq.mdb(0), pq.mdb(1));
    if (data.pixels)
      os << fmt(" %8.2f %8.2f", pq.mdb(0) / data.pixels->pixel_size,
                pq.mdb(1) / data.pixels->pixel_size);
    os << fmt(" %8.2f\n", pq.external_max);
  }
}

/// `resect simulate`: predicted against empirical precision of the file's configuration.
inline void print_simulation(std::ostream& os, const std::string& name,
                             const resection::ObservationFile& data,
                             const resection::SimulationOptions<double>& so,
                             const resection::SimulationReport<double>& s,
                             const resection::Quality<double>& reliability,
                             const resection::Problem<double>& truth_problem) {
  const auto& pb = data.problem;
  const Eigen::Vector2d noise = truth_problem.image_sigma;  // [mm]
  os << "Simulation of " << name << ": " << s.runs << " noisy realisations (seed " << so.seed
     << "), each adjusted from the truth\n";
  os << fmt(
      data.planned
          ? "  truth: the planned pose (`approx`), X0 Y0 Z0 = %.4f %.4f %.4f m,\n"
            "         omega phi kappa = %.6f %.6f %.6f°; the photo coordinates projected there\n"
          : "  truth: the adjusted orientation of the file, X0 Y0 Z0 = %.4f %.4f %.4f m,\n"
            "         omega phi kappa = %.6f %.6f %.6f°; its points as given, its camera as\n"
            "         given or, for the parameters it estimates, as adjusted\n",
      s.truth.position.x(), s.truth.position.y(), s.truth.position.z(),
      resection::rad_to_deg(s.truth.omega), resection::rad_to_deg(s.truth.phi),
      resection::rad_to_deg(s.truth.kappa));
  os << "  noise: " << pb.points.size() << " control points, photo coordinates with "
     << (pb.sigma_given
             ? fmt("σx σy = %g %g mm (or each point's own)", noise(0), noise(1))
             : fmt("σx σy = %.3g %.3g mm (no sigma given: the data's own σ̂0 of their unit weights)",
                   noise(0), noise(1)));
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
    // f x0 y0 in mm; the distortion terms in their own units (mm⁻², ..., docs/file-format.md)
    const char* unit = j < 3 ? "m" : angle ? "°" : j <= resection::kNumEop + 2 ? "mm" : "";
    const int i = int(a);
    os << fmt("  %-6s %-3s %17.6g %17.6g %21.4f %14.3g\n",
              resection::theta_name(j, data.problem.interior), unit, k * s.predicted_std_dev(i),
              k * s.empirical_std_dev(i), s.empirical_std_dev(i) / s.predicted_std_dev(i),
              k * s.mean_error(i));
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
              worst,
              resection::theta_name(s.parameter_index[std::size_t(wi)], data.problem.interior),
              resection::theta_name(s.parameter_index[std::size_t(wj)], data.problem.interior),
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
  print_reliability(os, data, reliability);
}

/// {name: value} over the adjusted parameters of a simulation, in the report's units (m,
/// degrees, mm, ...).
inline nlohmann::ordered_json parameter_values_json(const resection::ObservationFile& data,
                                                    const resection::SimulationReport<double>& s,
                                                    const Eigen::VectorXd& v) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (std::size_t a = 0; a < s.parameter_index.size(); ++a) {
    const int k = s.parameter_index[a];
    j[resection::theta_name(k, data.problem.interior)] =
        k < resection::kNumEop ? report_units(k, v(Eigen::Index(a))) : v(Eigen::Index(a));
  }
  return j;
}

/// `resect simulate --json`: the simulation and the predicted reliability as one object.
inline nlohmann::ordered_json simulation_json(const std::string& file, const std::string& image,
                                              const resection::ObservationFile& data,
                                              const resection::SimulationOptions<double>& so,
                                              const resection::SimulationReport<double>& s,
                                              const resection::Quality<double>& q) {
  using json = nlohmann::ordered_json;
  json j = json_head(file, image);
  j["units"] = units_json();
  j["mode"] = "simulate";
  j["status"] = resection::to_string(s.status);  // of the adjustment at the truth
  j["usable"] = true;
  j["planned"] = data.planned;
  j["truth"] = eop_json(s.truth.to_vector());
  j["runs"] = s.runs;
  j["seed"] = so.seed;
  j["usable_runs"] = s.usable_runs;
  json failures = json::object();
  for (std::size_t k = 0; k < s.failures.size(); ++k)
    if (s.failures[k] > 0) failures[resection::to_string(resection::Status(k))] = s.failures[k];
  j["failures"] = failures;
  json names = json::array();
  for (const int k : s.parameter_index)
    names.push_back(resection::theta_name(k, data.problem.interior));
  j["parameters"] = names;
  j["predicted_std"] = parameter_values_json(data, s, s.predicted_std_dev);
  j["empirical_std"] = parameter_values_json(data, s, s.empirical_std_dev);
  j["mean_error"] = parameter_values_json(data, s, s.mean_error);
  j["predicted_correlation"] = rows_json(s.predicted_correlation);
  j["empirical_correlation"] = rows_json(s.empirical_correlation);
  j["redundancy"] = s.redundancy;
  const bool r = s.redundancy > 0;
  j["mean_sigma0_squared"] = r ? json(s.mean_sigma0_squared) : json(nullptr);
  j["rejection_rate"] = r ? json(s.rejection_rate) : json(nullptr);
  j["alpha"] = s.alpha;
  j["test"] = {{"alpha0", q.alpha0}, {"beta", q.beta}, {"delta0", q.delta0}};
  json points = json::array();
  for (std::size_t i = 0; q.computed && i < q.points.size(); ++i) {
    const auto& pq = q.points[i];
    const auto& pt = data.problem.points[i];
    json o = {{"id", pt.id},
              {"x", pt.image(0)},
              {"y", pt.image(1)},
              {"r_x", pq.redundancy(0)},
              {"r_y", pq.redundancy(1)},
              {"mdb_x", pq.mdb(0)},
              {"mdb_y", pq.mdb(1)},
              {"external_max", pq.external_max}};
    if (data.pixels) {
      o["mdb_x_px"] = pq.mdb(0) / data.pixels->pixel_size;
      o["mdb_y_px"] = pq.mdb(1) / data.pixels->pixel_size;
    }
    points.push_back(std::move(o));
  }
  j["points"] = points;
  return j;
}

}  // namespace resect
