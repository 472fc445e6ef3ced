#pragma once
// The images resect works on: read from the files, solved the way the settings say, in
// parallel, and the exit code of each.

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <deque>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <resection/colmap.hpp>
#include <resection/io.hpp>
#include <resection/resection.hpp>
#include <string>
#include <vector>

#include "georeference.hpp"
#include "outcome.hpp"
#include "settings.hpp"

namespace resect {

/// Exit codes: 0 converged and usable; 1 not converged, singular or otherwise unusable;
/// 2 bad input or usage; 3 a file cannot be read. With several images: the worst of them.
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
  /// The outcome once solved (an image that could not be read has none: 10⁵ unreadable
  /// blocks cost their error messages, not 10⁵ reports).
  std::unique_ptr<Outcome> outcome;
  int exit = kExitOk;
  /// With `crs` or `refraction`: what the ground control and the photo coordinates went
  /// through (null: neither).
  Georeference* geo = nullptr;
  /// `refraction standard`: the data with the photo coordinates corrected (data points here).
  std::unique_ptr<resection::ObservationFile> refracted;
  const Outcome& out() const { return *outcome; }
  /// "FILE" or "FILE, photo NAME": how the reports name the image.
  std::string label() const { return image.empty() ? file : file + ", photo " + image; }
};

/// The files as read, and one job per image of them (the jobs point into `reads`).
struct Inputs {
  std::vector<resection::ImagesResult> reads;
  std::vector<Job> jobs;
  bool blocks = false;  ///< some file holds `photo` blocks
  /// --colmap: the model read (its images are the jobs, in its order).
  std::optional<resection::ColmapModel> colmap;
  /// The Georeference of every image with `crs` or `refraction` (a deque: the jobs point in).
  std::deque<Georeference> geo;
  /// One image of a file without `photo` blocks: its report is not wrapped as one of many.
  bool single() const { return jobs.size() == 1 && !blocks; }
};

/// One job per image of `r` (its data, or the error of its block), from `name`; each named by its
/// `photo` line, or (`all_named`: the photos of a COLMAP model) all by their names. An image
/// with `crs` is converted into its local frame (georeference()) here.
inline void add_image_jobs(resection::ImagesResult& r, const std::string& name, bool all_named,
                           Inputs& in) {
  for (auto& img : r.images) {
    Georeference* geo = nullptr;
    if (img.read.ok() &&
        (!img.read.data.crs.definition.empty() || img.read.data.refraction_line != 0)) {
      geo = &in.geo.emplace_back();
      resection::ReadError e = georeference(img.read.data, name, *geo);
      if (e.kind != resection::ReadError::Kind::none) img.read.error = e;
    }
    Job j;
    j.file = name;
    j.image = all_named ? displayable(img.name) : img.line > 0 ? img.name : std::string();
    j.line = img.line;
    in.blocks = in.blocks || all_named || img.line > 0;
    if (img.read.ok()) {
      j.data = &img.read.data;
      j.geo = geo;
    } else {
      j.error = img.read.error;
      j.error.file = name;
      // a COLMAP image's name in its message, as any name: no control byte reaches a terminal
      if (all_named) j.error.message = displayable(j.error.message);
      j.exit = kExitBadInput;
    }
    in.jobs.push_back(std::move(j));
  }
}

/// Reads every file; each yields its images (one for a file without `photo` lines), or one job
/// with the error when it cannot be read. `in` must not move while its jobs are in use.
inline void read_inputs(const std::vector<std::string>& files, Inputs& in) {
  in.reads.reserve(files.size());
  for (const auto& f : files) {
    // The reports name the file as displayable() text: a name that is not UTF-8 stays legible
    // and keeps JSON, CSV and SVG valid.
    const std::string name = f == "-" ? std::string("<stdin>") : displayable(f);
    in.reads.push_back(f == "-" ? resection::read_images(std::cin, name)
                                : resection::read_image_file(f));
    auto& r = in.reads.back();
    if (!r.ok()) {
      Job j;
      j.file = name;
      j.error = r.error;
      j.error.file = name;
      j.exit = r.error.kind == resection::ReadError::Kind::io ? kExitIo : kExitBadInput;
      in.jobs.push_back(std::move(j));
      continue;
    }
    add_image_jobs(r, name, false, in);
  }
}

/// --colmap DIR: the model's registered images as the jobs (colmap_images(): each a problem, or
/// the error that keeps it from being solved), or one job with the error that keeps the model
/// from being read.
inline void read_colmap_input(const Settings& s, Inputs& in) {
  const std::string name = displayable(s.colmap_dir);
  resection::ColmapRead read = resection::read_colmap(s.colmap_dir);
  if (read.ok() && read.model.images.empty())  // nothing to resect is no success
    read.error = resection::ReadError{resection::ReadError::Kind::parse, name, 0,
                                      "the model has no registered images"};
  if (!read.ok()) {
    Job j;
    j.file = name;
    j.error = read.error;
    j.exit = read.error.kind == resection::ReadError::Kind::io ? kExitIo : kExitBadInput;
    in.jobs.push_back(std::move(j));
    return;
  }
  resection::ColmapProblemOptions options;
  options.sigma_px = s.colmap_sigma;
  in.reads.push_back(resection::colmap_images(read.model, options));
  in.colmap = std::move(read.model);
  add_image_jobs(in.reads.back(), name, true, in);
}

/// A plan (ObservationFile::planned) has no measurements to adjust: outside `resect simulate`
/// each of its images becomes an error that says what to run instead.
inline void refuse_plans(std::vector<Job>& jobs) {
  for (Job& job : jobs) {
    if (job.data == nullptr || !job.data->planned) continue;
    job.error = resection::ReadError{
        resection::ReadError::Kind::parse, job.file, job.data->problem.points.front().line,
        "a plan: its point rows have no photo coordinates (`columns` without `x y`), so there "
        "is nothing to adjust; `resect simulate` predicts the precision of its image"};
    job.data = nullptr;
    job.exit = kExitBadInput;
  }
}

/// Adjusts one image the way the settings say (plain, snooping or robust); sets job.exit.
inline void adjust_job(Job& job, const Settings& s) {
  const auto& data = *job.data;
  resection::Options<double> options = s.options;
  options.allow_upward_view = options.allow_upward_view || data.allow_upward_view;
  job.outcome = std::make_unique<Outcome>();
  Outcome& out = *job.outcome;
  // The reports compute each point's quality record while writing it (PointRecords).
  resection::QualityOptions<double> qoptions = s.quality;
  qoptions.store_points = false;
  out.quality_options = qoptions;
  if (s.snooping) {
    out.mode = Outcome::Mode::snooping;
    out.screening = data.approximation ? resection::data_snooping(data.problem, *data.approximation,
                                                                  options, qoptions)
                                       : resection::data_snooping(data.problem, options, qoptions);
  } else if (!s.robust.empty()) {
    out.mode = Outcome::Mode::robust;
    resection::RobustOptions<double> ro;
    ro.function =
        s.robust == "huber" ? resection::RobustFunction::huber : resection::RobustFunction::danish;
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
    // A fit that gross blunders or a systematic error spoilt is no answer (poor_fit): like every
    // unusable report, it is not tested further.
    resection::reject_spoilt_fit(data.problem, options, qoptions, sc.report);
    sc.quality = resection::assess(data.problem, sc.report, qoptions);
  }
  const auto& report = out.screening.report;
  if (report.status == resection::Status::invalid_input && out.screening.rejected.empty())
    job.exit = kExitBadInput;
  else
    job.exit = report.usable() ? kExitOk : kExitUnusable;
}

/// Solves one image (adjust_job()); with `refraction standard`, again with its photo coordinates
/// corrected for refraction at the orientation of the first adjustment (a second pass moves
/// the orientation by far less than its precision: the correction changes with the nadir
/// angles, which the first pass already has to a fraction of a degree).
inline void solve_job(Job& job, const Settings& s) {
  adjust_job(job, s);
  if (job.geo == nullptr || job.data->refraction_line == 0) return;
  const auto& report = job.out().screening.report;
  if (!report.usable()) return;
  job.refracted = corrected_for_refraction(*job.data, report.estimate, *job.geo);
  if (!job.refracted) {  // heights outside the formula's domain: bad input, no answer
    auto& r = job.outcome->screening.report;
    r.status = resection::Status::invalid_input;
    r.message = job.geo->refusal;
    job.exit = kExitBadInput;
    return;
  }
  job.data = job.refracted.get();
  adjust_job(job, s);
}

/// A progress bar on stderr, redrawn every 50 images from any thread.
class Progress {
 public:
  /// Shown only for many images and when stderr is a terminal.
  explicit Progress(std::size_t total)
      : total_(total), shown_(total > 300 && isatty(STDERR_FILENO) != 0) {}

  /// One more image is done.
  void step() {
    const std::size_t d = ++done_;
    if (!shown_ || (d % 50 != 0 && d != total_)) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (d <= drawn_) return;  // threads finish out of order: never go back
    drawn_ = d;
    const int w = int(40 * d / total_);
    std::fprintf(stderr, "\rresect: [%-40.*s] %zu/%zu images", w,
                 "########################################", d, total_);
    if (d == total_) std::fputc('\n', stderr);
  }

 private:
  std::size_t total_;
  bool shown_;
  std::atomic<std::size_t> done_{0};
  std::mutex mutex_;
  std::size_t drawn_ = 0;  ///< the count last drawn
};

/// Solves every readable image in s.jobs threads (the library's parallel_for()); the jobs keep
/// the input order.
inline void solve_all(std::vector<Job>& jobs, const Settings& s) {
  Progress progress(jobs.size());
  resection::parallel_for(jobs.size(), s.jobs == 0 ? resection::hardware_threads() : s.jobs,
                          [&](std::size_t i) {
                            if (jobs[i].data != nullptr) solve_job(jobs[i], s);
                            progress.step();
                          });
}

}  // namespace resect
