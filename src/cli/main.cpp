// resect: space resection of the images of one or more observation files (see README.md).
//
// Exit codes: 0 converged and usable; 1 not converged, singular or otherwise unusable;
// 2 bad input or usage; 3 a file cannot be read. With several images: the worst of them.

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <resection/io.hpp>
#include <resection/resection.hpp>
#include <string>

#include "plot.hpp"
#include "report.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitUnusable = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitIo = 3;

/// One image to resect: where it came from, what was read, and (after solving) its outcome.
struct Job {
  std::string file;   ///< the file's name as given ("<stdin>" for -)
  std::string image;  ///< the `photo` name; empty for a file without photo lines
  int line = 0;       ///< the photo line
  const resection::ObservationFile* data = nullptr;  ///< null when it could not be read
  resection::ReadError error;                        ///< why not
  resect::Outcome out;
  int exit = kExitOk;
  /// "FILE" or "FILE, photo NAME": how the reports name the image.
  std::string label() const { return image.empty() ? file : file + ", photo " + image; }
};

/// Solves one image the way the options say (plain, snooping or robust); sets job.exit.
void solve_job(Job& job, const resection::Options<double>& options,
               const resection::QualityOptions<double>& quality_options, bool snooping,
               const std::string& robust) {
  const auto& data = *job.data;
  resect::Outcome& out = job.out;
  // The reports compute each point's quality record while writing it (resect::PointRecords).
  resection::QualityOptions<double> qoptions = quality_options;
  qoptions.store_points = false;
  out.quality_options = qoptions;
  if (snooping) {
    out.mode = resect::Outcome::Mode::snooping;
    out.screening = data.approximation ? resection::data_snooping(data.problem, *data.approximation,
                                                                  options, qoptions)
                                       : resection::data_snooping(data.problem, options, qoptions);
  } else if (!robust.empty()) {
    out.mode = resect::Outcome::Mode::robust;
    resection::RobustOptions<double> ro;
    ro.function =
        robust == "huber" ? resection::RobustFunction::huber : resection::RobustFunction::danish;
    out.robust = ro;
    out.screening =
        data.approximation
            ? resection::robust_adjustment(data.problem, *data.approximation, options, qoptions, ro)
            : resection::robust_adjustment(data.problem, options, qoptions, ro);
  } else {
    auto& sc = out.screening;
    // Plain mode: the final problem is data.problem itself (final_problem_of(); no copy), and
    // every point is kept (sc.kept left empty: final_index()).
    sc.report = data.approximation ? resection::solve(data.problem, *data.approximation, options)
                                   : resection::solve(data.problem, options);
    sc.quality = resection::assess(data.problem, sc.report, qoptions);
  }
  const auto& report = out.screening.report;
  if (report.status == resection::Status::invalid_input && out.screening.rejected.empty())
    job.exit = kExitBadInput;
  else
    job.exit = report.usable() ? kExitOk : kExitUnusable;
}

/// The table of all images: one row each (status, σ̂0, the EOP, the largest |w| or |τ|, the
/// RMS of the check points), in input order; angles in the --angles unit.
void print_summary(std::ostream& os, const std::vector<Job>& all) {
  using resect::fmt;
  using resect::tr;
  int usable = 0;
  for (const Job& j : all) usable += j.exit == kExitOk ? 1 : 0;
  os << fmt(tr("\n==== Summary: %zu images, %d usable ====\n"), all.size(), usable);
  os << fmt(
      tr("  (σ̂0: a-posteriori std dev of unit weight; X0 Y0 Z0 [m]; ω φ κ [%s]; max |w|: the\n"
         "  largest test statistic of a photo coordinate; check RMS x, y [mm])\n"),
      resect::angle_unit());
  std::size_t width = 5;
  for (const Job& j : all) width = std::max(width, (j.image.empty() ? j.file : j.image).size());
  const int aw = resect::style().angles == resect::Style::Angles::dms ? 16 : 11;
  auto left = [](const std::string& s, std::size_t w) {  // "%-*s" in code points, not bytes
    std::size_t chars = 0;
    for (const char c : s) chars += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
    return chars >= w ? s : s + std::string(w - chars, ' ');
  };
  os << "  " << left(tr("image"), width) << " " << left(tr("status"), 24)
     << fmt(" %8s %14s %14s %11s", "σ̂0", "X0", "Y0", "Z0")
     << resect::pad_left("ω", std::size_t(aw + 1)) << resect::pad_left("φ", std::size_t(aw + 1))
     << resect::pad_left("κ", std::size_t(aw + 1)) << fmt(" %7s %15s\n", "max|w|", tr("check RMS"));
  for (const Job& j : all) {
    const std::string name = j.image.empty() ? j.file : j.image;
    if (j.data == nullptr) {
      os << "  " << left(name, width) << " " << left(tr("unreadable"), 24) << "  " << j.error.what()
         << "\n";
      continue;
    }
    const auto& r = j.out.screening.report;
    const auto& q = j.out.screening.quality;
    const std::string status = left(tr(resection::to_string(r.status)), 24);
    if (!r.usable()) {
      os << "  " << left(name, width) << " " << status << "\n";
      continue;
    }
    const auto& e = r.estimate;
    const double s0 =
        r.precision.redundancy > 0 ? std::sqrt(r.precision.sigma0_squared) : std::nan("");
    const std::string check = r.check_points.empty()
                                  ? std::string("-")
                                  : fmt("%.4f %.4f", r.check_rms.x(), r.check_rms.y());
    os << "  " << left(name, width) << " " << status
       << fmt(" %8.4f %14.4f %14.4f %11.4f", s0, e.position.x(), e.position.y(), e.position.z())
       << " " << resect::angle_field(e.omega, aw, 6) << " " << resect::angle_field(e.phi, aw, 6)
       << " " << resect::angle_field(e.kappa, aw, 6)
       << fmt(" %7.3f %15s\n", q.computed ? std::abs(q.worst_statistic) : std::nan(""),
              check.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "resect " RESECTION_VERSION_STRING
      ": photogrammetric space resection by the parametric method (collinearity equations,\n"
      "Gauss-Markov model La = F(Xa)). Reads observation files and prints, for every image, the\n"
      "adjusted exterior orientation X0 Y0 Z0 omega phi kappa with its precision.",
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
      "  resect --csv points.csv FILE        also write the point table as CSV\n"
      "  resect -j 2 flight.txt more/*.txt   many images (photo blocks, several files) in 2\n"
      "                                      threads, then a summary table of all of them\n"
      "  resect --plot res.svg flight.txt    residual plot of every image (SVG, one page each)\n"
      "  resect --angles gon FILE            angles in gon (also rad, dms; JSON stays degrees)\n"
      "  resect --lang pt --decimal-comma FILE  relatório em português, vírgula decimal\n"
      "  resect simulate --runs 10000 FILE   how precise will it be? Monte-Carlo of its setup\n"
      "Exit codes: 0 converged, 1 not converged or unusable, 2 bad input or usage,\n"
      "3 the file cannot be read.");
  std::vector<std::string> files;
  bool json = false;
  resection::Options<double> options;
  double tol_angle_deg = resection::rad_to_deg(options.angle_tolerance);
  app.add_option("FILE", files,
                 "observation files ('-' reads standard input); a file may hold several images, "
                 "each in a block that starts with a line `photo NAME`");
  int jobs = 1;
  app.add_option("-j,--jobs", jobs, "solve the images in this many threads (0: all cores)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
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
  std::string csv_file;
  app.add_option("--csv", csv_file,
                 "also write the point table of every image to this CSV file: image, id, x, y, "
                 "vx, vy, r_x, r_y, w_x, w_y, mdb_x, mdb_y, use (mm)");
  std::string angles = "deg", lang = "en", plot_file;
  app.add_option("--angles", angles,
                 "unit of the angles in the text report: deg (degrees, with ° ′ ″ beside the "
                 "EOP), gon, rad or dms (° ′ ″); JSON always gives degrees")
      ->capture_default_str()
      ->check(CLI::IsMember({"deg", "gon", "rad", "dms"}));
  app.add_option("--lang", lang,
                 "language of the text report: en, or pt (Portuguese, with the terms of the "
                 "seed: POE, POI, fotocoordenadas, ...); JSON and CSV do not change")
      ->capture_default_str()
      ->check(CLI::IsMember({"en", "pt"}));
  bool decimal_comma = false;
  app.add_flag("--decimal-comma", decimal_comma,
               "write the numbers of the text report with a decimal comma (153,010); JSON and "
               "CSV keep the point");
  app.add_option("--plot", plot_file,
                 "also draw the residuals of every image into this SVG file: the image frame, "
                 "each point with its id and residual vector (scaled, with a scale bar), "
                 "coloured by |w|; one page per image");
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
  auto& style = resect::style();
  style.angles = angles == "gon"   ? resect::Style::Angles::gon
                 : angles == "rad" ? resect::Style::Angles::rad
                 : angles == "dms" ? resect::Style::Angles::dms
                                   : resect::Style::Angles::deg;
  style.portuguese = lang == "pt";
  style.decimal_comma = decimal_comma;
  const bool simulating = sim->parsed();
  if (simulating) {
    files = {sim_file};
  } else if (files.empty()) {
    std::cerr << "resect: FILE is required\nRun with --help for more information.\n";
    return kExitBadInput;
  }

  try {
    // Read every file; each yields its images (one for a file without `photo` lines).
    std::vector<resection::ImagesResult> reads;
    reads.reserve(files.size());
    std::vector<Job> all;
    bool blocks = false;  // some file holds `photo` blocks
    for (const auto& f : files) {
      const std::string name = f == "-" ? std::string("<stdin>") : f;
      reads.push_back(f == "-" ? resection::read_images(std::cin, name)
                               : resection::read_image_file(f));
      const auto& r = reads.back();
      if (!r.ok()) {
        Job j;
        j.file = name;
        j.error = r.error;
        j.exit = r.error.kind == resection::ReadError::Kind::io ? kExitIo : kExitBadInput;
        all.push_back(std::move(j));
        continue;
      }
      for (const auto& img : r.images) {
        Job j;
        j.file = name;
        j.image = img.line > 0 ? img.name : std::string();
        j.line = img.line;
        blocks = blocks || img.line > 0;
        if (img.read.ok()) {
          j.data = &img.read.data;
        } else {
          j.error = img.read.error;
          j.exit = kExitBadInput;
        }
        all.push_back(std::move(j));
      }
    }
    const bool single = all.size() == 1 && !blocks;

    if (simulating) {
      Job& job = all.front();
      if (all.size() != 1) {
        std::cerr << "resect: " << job.file << ": simulate takes a file of one image, not "
                  << all.size() << "\n";
        return kExitBadInput;
      }
      if (job.data == nullptr) {
        std::cerr << "resect: " << job.error.what() << "\n";
        return job.exit;
      }
      const auto& data = *job.data;
      const auto report = data.approximation
                              ? resection::solve(data.problem, *data.approximation, options)
                              : resection::solve(data.problem, options);
      if (!report.usable()) {
        std::cerr << "resect: " << job.file << ": the adjustment is not usable ("
                  << resection::to_string(report.status) << ": " << report.message
                  << "); simulate takes its orientation as the truth\n";
        return report.status == resection::Status::invalid_input ? kExitBadInput : kExitUnusable;
      }
      resection::Problem<double> truth = data.problem;
      truth.interior = report.interior;  // self-calibration: the adjusted interior as the truth
      sim_options.alpha = qoptions.alpha;
      const auto s = resection::simulate(truth, report.estimate, sim_options, options);
      if (!s.ok()) {
        std::cerr << "resect: " << job.file << ": " << resection::to_string(s.status) << ": "
                  << s.message << "\n";
        return kExitUnusable;
      }
      resect::print_simulation(std::cout, job.file, data, sim_options, s);
      return kExitOk;
    }

    int worst = kExitOk;
    if (check_only) {
      for (Job& job : all) {
        if (job.data != nullptr) {
          const resection::Validation v = resection::validate(job.data->problem);
          if (!v.ok) {
            job.error = {resection::ReadError::Kind::parse, job.label(), 0, v.message};
            job.exit = kExitBadInput;
          }
        }
        if (job.exit != kExitOk) {
          std::cerr << "resect: "
                    << (job.data ? job.error.file + ": " + job.error.message : job.error.what())
                    << "\n";
        } else {
          std::cout << job.label() << ": " << job.data->problem.points.size() << " control points, "
                    << job.data->problem.check_points.size() << " check points: ok\n";
        }
        worst = std::max(worst, job.exit);
      }
      return worst;
    }

    // Solve every readable image, in `jobs` threads (the library's parallel_for()); the output
    // keeps the input order. A progress bar on a terminal's stderr for many images.
    const bool progress = all.size() > 300 && isatty(STDERR_FILENO) != 0;
    std::atomic<std::size_t> done{0};
    std::mutex progress_mutex;
    std::size_t shown = 0;  // the count last drawn (threads finish out of order: never go back)
    resection::parallel_for(
        all.size(), jobs == 0 ? resection::hardware_threads() : jobs, [&](std::size_t i) {
          if (all[i].data != nullptr) solve_job(all[i], options, qoptions, snooping, robust);
          const std::size_t d = ++done;
          if (progress && (d % 50 == 0 || d == all.size())) {
            std::lock_guard<std::mutex> lock(progress_mutex);
            if (d <= shown) return;
            shown = d;
            const int w = int(40 * d / all.size());
            std::fprintf(stderr, "\rresect: [%-40.*s] %zu/%zu images", w,
                         "########################################", d, all.size());
            if (d == all.size()) std::fputc('\n', stderr);
          }
        });

    for (std::size_t k = 0; k < all.size(); ++k) {
      const Job& job = all[k];
      worst = std::max(worst, job.exit);
      if (job.data == nullptr) {  // unreadable: the file or the image's block
        std::cerr << "resect: " << job.error.what() << "\n";
        if (json && !single) {
          nlohmann::ordered_json j;
          j["file"] = job.file;
          j["image"] = job.image.empty() ? nlohmann::ordered_json(nullptr)
                                         : nlohmann::ordered_json(job.image);
          j["status"] = "invalid_input";
          j["usable"] = false;
          j["error"] = job.error.what();
          std::cout << j.dump() << "\n";
        }
        continue;
      }
      const auto& report = job.out.screening.report;
      if (job.exit == kExitBadInput) {
        std::cerr << "resect: " << job.label() << ": " << report.message << "\n";
        if (single) return kExitBadInput;
      }
      if (json) {
        auto j = resect::json_report(job.label(), *job.data, job.out);
        if (single) {
          std::cout << j.dump(2) << "\n";
        } else {
          nlohmann::ordered_json line;
          line["file"] = job.file;
          line["image"] = job.image.empty() ? nlohmann::ordered_json(nullptr)
                                            : nlohmann::ordered_json(job.image);
          for (auto it = j.begin(); it != j.end(); ++it) line[it.key()] = std::move(it.value());
          std::cout << line.dump() << "\n";
        }
      } else {
        if (!single)
          std::cout << (k > 0 ? "\n" : "")
                    << resect::fmt(resect::tr("==== Image %zu of %zu: %s"), k + 1, all.size(),
                                   job.label().c_str())
                    << (job.line > 0 ? resect::fmt(resect::tr(" (line %d)"), job.line) : "")
                    << " ====\n\n";
        resect::print_text_report(std::cout, job.label(), *job.data, options, job.out);
      }
      if (job.exit == kExitUnusable)
        std::cerr << "resect: " << job.label() << ": " << resection::to_string(report.status)
                  << ": " << report.message << "\n";
    }
    if (!single && !json) print_summary(std::cout, all);
    if (!plot_file.empty()) {
      std::vector<resect::PlotPage> pages;
      for (const Job& job : all)
        pages.push_back({job.label(), job.data, &job.out, job.data ? "" : job.error.what()});
      std::ofstream svg(plot_file, std::ios::binary);
      if (svg) resect::write_svg(svg, pages);
      if (!svg.flush()) {
        std::cerr << "resect: " << plot_file << ": cannot write the SVG file\n";
        worst = std::max(worst, kExitIo);
      }
    }
    if (!csv_file.empty()) {
      std::ofstream csv(csv_file, std::ios::binary);
      if (csv) csv << resect::kCsvHeader;
      for (const Job& job : all)
        if (csv && job.data != nullptr)
          resect::write_csv_rows(csv, job.image.empty() ? job.file : job.image, *job.data, job.out);
      if (!csv.flush()) {
        std::cerr << "resect: " << csv_file << ": cannot write the CSV file\n";
        worst = std::max(worst, kExitIo);
      }
    }
    return worst;
  } catch (const std::bad_alloc&) {
    std::cerr << "resect: out of memory\n";
    return kExitIo;
  } catch (const std::exception& e) {
    std::cerr << "resect: " << e.what() << "\n";
    return kExitBadInput;
  }
}
