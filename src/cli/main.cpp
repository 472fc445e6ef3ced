// resect: space resection of the images of one or more observation files (see README.md and
// docs/cli.md). Exit codes: jobs.hpp.

#include <sys/stat.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <resection/io.hpp>
#include <resection/resection.hpp>
#include <string>
#include <vector>

#include "csv_report.hpp"
#include "jobs.hpp"
#include "json_report.hpp"
#include "plot.hpp"
#include "settings.hpp"
#include "simulation_report.hpp"
#include "steps.hpp"
#include "summary.hpp"
#include "text_report.hpp"

namespace {

using resect::Job;
using resect::kExitBadInput;
using resect::kExitIo;
using resect::kExitOk;
using resect::kExitUnusable;

/// Parses the command line; an exit code when resect is to stop (help, version, a usage error).
std::optional<int> parse(CLI::App& app, int argc, char** argv) {
  // `--csv=` (a script's `--csv=$OUT` with OUT unset): CLI11 would take the next argument, an
  // input file, as the file to write.
  for (int i = 1; i < argc; ++i)
    for (const char* option : {"--csv=", "--plot=", "--steps-dir="})
      if (std::strcmp(argv[i], option) == 0) {
        std::cerr << "resect: " << option
                  << ": an empty name: name the file (or directory) to "
                     "write\n";
        return kExitBadInput;
      }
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
  return std::nullopt;
}

/// The options of resect that simulate does not use, given with it (empty when none): an
/// option that would be ignored is refused instead.
std::string unused_by_simulate(const resect::Settings& s) {
  if (!s.csv_file.empty()) return "--csv";
  if (!s.plot_file.empty()) return "--plot";
  if (s.snooping) return "--snooping";
  if (!s.robust.empty()) return "--robust";
  if (s.check_only) return "--check";
  if (s.steps) return "--steps";
  if (!s.steps_dir.empty()) return "--steps-dir";
  if (s.angles != "deg") return "--angles";
  if (s.lang != "en") return "--lang";
  return {};
}

/// Why an image of `resect simulate` was not simulated: its status and message, and the exit
/// code.
struct SimulationFailure {
  int exit = kExitOk;
  std::string status;
  std::string message;  ///< "FILE[, photo NAME][:LINE]: what is wrong"
};

/// One image of `resect simulate`: adjusts it (or takes a plan's pose), takes that orientation
/// as the truth and writes the predicted against the empirical precision of noisy realisations
/// (text, or JSON: indented for a single image, else one line). What kept it from being
/// simulated, if anything.
SimulationFailure simulate_image(const Job& job, resect::Settings& s, bool single) {
  if (job.data == nullptr) return {job.exit, "invalid_input", job.error.what()};
  const auto& data = *job.data;
  if (data.planned && !data.problem.sigma_given)
    return {kExitBadInput, "invalid_input",
            job.label() +
                ": a plan needs `sigma`, the precision its photo measurements will have: "
                "without it nothing can be predicted"};
  if (data.refraction_line != 0)
    std::cerr << "resect: " << job.label()
              << ": note: simulate does not apply `refraction standard` (line "
              << data.refraction_line << "): the precision it predicts does not depend on it\n";
  auto report = data.approximation ? resection::solve(data.problem, *data.approximation, s.options)
                                   : resection::solve(data.problem, s.options);
  // a fit spoilt by blunders or a systematic error is no truth to simulate around
  resection::reject_spoilt_fit(data.problem, s.options, s.quality, report);
  if (!report.usable())
    return {report.status == resection::Status::invalid_input ? kExitBadInput : kExitUnusable,
            resection::to_string(report.status),
            job.label() + ": the adjustment is not usable (" + resection::to_string(report.status) +
                ": " + report.message + "); simulate takes its orientation as the truth"};
  resection::Problem<double> truth = data.problem;
  truth.interior = report.interior;  // self-calibration: the adjusted interior as the truth
  if (report.relative_precision) {
    // Without sigma the noise is the data's own: σ̂0 times the unit weights' σ.
    truth.image_sigma *= std::sqrt(report.precision.sigma0_squared);
    truth.sigma_given = true;
  }
  s.sim_options.alpha = s.quality.alpha;
  const auto sim = resection::simulate(truth, report.estimate, s.sim_options, s.options);
  if (!sim.ok())
    return {kExitUnusable, resection::to_string(sim.status),
            job.label() + ": " + resection::to_string(sim.status) + ": " + sim.message};
  const auto reliability =
      resect::predicted_reliability(truth, report.estimate, s.options, s.quality);
  if (s.json)
    std::cout << resect::json_text(resect::simulation_json(job.file, job.image, data, s.sim_options,
                                                           sim, reliability),
                                   single ? 2 : -1)
              << "\n";
  else {
#ifdef RESECTION_HAVE_GEODESY
    if (job.geo != nullptr) resect::print_frame_note(std::cout, *job.geo);
#endif
    resect::print_simulation(std::cout, job.label(), data, s.sim_options, sim, reliability, truth);
  }
  return {};
}

/// `resect simulate FILE`: simulate_image() for every image of FILE, under a heading each when
/// there are several (JSON: one line each, JSON Lines); an image not simulated has its error on
/// stderr, under its heading, and in the JSON an object with it; the worst exit code.
int run_simulation(const std::vector<Job>& all, resect::Settings& s) {
  if (const std::string unused = unused_by_simulate(s); !unused.empty()) {
    std::cerr << "resect: simulate does not take " << unused
              << " (it writes its own report: text, or --json)\n";
    return kExitBadInput;
  }
  const bool single = all.size() == 1;
  int worst = kExitOk;
  for (std::size_t k = 0; k < all.size(); ++k) {
    const Job& job = all[k];
    if (!single && !s.json)
      std::cout << (k > 0 ? "\n" : "") << "==== Image " << k + 1 << " of " << all.size() << ": "
                << job.label() << " ====\n\n";
    const SimulationFailure failure = simulate_image(job, s, single);
    if (failure.exit == kExitOk) continue;
    worst = std::max(worst, failure.exit);
    std::cerr << "resect: " << failure.message << "\n";
    if (!s.json && !single) std::cout << "not simulated: " << failure.message << "\n";
    if (s.json)  // a JSON reader sees why there is no simulation
      std::cout << resect::json_text(resect::error_json(job.file, job.image, "simulate",
                                                        failure.status, failure.message),
                                     single ? 2 : -1)
                << "\n";
  }
  return worst;
}

/// --check: reads every image without adjusting it (the reader validates what the solver
/// needs); prints the first error of each, or its number of points.
int run_check(const std::vector<Job>& all) {
  int worst = kExitOk;
  for (const Job& job : all) {
    if (job.exit != kExitOk)
      std::cerr << "resect: " << job.error.what() << "\n";
    else
      std::cout << job.label() << ": " << job.data->problem.points.size() << " control points, "
                << job.data->problem.check_points.size() << " check points: ok"
                << (job.data->planned ? " (a plan, for resect simulate)\n" : "\n");
    worst = std::max(worst, job.exit);
  }
  return worst;
}

/// The JSON of what an image with `crs` or `refraction` went through: "refraction" and
/// "georeference" (the results in the CRS).
void add_georeference_json(nlohmann::ordered_json& j, const Job& job) {
  const resect::Georeference& g = *job.geo;
  if (g.refracted)
    j["refraction"] = {
        {"model", "standard atmosphere"},
        {"camera_height_m", g.camera_height},
        {"mean_ground_height_m", g.ground_height},
        {"K_microrad", resection::refraction_constant(g.camera_height, g.ground_height) * 1e6},
        {"largest_correction_mm", g.largest_correction}};
#ifdef RESECTION_HAVE_GEODESY
  const auto& r = job.out().screening.report;
  if (g.frame) j["georeference"] = resect::georeference_json(r, resect::shown_covariance(r), g);
#endif
}

/// The JSON of one solved image, of the same shape for one image and many: one indented object
/// for a single image, else one line (JSON Lines).
void write_json(const Job& job, bool single) {
  auto j = resect::json_report(job.label(), resect::json_head(job.file, job.image), *job.data,
                               job.out());
  if (job.geo != nullptr) add_georeference_json(j, job);
  resect::write_json_report(std::cout, j, *job.data, job.out(), single ? 2 : -1);
  std::cout << "\n";
}

/// The text report of image k of n, under a heading when there are several.
void write_text(const Job& job, std::size_t k, std::size_t n, bool single,
                const resection::Options<double>& options) {
  if (!single)
    std::cout << (k > 0 ? "\n" : "")
              << resect::fmt(resect::tr("==== Image %zu of %zu: %s"), k + 1, n, job.label().c_str())
              << (job.line > 0 ? resect::fmt(resect::tr(" (line %d)"), job.line) : "")
              << " ====\n\n";
#ifdef RESECTION_HAVE_GEODESY
  if (job.geo != nullptr) resect::print_frame_note(std::cout, *job.geo);
#endif
  resect::print_text_report(std::cout, job.label(), *job.data, options, job.out());
  if (job.geo == nullptr) return;
  resect::print_refraction(std::cout, *job.geo);
#ifdef RESECTION_HAVE_GEODESY
  const auto& r = job.out().screening.report;
  resect::print_georeference(std::cout, r, resect::shown_covariance(r), *job.geo);
#endif
}

/// Why the steps of an image cannot be shown although its model is the plain one (empty when
/// they can): its adjustment never started, or made no iteration.
std::string steps_not_taken(const Job& job, const resection::Options<double>& options) {
  if (!job.out().screening.report.approximation.to_vector().allFinite())
    return resect::tr("the adjustment did not start (see the status)");
  if (options.gauss_newton.max_iterations < 1)
    return resect::tr("no iteration was made (--max-iterations 0)");
  return {};
}

/// --steps: the parametric method step by step after the text report of a read image, from the
/// start its adjustment used.
void write_steps(const Job& job, const resect::Settings& s) {
  if (const std::string why = resect::steps_refusal(job.data->problem); !why.empty()) {
    std::cout << resect::fmt(resect::tr("\nThe parametric method step by step: not shown: %s; "
                                        "the steps are those of the plain model (the six "
                                        "exterior parameters, fixed control, no distortion)\n"),
                             why.c_str());
    return;
  }
  if (const std::string why = steps_not_taken(job, s.options); !why.empty()) {
    std::cout << resect::fmt(resect::tr("\nThe parametric method step by step: not shown: %s\n"),
                             why.c_str());
    return;
  }
  const auto& r = job.out().screening.report;
  resect::print_steps(std::cout, job.data->problem,
                      resect::parametric_steps(job.data->problem, r.approximation, s.options));
}

/// --steps-dir, before anything is written: the error when the inputs are not one readable image
/// of the plain model (empty when they are).
std::string steps_dir_refusal(const std::vector<Job>& all) {
  if (all.size() != 1)
    return "--steps-dir writes the steps of one image, not " + std::to_string(all.size());
  const Job& job = all.front();
  if (job.data == nullptr) return {};  // its error is the report's
  if (const std::string why = resect::steps_refusal(job.data->problem); !why.empty())
    return job.label() + ": --steps-dir: " + why + "; the steps are those of the plain model";
  return {};
}

/// --steps-dir: the matrices of the steps of the only image as CSV; the exit code (of the
/// image, when its adjustment never started: a note says the steps were not written).
int write_steps_dir(const Job& job, const std::string& dir,
                    const resection::Options<double>& options) {
  if (job.data == nullptr) return job.exit;
  if (const std::string why = steps_not_taken(job, options); !why.empty()) {
    std::cerr << "resect: " << job.label() << ": --steps-dir: not written: " << why << "\n";
    return job.exit;
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const auto& r = job.out().screening.report;
  const std::string failed = resect::write_steps_dir(
      dir, job.data->problem,
      resect::parametric_steps(job.data->problem, r.approximation, options));
  if (failed.empty()) return job.exit;
  std::cerr << "resect: " << failed << ": cannot write the steps"
            << (ec ? " (" + ec.message() + ")" : std::string()) << "\n";
  return kExitIo;
}

/// The report of every image on stdout, its errors on stderr, then the summary table of
/// several; the worst exit code. A single image whose input the solver refused: its error (and
/// with --json its report, whose status says so), and *stop (no CSV and no plot are written).
int write_reports(const std::vector<Job>& all, const resect::Settings& s, bool single, bool colmap,
                  bool* stop) {
  int worst = kExitOk;
  for (std::size_t k = 0; k < all.size(); ++k) {
    const Job& job = all[k];
    worst = std::max(worst, job.exit);
    if (job.data == nullptr) {  // unreadable: the file or the image's block
      std::cerr << "resect: " << job.error.what() << "\n";
      if (s.json)  // the error in the output too: a JSON reader sees why there is no report
        std::cout << resect::json_text(resect::error_json(job.file, job.image, nullptr,
                                                          "invalid_input", job.error.what()),
                                       single ? 2 : -1)
                  << "\n";
      continue;
    }
    const auto& report = job.out().screening.report;
    // translated before the line starts (RESECT_STRICT_LANG names what has no translation)
    const std::string message = resect::tr_message(report.message);
    if (job.exit == kExitBadInput) {
      std::cerr << "resect: " << job.label() << ": " << message << "\n";
      if (single) {
        if (s.json) write_json(job, true);
        *stop = true;
        return kExitBadInput;
      }
    }
    if (s.json)
      write_json(job, single);
    else
      write_text(job, k, all.size(), single, s.options);
    if (s.steps) write_steps(job, s);
    if (job.exit == kExitUnusable)
      std::cerr << "resect: " << job.label() << ": " << resection::to_string(report.status) << ": "
                << message << "\n";
  }
  if (!single && !s.json)
    colmap ? resect::print_colmap_summary(std::cout, all) : resect::print_summary(std::cout, all);
  return worst;
}

/// --plot: the residual plot of every image, one SVG page each; kExitIo when it cannot be
/// written.
int write_plot(const std::vector<Job>& all, const std::string& file) {
  std::vector<resect::PlotPage> pages;
  for (const Job& job : all)
    pages.push_back({job.label(), job.data, job.outcome.get(), job.data ? "" : job.error.what()});
  std::ofstream svg(file, std::ios::binary);
  if (svg) resect::write_svg(svg, pages);
  if (svg.flush()) return kExitOk;
  std::cerr << "resect: " << file << ": cannot write the SVG file\n";
  return kExitIo;
}

/// --csv: the point table of every readable image; kExitIo when it cannot be written.
int write_csv(const std::vector<Job>& all, const std::string& file) {
  std::ofstream csv(file, std::ios::binary);
  if (csv) csv << resect::kCsvHeader;
  for (const Job& job : all)
    if (csv && job.data != nullptr)
      resect::write_csv_rows(csv, job.file, job.image, *job.data, job.out());
  if (csv.flush()) return kExitOk;
  std::cerr << "resect: " << file << ": cannot write the CSV file\n";
  return kExitIo;
}

/// --export-colmap: the model read with the adjusted pose of every usable photo (the others keep
/// the stored one, and a note says how many), written in the format read; kExitIo when it
/// cannot be written.
int export_colmap(const resection::ColmapModel& model, const std::vector<Job>& jobs,
                  const std::string& dir) {
  resection::ColmapModel out = model;
  std::size_t kept = 0;
  for (std::size_t k = 0; k < jobs.size() && k < out.images.size(); ++k) {
    const Job& job = jobs[k];
    if (job.data == nullptr || !job.out().screening.report.usable()) {
      ++kept;
      continue;
    }
    const auto pose = resection::to_colmap(job.out().screening.report.estimate);
    out.images[k].qvec << pose.qvec.w(), pose.qvec.x(), pose.qvec.y(), pose.qvec.z();
    out.images[k].tvec = pose.tvec;
  }
  // A model of the other format there would be read instead of this one (COLMAP and resect
  // read .bin before .txt): refused rather than left stale beside it.
  for (const char* name : {"cameras", "images", "points3D"}) {
    const auto other =
        std::filesystem::path(dir) / (std::string(name) + (out.binary ? ".txt" : ".bin"));
    std::error_code exists;
    if (std::filesystem::exists(other, exists)) {
      std::cerr << "resect: --export-colmap: " << other.string()
                << " is there: a model of the other format would be read instead of the one "
                   "written (.bin before .txt); remove it or choose another directory\n";
      return kExitBadInput;
    }
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const std::string failed = resection::write_colmap(out, dir);
  if (!failed.empty()) {
    std::cerr << "resect: --export-colmap: " << failed
              << (ec ? " (" + ec.message() + ")" : std::string()) << "\n";
    return kExitIo;
  }
  if (kept > 0)
    std::cerr << "resect: --export-colmap: " << kept << " of " << jobs.size()
              << " photos are not usable and keep the stored pose\n";
  return kExitOk;
}

/// Reads, solves and reports; the exit code.
int run(resect::Settings& s) {
  resect::Inputs in;
  if (!s.colmap_dir.empty())
    resect::read_colmap_input(s, in);
  else
    resect::read_inputs(s.files, in);
  if (s.simulate->parsed()) return run_simulation(in.jobs, s);
  if (s.check_only) return run_check(in.jobs);
  resect::refuse_plans(in.jobs);
  resect::solve_all(in.jobs, s);
  if (!s.steps_dir.empty())
    if (const std::string refused = steps_dir_refusal(in.jobs); !refused.empty()) {
      std::cerr << "resect: " << refused << "\n";
      return kExitBadInput;
    }
  bool stop = false;
  int worst = write_reports(in.jobs, s, in.single(), bool(in.colmap), &stop);
  // Nothing read, nothing to tabulate or draw: no header-only CSV over a good one.
  const bool none_read = std::none_of(in.jobs.begin(), in.jobs.end(),
                                      [](const Job& job) { return job.data != nullptr; });
  if (stop || none_read) return worst;
  if (!s.plot_file.empty()) worst = std::max(worst, write_plot(in.jobs, s.plot_file));
  if (!s.csv_file.empty()) worst = std::max(worst, write_csv(in.jobs, s.csv_file));
  if (!s.steps_dir.empty())
    worst = std::max(worst, write_steps_dir(in.jobs.front(), s.steps_dir, s.options));
  if (!s.export_colmap.empty() && in.colmap)
    worst = std::max(worst, export_colmap(*in.colmap, in.jobs, s.export_colmap));
  return worst;
}

/// `exit`, or kExitIo when standard output or standard error could not be written (a full
/// device, a closed descriptor, a broken pipe): a report that did not arrive is no success.
int checked_output(int exit) {
  std::cout.flush();
  if (!std::cout) {
    std::cerr << "resect: standard output: cannot write the report (the device is full, or "
                 "the output is closed); what was written is incomplete\n";
    exit = std::max(exit, kExitIo);
  }
  if (!std::cerr.flush()) exit = std::max(exit, kExitIo);
  return exit;
}

/// The file behind `path` (device, inode), or none when it does not exist.
std::optional<std::pair<dev_t, ino_t>> file_id(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) return std::nullopt;
  return std::make_pair(st.st_dev, st.st_ino);
}

/// Whether paths a and b name one file: the same text, the same resolved path (also for a file
/// not written yet; a path that cannot be resolved is compared as written), or the same device
/// and inode (a hard link).
bool same_file(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  std::error_code ea, eb;
  const fs::path pa = fs::weakly_canonical(a, ea), pb = fs::weakly_canonical(b, eb);
  const auto ia = file_id(a);
  return a == b || (!ea && !eb && pa == pb) || (ia && ia == file_id(b));
}

/// --colmap and --export-colmap against the other outputs: the export directory that is the
/// model's, --csv or --plot naming a file of the model read or of the export, or the export
/// directory itself (each would overwrite the other). The message, or empty.
std::string colmap_clash(const resect::Settings& s) {
  namespace fs = std::filesystem;
  if (s.colmap_dir.empty()) return {};
  if (!s.export_colmap.empty() && same_file(s.export_colmap, s.colmap_dir))
    return "--export-colmap " + s.export_colmap +
           ": is the directory of the model read (--colmap); it would be overwritten";
  const char* names[] = {"cameras.txt", "images.txt", "points3D.txt",
                         "cameras.bin", "images.bin", "points3D.bin"};
  for (const auto* out : {&s.csv_file, &s.plot_file}) {
    if (out->empty()) continue;
    const char* option = out == &s.csv_file ? "--csv " : "--plot ";
    if (!s.export_colmap.empty() && same_file(*out, s.export_colmap))
      return option + *out + ": is the directory of --export-colmap";
    for (const char* name : names) {
      if (same_file(*out, (fs::path(s.colmap_dir) / name).string()))
        return option + *out + ": is a file of the COLMAP model read; it would be overwritten";
      if (!s.export_colmap.empty() && same_file(*out, (fs::path(s.export_colmap) / name).string()))
        return option + *out + ": is a file --export-colmap writes";
    }
  }
  return {};
}

/// The settings' output files that are also input files: refused before anything is written
/// (--csv or --plot given the observation file, also behind `-`, would overwrite it; the two
/// given one file would overwrite each other). The message, or empty.
std::string output_over_input(const resect::Settings& s) {
  if (!s.csv_file.empty() && !s.plot_file.empty() && same_file(s.csv_file, s.plot_file))
    return "--csv and --plot name the same file " + s.csv_file;
  if (const std::string e = colmap_clash(s); !e.empty()) return e;
  for (const auto* out : {&s.csv_file, &s.plot_file})
    if (!out->empty() && !s.steps_dir.empty() && same_file(*out, s.steps_dir))
      return "--steps-dir " + s.steps_dir + " is the file of " +
             (out == &s.csv_file ? "--csv" : "--plot");
  struct stat in {};
  const bool stdin_file = fstat(STDIN_FILENO, &in) == 0;
  for (const auto* out : {&s.csv_file, &s.plot_file}) {
    if (out->empty()) continue;
    for (const std::string& name : s.files) {
      const bool same = name == "-"
                            ? stdin_file && file_id(*out) == std::make_pair(in.st_dev, in.st_ino)
                            : same_file(*out, name);
      if (same)
        return (out == &s.csv_file ? "--csv " : "--plot ") + *out + ": is the input file " +
               (name == "-" ? std::string("(standard input)") : name) + "; it would be overwritten";
    }
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  // A reader that went away (`resect FILE | head`) is a failed write (exit 3), not SIGPIPE.
  std::signal(SIGPIPE, SIG_IGN);
  CLI::App app{"", "resect"};
  resect::Settings s;
  resect::add_options(app, s);
  std::ios::sync_with_stdio(false);  // the report of 10⁶ points: no per-call sync with stdio
  if (const auto exit = parse(app, argc, argv)) return checked_output(*exit);
  resect::apply(s);
  if (s.simulate->parsed()) {
    if (!s.files.empty()) {  // the files after simulate's FILE land among resect's
      std::cerr << "resect: simulate takes one FILE (its photo blocks are its images), not also "
                << s.files.front() << "\n";
      return checked_output(kExitBadInput);
    }
    s.files = {s.sim_file};
    if (!s.colmap_dir.empty()) {
      std::cerr << "resect: simulate takes FILE, not --colmap\n";
      return checked_output(kExitBadInput);
    }
  } else if (!s.colmap_dir.empty() && !s.files.empty()) {
    std::cerr << "resect: --colmap reads the photos of a COLMAP model instead of FILE: give one "
                 "or the other, not also "
              << s.files.front() << "\n";
    return checked_output(kExitBadInput);
  } else if (s.files.empty() && s.colmap_dir.empty()) {
    std::cerr << "resect: FILE (or --colmap DIR) is required\nRun with --help for more "
                 "information.\n";
    return kExitBadInput;
  }
  const std::string clash = output_over_input(s);
  if (!clash.empty()) {
    std::cerr << "resect: " << clash << "\n";
    return checked_output(kExitBadInput);
  }
  try {
    return checked_output(run(s));
  } catch (const std::bad_alloc&) {
    std::cerr << "resect: out of memory\n";
    return kExitIo;
  } catch (const std::exception& e) {
    std::cerr << "resect: " << e.what() << "\n";
    return kExitBadInput;
  }
}
