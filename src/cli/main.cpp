// resect: space resection of one image from an observation file (see README.md).
//
// Exit codes: 0 converged and usable; 1 not converged, singular or otherwise unusable;
// 2 bad input or usage; 3 the file cannot be read.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <resection/resection.hpp>
#include <string>

#include "report.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitUnusable = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitIo = 3;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "resect " RESECTION_VERSION_STRING
      ": photogrammetric space resection by the parametric method (collinearity equations,\n"
      "Gauss-Markov model La = F(Xa)). Reads an observation file and prints the adjusted\n"
      "exterior orientation X0 Y0 Z0 omega phi kappa with its precision.",
      "resect"};
  app.footer(
      "Examples:\n"
      "  resect data/exercise.txt            the seed's exercise, full report\n"
      "  resect --json data/exercise.txt     the same as one JSON object\n"
      "  resect - < data/exercise.txt        read standard input\n"
      "  resect data/exercise_noapprox.txt   no approx line: a closed-form start is computed\n"
      "  resect --snooping FILE              remove blunders one point at a time (w-test)\n"
      "  resect --robust danish FILE         robust estimation, then a plain adjustment\n"
      "  resect data/selfcal_pixels.txt      pixels, distortion, self-calibration, check points\n"
      "  resect data/exercise_ground.txt     weighted ground control (sigma_ground)\n"
      "  resect --check FILE                 read and validate the file only\n"
      "  resect simulate --runs 10000 FILE   how precise will it be? Monte-Carlo of its setup\n"
      "Exit codes: 0 converged, 1 not converged or unusable, 2 bad input or usage,\n"
      "3 the file cannot be read.");
  std::string file;
  bool json = false;
  resection::Options<double> options;
  double tol_angle_deg = resection::rad_to_deg(options.angle_tolerance);
  app.add_option("FILE", file, "observation file ('-' reads standard input)");
  // `resect simulate FILE`: predicted against empirical precision of the file's configuration.
  CLI::App* sim = app.add_subcommand(
      "simulate",
      "Monte-Carlo simulation of FILE's configuration: adjusts FILE, takes the result as the "
      "truth, draws the noise its sigma (and sigma_ground, prior_sigma) say, adjusts every "
      "realisation and prints the predicted against the empirical precision");
  std::string sim_file;
  resection::SimulationOptions<double> sim_options;
  sim->add_option("FILE", sim_file, "observation file ('-' reads standard input)")->required();
  sim->add_option("--runs", sim_options.runs, "noisy realisations")
      ->capture_default_str()
      ->check(CLI::Range(2, 100000000));
  sim->add_option("--seed", sim_options.seed, "seed of the generator")->capture_default_str();
  sim->add_option("-j,--threads", sim_options.threads, "threads (0: all)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.require_subcommand(0, 1);
  app.add_flag("--json", json, "print one JSON object instead of the text report");
  bool check_only = false;
  app.add_flag("--check", check_only,
               "read and validate the file only (no adjustment): report the first error, or "
               "the number of points");
  app.add_option("--max-iterations", options.gauss_newton.max_iterations,
                 "stop after this many iterations")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--tol-position", options.position_tolerance,
                 "converged when every position correction is <= this [m]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--tol-angle", tol_angle_deg,
                 "... and every angle correction is <= this [degrees]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  resection::QualityOptions<double> qoptions;
  bool snooping = false;
  std::string robust;
  app.add_flag("--snooping", snooping,
               "iterative data snooping: remove the point with the largest |w| beyond the "
               "critical value, adjust again, until none is left");
  app.add_option("--robust", robust,
                 "robust estimation (IRLS) with the weight function huber or danish, then a "
                 "plain adjustment without the rejected points")
      ->check(CLI::IsMember({"huber", "danish"}))
      ->excludes(app.get_option("--snooping"));
  app.add_option("--alpha", qoptions.alpha, "two-sided level of the global chi-square test")
      ->capture_default_str()
      ->check(CLI::Range(1e-12, 0.5));
  app.add_option("--alpha0", qoptions.alpha0, "two-sided level of each observation's test")
      ->capture_default_str()
      ->check(CLI::Range(1e-12, 0.5));
  app.add_option("--beta", qoptions.beta, "power for the minimal detectable bias")
      ->capture_default_str()
      ->check(CLI::Range(0.5, 0.999999));
  app.add_flag("--tau", qoptions.tau_test,
               "test the observations with Pope's tau (a-posteriori sigma0) instead of "
               "Baarda's w");
  app.set_version_flag("--version", "resect " RESECTION_VERSION_STRING);

  std::ios::sync_with_stdio(false);  // the report of 10⁶ points: no per-call sync with stdio
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }
  options.angle_tolerance = resection::deg_to_rad(tol_angle_deg);
  const bool simulating = sim->parsed();
  if (simulating) {
    file = sim_file;
  } else if (file.empty()) {
    std::cerr << "resect: FILE is required\nRun with --help for more information.\n";
    return kExitBadInput;
  }

  try {
    const std::string name = file == "-" ? std::string("<stdin>") : file;
    const resection::ReadResult read = file == "-" ? resection::read_observations(std::cin, name)
                                                   : resection::read_observation_file(file);
    if (!read.ok()) {
      std::cerr << "resect: " << read.error.what() << "\n";
      return read.error.kind == resection::ReadError::Kind::io ? kExitIo : kExitBadInput;
    }
    const auto& data = read.data;
    if (check_only) {
      const resection::Validation v = resection::validate(data.problem);
      if (!v.ok) {
        std::cerr << "resect: " << name << ": " << v.message << "\n";
        return kExitBadInput;
      }
      std::cout << name << ": " << data.problem.points.size() << " control points, "
                << data.problem.check_points.size() << " check points: ok\n";
      return kExitOk;
    }
    if (simulating) {
      const auto report = data.approximation
                              ? resection::solve(data.problem, *data.approximation, options)
                              : resection::solve(data.problem, options);
      if (!report.usable()) {
        std::cerr << "resect: " << name << ": the adjustment is not usable ("
                  << resection::to_string(report.status) << ": " << report.message
                  << "); simulate takes its orientation as the truth\n";
        return report.status == resection::Status::invalid_input ? kExitBadInput : kExitUnusable;
      }
      resection::Problem<double> truth = data.problem;
      truth.interior = report.interior;  // self-calibration: the adjusted interior as the truth
      sim_options.alpha = qoptions.alpha;
      const auto s = resection::simulate(truth, report.estimate, sim_options, options);
      if (!s.ok()) {
        std::cerr << "resect: " << name << ": " << resection::to_string(s.status) << ": "
                  << s.message << "\n";
        return kExitUnusable;
      }
      resect::print_simulation(std::cout, name, data, sim_options, s);
      return kExitOk;
    }
    resect::Outcome out;
    if (snooping) {
      out.mode = resect::Outcome::Mode::snooping;
      out.screening =
          data.approximation
              ? resection::data_snooping(data.problem, *data.approximation, options, qoptions)
              : resection::data_snooping(data.problem, options, qoptions);
    } else if (!robust.empty()) {
      out.mode = resect::Outcome::Mode::robust;
      resection::RobustOptions<double> ro;
      ro.function =
          robust == "huber" ? resection::RobustFunction::huber : resection::RobustFunction::danish;
      out.robust = ro;
      out.screening = data.approximation
                          ? resection::robust_adjustment(data.problem, *data.approximation, options,
                                                         qoptions, ro)
                          : resection::robust_adjustment(data.problem, options, qoptions, ro);
    } else {
      auto& sc = out.screening;
      // Plain mode: the final problem is data.problem itself (final_problem_of(); no copy).
      sc.kept.resize(data.problem.points.size());
      for (std::size_t i = 0; i < sc.kept.size(); ++i) sc.kept[i] = i;
      sc.report = data.approximation ? resection::solve(data.problem, *data.approximation, options)
                                     : resection::solve(data.problem, options);
      sc.quality = resection::assess(data.problem, sc.report, qoptions);
    }
    const auto& report = out.screening.report;
    if (report.status == resection::Status::invalid_input && out.screening.rejected.empty()) {
      std::cerr << "resect: " << name << ": " << report.message << "\n";
      return kExitBadInput;
    }
    if (json) {
      std::cout << resect::json_report(name, data, out).dump(2) << "\n";
    } else {
      resect::print_text_report(std::cout, name, data, options, out);
    }
    if (!report.usable()) {
      std::cerr << "resect: " << name << ": " << resection::to_string(report.status) << ": "
                << report.message << "\n";
      return kExitUnusable;
    }
    return kExitOk;
  } catch (const std::bad_alloc&) {
    std::cerr << "resect: out of memory\n";
    return kExitIo;
  } catch (const std::exception& e) {
    std::cerr << "resect: " << e.what() << "\n";
    return kExitBadInput;
  }
}
