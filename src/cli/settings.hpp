#pragma once
// The command line of resect: every setting, the options that set it, and the help text.

#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <resection/resection.hpp>
#include <string>
#include <system_error>
#include <vector>

#include "text.hpp"

namespace resect {

/// Everything the command line sets; the defaults are the library's.
struct Settings {
  std::vector<std::string> files;  ///< observation files; "-" is standard input
  int jobs = 1;                    ///< threads solving the images (0: all cores)
  bool json = false;               ///< one JSON object (or one line per image) instead of text
  std::string csv_file;            ///< the point table as CSV; empty: none
  std::string plot_file;           ///< the residual plot as SVG; empty: none
  std::string angles = "deg";      ///< unit of the text report's angles: deg, gon, rad, dms
  std::string lang = "en";         ///< language of the text report: en, pt
  bool decimal_comma = false;      ///< decimal comma in the text report
  bool check_only = false;         ///< read and validate, no adjustment
  bool snooping = false;           ///< iterative data snooping
  std::string robust;              ///< robust weight function (huber, danish); empty: none
  bool steps = false;              ///< --steps: the parametric method step by step (text)
  std::string steps_dir;           ///< --steps-dir: its matrices as CSV there; empty: none
  std::string colmap_dir;          ///< --colmap: a COLMAP model's directory; empty: none
  double colmap_sigma = 1.0;       ///< --colmap-sigma: σ of its 2D points [px]
  std::string export_colmap;       ///< --export-colmap: the adjusted model's directory
  resection::Options<double> options;
  double tol_angle_deg = resection::rad_to_deg(options.angle_tolerance);  ///< [degrees]
  resection::QualityOptions<double> quality;
  // `resect simulate FILE`
  CLI::App* simulate = nullptr;  ///< the subcommand; parsed() when it was given
  std::string sim_file;
  resection::SimulationOptions<double> sim_options;
};

/// Refuses NaN and ±infinity, which CLI11's Range and PositiveNumber let through (every
/// comparison with NaN is false): a usage error (exit 2), never a test with bounds [nan, nan].
inline CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double value = 0;
        if (CLI::detail::lexical_cast(text, value) && std::isfinite(value)) return {};
        return "a finite number is required, not " + text;
      },
      "", "FINITE");
}

/// A whole number from 0 to 2⁶⁴ − 1, which CLI11 would saturate or wrap (`--seed -1` and
/// `--seed 1e30` both became 18446744073709551615).
inline CLI::Validator unsigned_64() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::uint64_t value = 0;
        const auto r = std::from_chars(text.data(), text.data() + text.size(), value);
        if (r.ec == std::errc() && r.ptr == text.data() + text.size()) return {};
        return "a whole number from 0 to 18446744073709551615 is required, not " + text;
      },
      "", "UINT64");
}

/// A positive number of at most `most` [unit], for the stopping rule's tolerances: a larger one
/// ends the adjustment after its first correction, wherever that left it, and calls it
/// converged.
inline CLI::Validator tolerance(double most, const char* unit) {
  return CLI::Validator(
      [most, unit](std::string& text) -> std::string {
        double value = 0;
        if (CLI::detail::lexical_cast(text, value) && std::isfinite(value) && value > 0 &&
            value <= most)
          return {};
        return "a number > 0 and at most " + fmt("%g", most) + " " + unit + " is required, not " +
               text;
      },
      "", "TOLERANCE");
}

/// Refuses an empty file name (`--csv ''`, a script's unset variable), which would write
/// nothing and still succeed.
inline CLI::Validator output_file() {
  return CLI::Validator(
      [](std::string& name) -> std::string {
        return name.empty() ? "an empty file name: name the file to write" : std::string();
      },
      "", "FILE");
}

/// The help text's description and examples.
inline void describe(CLI::App& app) {
  app.description(
      "resect " RESECTION_VERSION_STRING
      ": photogrammetric space resection by the parametric method (collinearity equations,\n"
      "Gauss-Markov model La = F(Xa)). Reads observation files and prints, for every image, the\n"
      "adjusted exterior orientation X0 Y0 Z0 omega phi kappa with its precision.");
  app.footer(
      "Examples:\n"
      "  resect data/exercise.txt            the seven-point exercise, full report\n"
      "  resect --json data/exercise.txt     the same as one JSON object\n"
      "  resect - < data/exercise.txt        read standard input\n"
      "  resect data/exercise_noapprox.txt   no approx line: a closed-form start is computed\n"
      "  resect --snooping FILE              remove blunders one point at a time (w-test)\n"
      "  resect --robust danish FILE         robust estimation, then a plain adjustment\n"
      "  resect data/selfcal_pixels.txt      pixels, distortion, self-calibration, check points\n"
      "  resect data/exercise_ground.txt     weighted ground control (sigma_ground)\n"
      "  resect --check FILE                 read and validate the file only\n"
      "  resect --csv points.csv FILE        also write the point table as CSV\n"
      "  resect -j 2 flight.txt more/*.txt   many images (photo blocks, several files) in 2\n"
      "                                      threads, then a summary table of all of them\n"
      "  resect --plot res.svg flight.txt    residual plot of every image (SVG, one page each)\n"
      "  resect --angles gon FILE            angles in gon (also rad, dms; JSON stays degrees)\n"
      "  resect --lang pt --decimal-comma FILE  relatório em português, vírgula decimal\n"
      "  resect simulate --runs 10000 FILE   how precise will it be? Monte-Carlo of its setup\n"
      "  resect --colmap sparse/0 -j 0       every photo of a COLMAP model, then a summary\n"
      "  resect --colmap sparse/0 --export-colmap out   ... and the model with the adjusted poses\n"
      "Exit codes: 0 converged, 1 not converged or unusable, 2 bad input or usage,\n"
      "3 a file cannot be read, or the report cannot be written.");
}

/// `resect simulate FILE`: predicted against empirical precision of the file's configuration.
inline void add_simulate_command(CLI::App& app, Settings& s) {
  s.simulate = app.add_subcommand(
      "simulate",
      "Monte-Carlo simulation of the configuration of each image of FILE: adjusts it, takes the "
      "result as the truth, draws the noise its sigma (and sigma_ground, prior_sigma) say, adjusts "
      "every "
      "realisation and prints the predicted against the empirical precision and the predicted "
      "reliability of every point (its minimal detectable bias). A plan — a file whose point "
      "rows give only `id X Y Z` (`columns id X Y Z`) and whose `approx` is the planned pose — "
      "predicts an image before it is taken");
  CLI::App* sim = s.simulate;
  sim->fallthrough();  // --json, --alpha0, --beta ... of resect apply here too
  sim->footer(
      "Examples:\n"
      "  resect simulate data/exercise.txt             the exercise's precision, 1000 runs\n"
      "  resect simulate --runs 10000 -j 0 FILE        more runs, on every core\n"
      "  resect simulate --json FILE                   the same as one JSON object\n"
      "  resect simulate data/plan.txt                 a plan: f, sigma, the planned pose\n"
      "                                                (approx) and `columns id X Y Z`\n"
      "  resect simulate --json data/flight.txt        each image of a file of photo blocks, a\n"
      "                                                JSON line each\n"
      "Exit codes, the worst of the images: 0 simulated, 1 an adjustment is not usable, 2 bad\n"
      "input or usage, 3 a file cannot be read, or the report cannot be written.");
  sim->add_option("FILE", s.sim_file, "observation file ('-' reads standard input)")->required();
  sim->add_option("--runs", s.sim_options.runs, "noisy realisations")
      ->capture_default_str()
      ->check(CLI::Range(2, 100000000));
  sim->add_option("--seed", s.sim_options.seed, "seed of the generator (0 to 2^64 − 1)")
      ->capture_default_str()
      ->check(unsigned_64());
  sim->add_option("-j,--threads", s.sim_options.threads, "threads (0: all)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.require_subcommand(0, 1);
}

/// What is written, and how: --json, --csv, --angles, --lang, --decimal-comma, --plot, --check.
inline void add_output_options(CLI::App& app, Settings& s) {
  app.add_flag("--json", s.json, "print one JSON object instead of the text report");
  app.add_option("--csv", s.csv_file,
                 "also write the point table of every image to this CSV file: file, image, id, "
                 "x, y, vx, vy, r_x, r_y, w_x, w_y, mdb_x, mdb_y, use (mm), and in px")
      ->check(output_file());
  app.add_option("--angles", s.angles,
                 "unit of the angles in the text report: deg (degrees, with ° ′ ″ beside the "
                 "EOP), gon, rad or dms (° ′ ″); JSON always gives degrees")
      ->capture_default_str()
      ->check(CLI::IsMember({"deg", "gon", "rad", "dms"}));
  app.add_option("--lang", s.lang,
                 "language of the text report: en, or pt (Portuguese, with the terms POE, POI, "
                 "fotocoordenadas, ...); JSON and CSV do not change")
      ->capture_default_str()
      ->check(CLI::IsMember({"en", "pt"}));
  app.add_flag("--decimal-comma", s.decimal_comma,
               "write the numbers of the text report with a decimal comma (153,010); JSON and "
               "CSV keep the point");
  app.add_option("--plot", s.plot_file,
                 "also draw the residuals of every image into this SVG file: the image frame, "
                 "each point with its id and residual vector (scaled, with a scale bar), "
                 "coloured by |w|; one page per image")
      ->check(output_file());
  app.add_flag("--check", s.check_only,
               "read and validate the file only (no adjustment): report the first error, or "
               "the number of points")
      ->excludes("--json")
      ->excludes("--csv")
      ->excludes("--plot");
}

/// The stopping rule: --max-iterations, --tol-position, --tol-angle.
inline void add_solver_options(CLI::App& app, Settings& s) {
  // At most 10000: each iteration keeps a line of history, and an adjustment that has not
  // converged in 10000 will not.
  app.add_option("--max-iterations", s.options.gauss_newton.max_iterations,
                 "stop after this many iterations (at most 10000)")
      ->capture_default_str()
      ->check(CLI::Range(0, 10000));
  // At most 1 m and 0.01°: a larger tolerance ends the adjustment after its first correction,
  // wherever that left it, and calls it converged.
  app.add_option("--tol-position", s.options.position_tolerance,
                 "converged when every position correction is <= this [m] (at most 1)")
      ->capture_default_str()
      ->check(tolerance(1.0, "m"));
  app.add_option("--tol-angle", s.tol_angle_deg,
                 "... and every angle correction is <= this [degrees] (at most 0.01)")
      ->capture_default_str()
      ->check(tolerance(0.01, "degrees"));
}

/// Quality control and screening: --snooping, --robust, --alpha, --alpha0, --beta, the screening
/// limits, --tau.
inline void add_quality_options(CLI::App& app, Settings& s) {
  app.add_flag("--snooping", s.snooping,
               "iterative data snooping: remove the point with the largest |w| beyond the "
               "critical value, adjust again, until none is left");
  app.add_option("--robust", s.robust,
                 "robust estimation (IRLS) with the weight function huber or danish, then a "
                 "plain adjustment without the rejected points")
      ->check(CLI::IsMember({"huber", "danish"}))
      ->excludes(app.get_option("--snooping"));
  app.add_option("--alpha", s.quality.alpha, "two-sided level of the global chi-square test")
      ->capture_default_str()
      ->check(finite_number() & CLI::Range(1e-12, 0.5));
  app.add_option("--alpha0", s.quality.alpha0, "two-sided level of each observation's test")
      ->capture_default_str()
      ->check(finite_number() & CLI::Range(1e-12, 0.5));
  app.add_option("--beta", s.quality.beta, "power for the minimal detectable bias")
      ->capture_default_str()
      ->check(finite_number() & CLI::Range(0.5, 0.999999));
  app.add_option("--max-removed-share", s.quality.max_removed_share,
                 "screening stops (screening_failed) rather than remove more than this share of "
                 "the points (at least one)")
      ->capture_default_str()
      ->check(finite_number() & CLI::Range(0.0, 1.0));
  app.add_option("--systematic-share", s.quality.systematic_share,
                 "screening stops (screening_failed) when more than this share of the points "
                 "disagree with the closed-form consensus: a systematic error, not blunders")
      ->capture_default_str()
      ->check(finite_number() & CLI::Range(0.0, 1.0));
  app.add_flag("--tau", s.quality.tau_test,
               "test the observations with Pope's tau (a-posteriori sigma0) instead of "
               "Baarda's w");
}

/// The parametric method step by step: --steps, --steps-dir (after the options they exclude).
inline void add_steps_options(CLI::App& app, Settings& s) {
  app.add_flag("--steps", s.steps,
               "print the parametric method step by step after the report: per iteration X0, "
               "L0 = F(X0), Lb, L, A, P, N = AᵀPA, U = AᵀPL, X = −N⁻¹U, Xa; then V, vᵀPv, σ̂0², "
               "ΣXa, ΣLa (the plain model)")
      ->excludes("--json")
      ->excludes("--check")
      ->excludes("--snooping")
      ->excludes("--robust");
  app.add_option("--steps-dir", s.steps_dir,
                 "write every matrix of the steps to this directory as CSV, with steps.m to load "
                 "them in Octave or MATLAB (one image)")
      ->check(output_file())
      ->excludes("--check")
      ->excludes("--snooping")
      ->excludes("--robust");
}

/// COLMAP models: --colmap, --colmap-sigma, --export-colmap.
inline void add_colmap_options(CLI::App& app, Settings& s) {
  auto* colmap =
      app.add_option("--colmap", s.colmap_dir,
                     "resect every registered photo of the COLMAP sparse model in this directory "
                     "(cameras, images and points3D, .bin or .txt) from its 2D-3D matches, "
                     "instead of FILE");
  app.add_option("--colmap-sigma", s.colmap_sigma,
                 "with --colmap: the a-priori standard deviation of its 2D points [px]")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            double v = 0;
            if (CLI::detail::lexical_cast(text, v) && v >= 1e-9 && v <= 1e9) return {};
            return "a standard deviation within [1e-9, 1e9] px is required, not " + text;
          },
          "", "PX"))
      ->needs(colmap);
  app.add_option("--export-colmap", s.export_colmap,
                 "with --colmap: write the model into this directory (created) with the "
                 "adjusted poses of the usable photos, in the format read; cameras and points "
                 "unchanged")
      ->check(output_file())
      ->needs(colmap);
}

/// Every option of resect, in the order of the help text.
inline void add_options(CLI::App& app, Settings& s) {
  describe(app);
  app.add_option("FILE", s.files,
                 "observation files ('-' reads standard input); a file may hold several images, "
                 "each in a block that starts with a line `photo NAME`");
  app.add_option("-j,--jobs", s.jobs, "solve the images in this many threads (0: all cores)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  add_simulate_command(app, s);
  add_output_options(app, s);
  add_solver_options(app, s);
  add_quality_options(app, s);
  add_steps_options(app, s);
  add_colmap_options(app, s);
  app.set_version_flag("--version", "resect " RESECTION_VERSION_STRING);
}

/// `threads` capped at the hardware's threads, with a note on stderr when it was more: more
/// threads than cores only cost memory and, at 10⁵, the limit of processes per user.
inline int capped_threads(int threads, const char* option) {
  const int hardware = resection::hardware_threads();
  if (threads <= hardware) return threads;
  std::cerr << "resect: note: " << option << " " << threads << " is more than the " << hardware
            << " hardware threads; using " << hardware << "\n";
  return hardware;
}

/// Applies the settings that are not the library's options: the angle tolerance in radians,
/// the thread counts capped at the hardware, and the style of the text report.
inline void apply(Settings& s) {
  s.jobs = capped_threads(s.jobs, "-j");
  s.sim_options.threads = capped_threads(s.sim_options.threads, "simulate -j");
  s.options.angle_tolerance = resection::deg_to_rad(s.tol_angle_deg);
  auto& st = style();
  st.angles = s.angles == "gon"   ? Style::Angles::gon
              : s.angles == "rad" ? Style::Angles::rad
              : s.angles == "dms" ? Style::Angles::dms
                                  : Style::Angles::deg;
  st.portuguese = s.lang == "pt";
  st.decimal_comma = s.decimal_comma;
}

}  // namespace resect
