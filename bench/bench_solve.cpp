// resection-bench: times resection and, when CMake found them, the peers a user would pick
// instead (OpenCV solvePnP SOLVEPNP_ITERATIVE, Ceres with an analytic cost and
// DENSE_NORMAL_CHOLESKY, ceres::TinySolver) on the same problems from the same approximation,
// and prints each solver's difference from a long-double reference solution next to its time.
// A plain steady_clock harness: medians over repetitions, the solvers of a problem timed in
// interleaved rounds (but those of 10⁶ points, each in a child process for its memory), on one
// CPU, the fastest by a probe of each (pinned on Linux; but the parallel batch).
//
//   cmake --preset release && cmake --build --preset release && build/release/bench/resection-bench
//   build/release/bench/resection-bench --json      # an array of {case, solver, median_us, ...}
//   build/release/bench/resection-bench --quick     # smaller cases (a smoke test, seconds)
//   build/release/bench/resection-bench --no-pin    # let the scheduler place every case

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#if defined(__linux__)
#include <sched.h>
#endif

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <resection/batch.hpp>
#include <resection/colmap.hpp>
#include <resection/detail/kernels/switches.hpp>
#include <resection/resection.hpp>
#include <string>
#include <vector>

#include "peers.hpp"
#include "reference.hpp"
#include "support/exercise.hpp"
#include "support/scenes.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using bench::Pose;
using EO = resection::ExteriorOrientation<double>;

volatile double sink = 0;  // keeps the optimiser from dropping the solves

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;  // Linux: KiB
}

double current_rss_mib() {
  long pages = 0, resident = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return double(resident) * double(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Median over repetitions of the time of one call [µs]: `inner` calls per repetition, chosen so
// that a repetition lasts about 20 ms, and as many repetitions (3 to 15) as fit in `budget_s`.
template <class F>
double median_us(F&& f, double budget_s = 2.0) {
  auto t0 = Clock::now();
  f();  // warm-up, and a first estimate
  const double once = std::max(seconds_since(t0), 1e-8);
  const int inner = std::max(1, int(0.02 / once));
  const int reps = std::clamp(int(budget_s / (once * inner)), 3, 15);
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) {
    t0 = Clock::now();
    for (int i = 0; i < inner; ++i) f();
    t.push_back(seconds_since(t0) * 1e6 / inner);
  }
  std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
  return t[t.size() / 2];
}

// Medians [µs] of several functions timed in interleaved rounds: each round times every function
// once (`inner` calls of it, about 20 ms), so that a change of the machine's speed during the
// run (a virtual machine's neighbours) affects all of them alike and their ratios stay
// comparable; 3 to 15 rounds, as many as fit in budget_s per function.
std::vector<double> interleaved_median_us(const std::vector<std::function<void()>>& fs,
                                          double budget_s = 2.0) {
  std::vector<int> inner;
  double round_s = 0;
  for (const auto& f : fs) {
    const auto t0 = Clock::now();
    f();  // warm-up, and a first estimate
    const double once = std::max(seconds_since(t0), 1e-8);
    inner.push_back(std::max(1, int(0.02 / once)));
    round_s += once * inner.back();
  }
  const int rounds = std::clamp(int(budget_s * double(fs.size()) / round_s), 3, 15);
  std::vector<std::vector<double>> t(fs.size());
  for (int r = 0; r < rounds; ++r)
    for (std::size_t k = 0; k < fs.size(); ++k) {
      const auto t0 = Clock::now();
      for (int i = 0; i < inner[k]; ++i) fs[k]();
      t[k].push_back(seconds_since(t0) * 1e6 / inner[k]);
    }
  std::vector<double> medians;
  for (auto& tk : t) {
    std::nth_element(tk.begin(), tk.begin() + tk.size() / 2, tk.end());
    medians.push_back(tk[tk.size() / 2]);
  }
  return medians;
}

struct Row {
  std::string case_name, solver;
  double median_us = NAN, diff_m = NAN, diff_deg = NAN, peak_rss_mib = NAN, input_rss_mib = NAN;
  double min_us = NAN;  // batch and CLI: the fastest repetition
  int failures = 0;     // batch: problems without a usable answer
  int threads = 1;
};

// The machine's speed, for reading absolute numbers: a chain of 2·10⁸ dependent integer
// additions (one per cycle on x86-64 cores) timed, in GHz; NaN elsewhere. A virtual machine's
// speed can change by tens of per cent from one second to the next; each probe is printed with
// the cases it brackets.
double clock_probe_ghz() {
#if defined(__GNUC__) && defined(__x86_64__)
  const long n = 200000000;
  long x = 0;
  const auto t0 = Clock::now();
  for (long i = 0; i < n; ++i) __asm__ volatile("add $1, %0" : "+r"(x));
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  sink = sink + double(x);
  return double(n) / s * 1e-9;
#else
  return NAN;
#endif
}

// CPU affinity (Linux; elsewhere nothing is pinned). A virtual machine's CPUs need not run at
// the same speed (this one's: 3.3 GHz and 1.9–2.3 GHz by the probe at one moment, the other
// way round minutes later), and the scheduler moves a thread between them: so each group of
// single-thread cases (every solver, the CLI's child processes too) runs pinned to the CPU a
// probe just found fastest, and the parallel batch on all of them.
struct Cpus {
  std::vector<int> all;     // the CPUs this process may run on
  std::vector<double> ghz;  // the probe on each
  int fastest = -1;         // the one the single-thread cases run on (−1: none pinned)
};
Cpus cpus;
Cpus batch_cpus;  // as they were found before the batch case

// Runs the calling thread (and the threads and processes it starts) on these CPUs only.
bool run_on(const std::vector<int>& which) {
#if defined(__linux__)
  cpu_set_t set;
  CPU_ZERO(&set);
  for (int c : which) CPU_SET(c, &set);
  return sched_setaffinity(0, sizeof set, &set) == 0;
#else
  (void)which;
  return false;
#endif
}

// Probes each CPU and pins to the fastest (none found or none pinned: runs on all again).
// The speeds change from minute to minute: called before each group of cases.
void pin_to_fastest(const char* where) {
  if (cpus.all.size() < 2) return;
  cpus.ghz.clear();
  cpus.fastest = -1;
  double best = 0;
  for (int c : cpus.all) {
    const double ghz = run_on({c}) ? clock_probe_ghz() : NAN;
    cpus.ghz.push_back(ghz);
    if (ghz > best) best = ghz, cpus.fastest = c;
  }
  if (cpus.fastest < 0 || !run_on({cpus.fastest})) {
    run_on(cpus.all);
    cpus.fastest = -1;
  }
  std::fprintf(stderr, "  CPUs %s:", where);
  for (std::size_t k = 0; k < cpus.all.size(); ++k)
    std::fprintf(stderr, " cpu%d %.2f GHz%s", cpus.all[k], cpus.ghz[k],
                 cpus.all[k] == cpus.fastest ? " (pinned)" : "");
  std::fprintf(stderr, "\n");
}

// Finds the CPUs this process may run on (Linux; elsewhere none: nothing is pinned).
void find_cpus() {
#if defined(__linux__)
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) cpus.all.push_back(c);
#endif
}

// The single-thread batch on each CPU: (CPU, median µs per problem).
std::vector<std::pair<int, double>> batch_per_cpu;

struct Probe {
  std::string where;
  double ghz = NAN;
};
std::vector<Probe> probes;

void probe(const std::string& where) {
  probes.push_back({where, clock_probe_ghz()});
  std::fprintf(stderr, "  machine speed %s: %.2f GHz\n", where.c_str(), probes.back().ghz);
}

Pose pose_of(const resection::Solution<double>& s) {
  Pose p;
  p.centre = s.estimate.position;
  p.angles << s.estimate.omega, s.estimate.phi, s.estimate.kappa;
  p.ok = s.usable();
  return p;
}

// A solver of one problem: its answer from the problem (and its peer form) and the start.
struct Solver {
  std::string name;
  std::function<Pose(const resection::Problem<double>&, const bench::PeerProblem&, const EO*)>
      solve;
  bool needs_start = true;
};

std::vector<Solver> solvers() {
  std::vector<Solver> s;
  s.push_back({"resection",
               [](const resection::Problem<double>& p, const bench::PeerProblem&, const EO* a) {
                 if (a != nullptr) {
                   const auto r = resection::solve(p, *a);  // the whole Report
                   sink = sink + r.precision.std_dev(0);
                   return pose_of(r);
                 }
                 const auto r = resection::solve(p);
                 sink = sink + r.precision.std_dev(0);
                 return pose_of(r);
               },
               false});
#ifdef RESECTION_BENCH_OPENCV
  s.push_back({"opencv_iterative",
               [](const resection::Problem<double>&, const bench::PeerProblem& q, const EO* a) {
                 return bench::solve_opencv(q, a);
               },
               false});
#endif
#ifdef RESECTION_BENCH_CERES
  s.push_back({"ceres_analytic",
               [](const resection::Problem<double>&, const bench::PeerProblem& q, const EO* a) {
                 return bench::solve_ceres(q, *a);
               },
               true});
  s.push_back({"ceres_tiny",
               [](const resection::Problem<double>&, const bench::PeerProblem& q, const EO* a) {
                 return bench::solve_tiny(q, *a);
               },
               true});
#endif
  return s;
}

// Runs `fn` in a child process and returns the Row it produced, with the child's peak RSS
// (the input the child inherited is resident in it, so peak − input is what the solve added).
Row in_child(const std::function<Row()>& fn) {
  int fds[2];
  if (pipe(fds) != 0) return fn();
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    Row r = fn();
    r.peak_rss_mib = peak_rss_mib();
    char buf[512];
    const int len =
        std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %.17g %.17g %d", r.median_us, r.diff_m,
                      r.diff_deg, r.peak_rss_mib, r.input_rss_mib, r.failures);
    if (write(fds[1], buf, std::size_t(len)) != len) _exit(1);
    _exit(0);
  }
  close(fds[1]);
  Row r;
  char buf[512] = {};
  std::size_t got = 0;
  ssize_t k;
  while ((k = read(fds[0], buf + got, sizeof buf - 1 - got)) > 0) got += std::size_t(k);
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (std::sscanf(buf, "%lf %lf %lf %lf %lf %d", &r.median_us, &r.diff_m, &r.diff_deg,
                  &r.peak_rss_mib, &r.input_rss_mib, &r.failures) != 6)
    r.failures = -1;
  return r;
}

// One problem, every solver: median time and difference from the reference.
void single_case(const std::string& name, const resection::Problem<double>& problem,
                 const EO* approximation, const EO& reference_start, bool child,
                 std::vector<Row>& rows) {
  const Pose ref = bench::reference_solution(problem, reference_start);
  const bench::PeerProblem peer = bench::prepare(problem);
  const double budget = problem.points.size() >= 100000 ? 6.0 : 2.0;
  std::vector<Solver> active;
  for (const auto& s : solvers())
    if (approximation != nullptr || !s.needs_start) active.push_back(s);
  std::vector<Row> out;
  if (child) {
    // One child process per solver, for its peak resident memory; timed one after the other.
    for (const auto& s : active) {
      Row r = in_child([&]() {
        Row c;
        c.input_rss_mib = current_rss_mib();
        const Pose p = s.solve(problem, peer, approximation);
        bench::difference(p, ref, c.diff_m, c.diff_deg);
        c.median_us = median_us([&] { s.solve(problem, peer, approximation); }, budget);
        return c;
      });
      out.push_back(r);
    }
  } else {
    std::vector<std::function<void()>> calls;
    for (const auto& s : active) {
      Row r;
      const Pose p = s.solve(problem, peer, approximation);
      bench::difference(p, ref, r.diff_m, r.diff_deg);
      out.push_back(r);
      calls.emplace_back(
          [&s, &problem, &peer, approximation] { s.solve(problem, peer, approximation); });
    }
    const std::vector<double> medians = interleaved_median_us(calls, budget);
    for (std::size_t k = 0; k < out.size(); ++k) out[k].median_us = medians[k];
  }
  for (std::size_t k = 0; k < out.size(); ++k) {
    Row& r = out[k];
    r.case_name = name;
    r.solver = active[k].name;
    rows.push_back(r);
    std::fprintf(stderr, "  %-18s %-18s %12.3f us\n", name.c_str(), r.solver.c_str(), r.median_us);
  }
}

// A batch of independent problems: mean time per problem over the whole batch.
void batch_case(const std::vector<resection::Problem<double>>& problems,
                const std::vector<EO>& approximations, std::vector<Row>& rows) {
  std::vector<Pose> refs;
  std::vector<bench::PeerProblem> peers;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    refs.push_back(bench::reference_solution(problems[i], approximations[i]));
    peers.push_back(bench::prepare(problems[i]));
  }
  const double count = double(problems.size());
  auto finish = [&](Row r, const std::vector<Pose>& poses) {
    r.diff_m = r.diff_deg = 0;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      double dm, dd;
      bench::difference(poses[i], refs[i], dm, dd);
      if (!poses[i].ok) ++r.failures;
      r.diff_m = std::max(r.diff_m, dm);
      r.diff_deg = std::max(r.diff_deg, dd);
    }
    rows.push_back(r);
    std::fprintf(stderr, "  %-18s %-18s %12.3f us per problem (%d thread(s))\n",
                 r.case_name.c_str(), r.solver.c_str(), r.median_us, r.threads);
  };
  // resection: solve_batch (status, estimate and both covariances of each), 1 and 2 threads,
  // into an output vector kept from one repetition to the next (a warm-up batch first); the
  // median of 9 repetitions, those of 1 and 2 threads interleaved (so that a change of the
  // machine's speed touches both alike). One thread on the CPU of the single-thread cases, two
  // on all the CPUs; and (pinned) one thread on each other CPU, for the sum of what the CPUs
  // do one by one, the most two threads could do.
  std::vector<resection::Solution<double>> out;
  resection::solve_batch(problems, approximations, out, {}, 1);
  std::array<std::vector<double>, 2> t;
  std::vector<std::vector<double>> others(cpus.fastest >= 0 ? cpus.all.size() : 0);
  for (int rep = 0; rep < 9; ++rep) {
    for (int threads : {1, 2}) {
      if (threads == 2 && cpus.fastest >= 0) run_on(cpus.all);
      const auto t0 = Clock::now();
      resection::solve_batch(problems, approximations, out, {}, threads);
      t[threads - 1].push_back(seconds_since(t0) * 1e6 / count);
      if (threads == 2 && cpus.fastest >= 0) run_on({cpus.fastest});
    }
    for (std::size_t k = 0; k < others.size(); ++k) {
      if (cpus.all[k] == cpus.fastest || !run_on({cpus.all[k]})) continue;
      const auto t0 = Clock::now();
      resection::solve_batch(problems, approximations, out, {}, 1);
      others[k].push_back(seconds_since(t0) * 1e6 / count);
    }
    if (cpus.fastest >= 0) run_on({cpus.fastest});
  }
  for (std::size_t k = 0; k < others.size(); ++k) {
    std::vector<double>& times = cpus.all[k] == cpus.fastest ? t[0] : others[k];
    if (times.empty()) continue;
    std::vector<double> sorted = times;
    std::sort(sorted.begin(), sorted.end());
    batch_per_cpu.push_back({cpus.all[k], sorted[sorted.size() / 2]});
  }
  for (int threads : {1, 2}) {
    std::vector<double>& times = t[threads - 1];
    std::sort(times.begin(), times.end());
    Row r;
    r.case_name = threads == 1 ? "batch" : "batch_parallel";
    r.solver = "resection";
    r.threads = threads;
    r.median_us = times[4];
    r.min_us = times[0];
    std::vector<Pose> poses;
    for (const auto& s : out) poses.push_back(pose_of(s));
    finish(r, poses);
  }
  for (const auto& s : solvers()) {
    if (s.name == "resection") continue;
    std::vector<Pose> poses(problems.size());
    const auto t0 = Clock::now();
    for (std::size_t i = 0; i < problems.size(); ++i)
      poses[i] = s.solve(problems[i], peers[i], &approximations[i]);
    Row r;
    r.case_name = "batch";
    r.solver = s.name;
    r.median_us = seconds_since(t0) * 1e6 / count;
    finish(r, poses);
  }
}

// A synthetic COLMAP model of `images` photos × about `matches` 2D–3D matches each: an OPENCV
// camera (4000 × 3000 px, strong distortion) at 300 m over flat ground on a grid of strips
// (100 m apart: each ground point is seen by about a dozen photos), 0.5 px of noise, stored
// poses 10 cm and 0.05° from the truth. The truth of each photo goes into *truth.
resection::ColmapModel synthetic_colmap(int images, int matches, std::vector<EO>* truth) {
  std::mt19937 rng(25);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::normal_distribution<double> N(0.0, 1.0);
  resection::ColmapModel m;
  m.binary = true;
  resection::ColmapCamera cam;
  cam.id = 1, cam.width = 4000, cam.height = 3000;
  resection::make_camera_model("OPENCV", {3000, 3004, 2001.5, 1499.5, -0.12, 0.03, 2e-4, -1e-4},
                               cam.model);
  m.cameras.push_back(cam);
  const int columns = int(std::ceil(std::sqrt(images * 1.6)));
  const double spacing = 100, width = spacing * columns + 600,
               height = spacing * (images / columns + 1) + 600;
  // Points: the density that puts `matches` into one footprint (400 × 300 m at 300 m).
  const int n_points = int(double(matches) / (400.0 * 300.0) * width * height);
  const double cell = 50;
  const int cw = int(width / cell) + 1, ch = int(height / cell) + 1;
  std::vector<std::vector<std::uint32_t>> cells(std::size_t(cw * ch));
  for (int j = 0; j < n_points; ++j) {
    resection::ColmapPoint3D p;
    p.id = std::uint64_t(j + 1);
    p.xyz << width * U(rng), height * U(rng), 10 * U(rng);
    cells[std::size_t(int(p.xyz.y() / cell) * cw + int(p.xyz.x() / cell))].push_back(
        std::uint32_t(j));
    m.points.push_back(std::move(p));
  }
  for (int i = 0; i < images; ++i) {
    EO eo = EO::from_degrees(300 + spacing * (i % columns), 300 + spacing * (i / columns), 300,
                             2 * (U(rng) - 0.5), 2 * (U(rng) - 0.5), 360 * U(rng));
    truth->push_back(eo);
    resection::ColmapImage img;
    img.id = std::uint32_t(i + 1), img.camera_id = 1, img.name = "IMG_" + std::to_string(i + 1);
    const auto pose = resection::to_colmap(eo);
    const Eigen::Matrix3d R = pose.qvec.toRotationMatrix();
    const int x0 = std::max(0, int((eo.position.x() - 260) / cell)),
              x1 = std::min(cw - 1, int((eo.position.x() + 260) / cell));
    const int y0 = std::max(0, int((eo.position.y() - 260) / cell)),
              y1 = std::min(ch - 1, int((eo.position.y() + 260) / cell));
    for (int cy = y0; cy <= y1 && int(img.points2D.size()) < matches; ++cy)
      for (int cx = x0; cx <= x1 && int(img.points2D.size()) < matches; ++cx)
        for (const std::uint32_t j : cells[std::size_t(cy * cw + cx)]) {
          const Eigen::Vector3d c = R * m.points[j].xyz + pose.tvec;
          const Eigen::Vector2d uv = cam.model.pixel(c);
          if (!(c.z() > 0) || uv.x() < 0 || uv.x() > 4000 || uv.y() < 0 || uv.y() > 3000) continue;
          resection::ColmapPoint2D p2;
          p2.xy = uv + 0.5 * Eigen::Vector2d(N(rng), N(rng));
          p2.point3D_id = m.points[j].id;
          m.points[j].track.push_back({img.id, std::uint32_t(img.points2D.size())});
          img.points2D.push_back(p2);
          if (int(img.points2D.size()) == matches) break;
        }
    EO stored = eo;
    stored.position += Eigen::Vector3d(0.1, -0.1, 0.1);
    stored.kappa += resection::deg_to_rad(0.05);
    const auto sp = resection::to_colmap(stored);
    img.qvec << sp.qvec.w(), sp.qvec.x(), sp.qvec.y(), sp.qvec.z();
    img.tvec = sp.tvec;
    m.images.push_back(std::move(img));
  }
  return m;
}

// COLMAP in (issue 25): a synthetic binary model of 1000 photos × 2000 matches (quick: 100 ×
// 500) written to a scratch directory, then timed as a user's run is: read (read_colmap), the
// problems (colmap_images), and every photo solved with its precision on 2 threads (solve():
// estimate, σ̂0, both covariances); the total must stay within 3 s. Each stage's median of 3
// runs; the difference: the largest distance of a solved centre from the truth.
void colmap_case(bool quick, std::vector<Row>& rows) {
  const int images = quick ? 100 : 1000, matches = quick ? 500 : 2000;
  std::vector<EO> truth;
  const auto model = synthetic_colmap(images, matches, &truth);
  const auto dir = std::filesystem::temp_directory_path() / "resection_bench_colmap";
  std::filesystem::create_directories(dir);
  if (!resection::write_colmap(model, dir.string()).empty()) {
    std::fprintf(stderr, "colmap: cannot write %s\n", dir.string().c_str());
    return;
  }
  std::array<std::vector<double>, 4> t;  // read, problems, solve, total [s]
  double worst_m = 0;
  int failures = 0;
  if (cpus.fastest >= 0) run_on(cpus.all);
  for (int rep = 0; rep < 3; ++rep) {
    const auto t0 = Clock::now();
    const auto read = resection::read_colmap(dir.string());
    const auto t1 = Clock::now();
    const auto problems = resection::colmap_images(read.model);
    const auto t2 = Clock::now();
    std::vector<resection::Report<double>> reports(problems.images.size());
    resection::Options<double> o;
    o.allow_upward_view = true;
    resection::parallel_for(problems.images.size(), 2, [&](std::size_t k) {
      const auto& d = problems.images[k].read.data;
      if (problems.images[k].read.ok())
        reports[k] = resection::solve(d.problem, *d.approximation, o);
    });
    const auto t3 = Clock::now();
    t[0].push_back(std::chrono::duration<double>(t1 - t0).count());
    t[1].push_back(std::chrono::duration<double>(t2 - t1).count());
    t[2].push_back(std::chrono::duration<double>(t3 - t2).count());
    t[3].push_back(std::chrono::duration<double>(t3 - t0).count());
    worst_m = 0, failures = 0;
    for (std::size_t k = 0; k < reports.size(); ++k) {
      if (!reports[k].usable())
        ++failures;
      else
        worst_m = std::max(worst_m, (reports[k].estimate.position - truth[k].position).norm());
    }
  }
  if (cpus.fastest >= 0) run_on({cpus.fastest});
  std::filesystem::remove_all(dir);
  const char* names[4] = {"colmap_read", "colmap_problems", "colmap_solve", "colmap_total"};
  for (int s = 0; s < 4; ++s) {
    std::sort(t[std::size_t(s)].begin(), t[std::size_t(s)].end());
    Row r;
    r.case_name = names[s];
    r.solver = "resection";
    r.threads = s == 2 || s == 3 ? 2 : 1;
    r.median_us = t[std::size_t(s)][1] * 1e6;
    r.min_us = t[std::size_t(s)][0] * 1e6;
    r.failures = failures;
    if (s >= 2) r.diff_m = worst_m;
    rows.push_back(r);
    std::fprintf(stderr, "  %-18s %10.3f s (%d photos x %d matches; %d not usable)\n", names[s],
                 t[std::size_t(s)][1], images, matches, failures);
  }
}

// The caller's arrays (issue 26): the points of the n1000000 scene (quick: 10⁵) as one array of
// structs {x, y, X, Y, Z} (40 bytes each), as a caller holds them, and each solver timed from
// it with its conversion, from the approximation: "resection" reads them in place
// (Problem::arrays) and runs solve_compact(); "resection_records" first builds the records of
// a file's Problem from them; the peers first build the vectors they take. "resection_solve"
// is solve_compact() of records built before the timing: the solve alone, which the in-place
// call is compared with. Each in its own child process: its peak memory beyond the input (the
// resident memory after a first call, which faults in the code it runs), beside that of
// "nothing" (the same child and timing loop around an empty function).
struct Observation {
  double x, y, X, Y, Z;  // [mm], [m]
};

resection::Problem<double> arrays_problem(const resection::Problem<double>& settings,
                                          const std::vector<Observation>& obs) {
  resection::Problem<double> p = settings;
  p.points.clear();
  const auto stride = std::ptrdiff_t(sizeof(Observation));
  p.arrays.image = resection::StridedRows<double, 2>(&obs[0].x, obs.size(), stride);
  p.arrays.ground = resection::StridedRows<double, 3>(&obs[0].X, obs.size(), stride);
  return p;
}

resection::Problem<double> records_problem(const resection::Problem<double>& settings,
                                           const std::vector<Observation>& obs) {
  resection::Problem<double> p = settings;
  p.points.clear();
  p.points.resize(obs.size());
  for (std::size_t i = 0; i < obs.size(); ++i) {
    p.points[i].image << obs[i].x, obs[i].y;
    p.points[i].ground << obs[i].X, obs[i].Y, obs[i].Z;
  }
  return p;
}

void arrays_case(bool quick, std::vector<Row>& rows) {
  const int n = quick ? 100000 : 1000000;
  const auto scene = testdata::near_vertical(n, 2024 + unsigned(n), 0.005);
  const Pose ref = bench::reference_solution(scene.problem, scene.approximation);
  std::vector<Observation> obs;
  obs.reserve(std::size_t(n));
  for (const auto& c : scene.problem.points)
    obs.push_back({c.image.x(), c.image.y(), c.ground.x(), c.ground.y(), c.ground.z()});
  resection::Problem<double> settings = scene.problem;
  settings.points.clear();
  settings.points.shrink_to_fit();
  const EO* a = &scene.approximation;
  std::vector<std::pair<std::string, std::function<Pose()>>> solvers;
  solvers.emplace_back("resection", [&] {
    return pose_of(resection::solve_compact(arrays_problem(settings, obs), *a));
  });
  solvers.emplace_back("resection_records", [&] {
    return pose_of(resection::solve_compact(records_problem(settings, obs), *a));
  });
#ifdef RESECTION_BENCH_OPENCV
  solvers.emplace_back("opencv_iterative", [&] {
    return bench::solve_opencv(bench::prepare(arrays_problem(settings, obs)), a);
  });
#endif
#ifdef RESECTION_BENCH_CERES
  solvers.emplace_back("ceres_tiny", [&] {
    return bench::solve_tiny(bench::prepare(arrays_problem(settings, obs)), *a);
  });
#endif
  auto add = [&](const std::string& solver, const std::function<Pose()>& fn) {
    Row r = in_child([&] {
      Row c;
      // The first call faults in the code it runs (resident pages of the program, counted in
      // RSS): the input is measured after it, and the peak still holds what any call needed.
      bench::difference(fn(), ref, c.diff_m, c.diff_deg);
      c.input_rss_mib = current_rss_mib();
      c.median_us = median_us([&] { fn(); }, 6.0);
      return c;
    });
    r.case_name = "arrays_n" + std::to_string(n);
    r.solver = solver;
    rows.push_back(r);
    std::fprintf(stderr, "  %-18s %-18s %12.3f us, %+.1f MiB\n", r.case_name.c_str(),
                 solver.c_str(), r.median_us, r.peak_rss_mib - r.input_rss_mib);
  };
  // The floor of the measurement: the child process and the timing loop around nothing.
  add("nothing", [] { return Pose(); });
  for (const auto& s : solvers) add(s.first, s.second);
  {  // the solve alone, from records built before the timing
    const resection::Problem<double> records = records_problem(settings, obs);
    add("resection_solve", [&] { return pose_of(resection::solve_compact(records, *a)); });
  }
}

// Each speed kernel of the plain model (detail/kernels/) against its reference, A/B in one run:
// every workload timed with all kernels on and with that one off, in interleaved rounds
// (interleaved_median_us), so that the machine's changes of speed touch both alike. A kernel
// stays in the library only if it earns at least 5 % on one of the workloads.
void kernels_case(bool quick, std::vector<Row>& rows) {
  namespace k = resection::detail::kernels;
  struct Kernel {
    const char* name;
    bool k::Switches::*flag;
    bool without_avx2;  // timed with the AVX2 copy off in both runs (a portable kernel)
  };
  const Kernel list[] = {{"image_frame_sums", &k::Switches::image_frame_sums, false},
                         {"avx2", &k::Switches::avx2, false},
                         {"lanes", &k::Switches::lanes, true}};
  const auto exercise = testdata::exercise_problem();
  const auto exercise_start = testdata::exercise_approximation();
  const auto big = testdata::near_vertical(quick ? 10000 : 1000000, 3031, 0.005);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> points(7, 20);
  std::vector<resection::Problem<double>> problems;
  std::vector<EO> starts;
  for (int i = 0; i < (quick ? 2000 : 100000); ++i) {
    auto s = testdata::near_vertical(points(rng), 5000 + unsigned(i), 0.005);
    problems.push_back(std::move(s.problem));
    starts.push_back(s.approximation);
  }
  std::vector<resection::Solution<double>> out;
  resection::Options<double> lean;  // the 10⁶-point solve without the residual vector
  lean.store_residuals = false;
  const std::pair<const char*, std::function<void()>> workloads[] = {
      {"exercise", [&] { sink = sink + resection::solve(exercise, exercise_start).rcond; }},
      {"n1000000",
       [&] { sink = sink + resection::solve_compact(big.problem, big.approximation, lean).rcond; }},
      {"batch", [&] { resection::solve_batch(problems, starts, out, {}, 1); }}};
  std::fprintf(stderr,
               "\nkernels: time with every kernel on, and with one off (lanes: both without the "
               "AVX2 copy)\n");
  for (const Kernel& kernel : list) {
    for (const auto& [workload, run] : workloads) {
      auto with = [&, run = run](bool on) {
        return [&, on, run] {
          if (kernel.without_avx2) k::switches().avx2 = false;
          k::switches().*(kernel.flag) = on;
          run();
          k::switches() = k::Switches();
        };
      };
      const std::vector<double> t = interleaved_median_us({with(true), with(false)}, 2.0);
      const double gain = t[1] / t[0] - 1;
      std::fprintf(stderr, "  %-18s %-10s on %12.3f us  off %12.3f us  kernel saves %6.1f %%\n",
                   kernel.name, workload, t[0], t[1], 100 * (1 - t[0] / t[1]));
      for (int on = 1; on >= 0; --on) {
        Row r;
        r.case_name = std::string("kernel_") + kernel.name + "_" + workload;
        r.solver = on ? "on" : "off";
        r.median_us = t[on ? 0 : 1];
        r.diff_m = r.diff_deg = gain;  // the JSON's reader wants the ratio, not a distance
        rows.push_back(r);
      }
    }
  }
}

// `resection-bench --child-rss CMD`: runs `sh -c CMD` as a child of this freshly started,
// small process, and prints the child's peak resident memory [KiB]. A child forked straight from
// the benchmark would count the benchmark's own resident pages (466 MiB after the solve cases).
int child_rss_main(const char* cmd) {
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd, static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  std::printf("%ld\n", ru.ru_maxrss);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

#ifdef RESECTION_BENCH_RESECT
// `sh -c cmd` measured through --child-rss: its wall time [µs] and peak resident memory [MiB].
std::pair<double, double> run_child(const std::string& cmd) {
  std::string quoted;  // cmd in single quotes for the outer shell
  for (const char c : cmd) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  const std::string outer =
      "'/proc/" + std::to_string(getpid()) + "/exe' --child-rss '" + quoted + "'";
  const auto t0 = Clock::now();
  FILE* pipe = popen(outer.c_str(), "r");
  long kib = 0;
  if (pipe == nullptr || std::fscanf(pipe, "%ld", &kib) != 1) kib = 0;
  const int status = pipe != nullptr ? pclose(pipe) : -1;
  const double us = seconds_since(t0) * 1e6;
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) > 2)  // 1, 2: the file's verdict
    std::fprintf(stderr, "  %s failed (%d)\n", cmd.c_str(), status);
  return {us, double(kib) / 1024.0};
}

// The point rows of a scene's problem, written the way the reader reads them.
void write_rows(std::ostream& out, const resection::Problem<double>& problem) {
  char line[256];
  for (const auto& p : problem.points) {
    std::snprintf(line, sizeof line, "%s %.4f %.4f %.3f %.3f %.3f\n", p.id.c_str(), p.image.x(),
                  p.image.y(), p.ground.x(), p.ground.y(), p.ground.z());
    out << line;
  }
}

// The camera lines of a scene (f, pp, sigma), and its approx line.
std::string camera_lines(const testdata::Scene& scene) {
  char line[256];
  std::snprintf(line, sizeof line, "f %.3f\npp %.3f %.3f\nsigma %.4f\n", scene.problem.interior.f,
                scene.problem.interior.x0, scene.problem.interior.y0, scene.problem.image_sigma(0));
  return line;
}
std::string approx_line(const testdata::Scene& scene) {
  const auto& a = scene.approximation;
  char line[256];
  std::snprintf(line, sizeof line, "approx %.3f %.3f %.3f %.6f %.6f %.6f\n", a.position.x(),
                a.position.y(), a.position.z(), resection::rad_to_deg(a.omega),
                resection::rad_to_deg(a.phi), resection::rad_to_deg(a.kappa));
  return line;
}

// Five runs of each mode of `resect MODE FILE > /dev/null`, the modes interleaved (a change of
// the machine's speed touches them alike); the median time and the largest peak memory.
void time_modes(const std::string& case_name, const std::string& path,
                const std::vector<std::pair<const char*, const char*>>& modes,
                std::vector<Row>& rows) {
  std::vector<std::vector<double>> t(modes.size());
  std::vector<double> rss(modes.size(), 0.0);
  for (int rep = 0; rep < 5; ++rep)
    for (std::size_t m = 0; m < modes.size(); ++m) {
      const auto [us, mib] = run_child(std::string("'") + RESECTION_BENCH_RESECT + "' " +
                                       modes[m].first + " '" + path + "' > /dev/null 2>&1");
      t[m].push_back(us);
      rss[m] = std::max(rss[m], mib);
    }
  for (std::size_t m = 0; m < modes.size(); ++m) {
    std::sort(t[m].begin(), t[m].end());
    Row r;
    r.case_name = case_name;
    r.solver = modes[m].second;
    r.median_us = t[m][2];
    r.min_us = t[m][0];
    r.peak_rss_mib = rss[m];
    rows.push_back(r);
    std::fprintf(stderr, "  %-18s %-22s %12.0f us  %8.1f MiB\n", r.case_name.c_str(),
                 r.solver.c_str(), r.median_us, r.peak_rss_mib);
  }
}
#endif

// The CLI on a file of n points: `resect --check FILE` (read and validate only), `resect FILE`
// (read, solve, text report) and `resect --json FILE`; and on a file of `blocks` photo blocks of
// 6 points each, text against --json. Reading and reporting are linear in the input, and JSON
// costs about twice the text report (issue 24: it writes 8× the bytes) in the same memory.
void cli_case(int n, int blocks, std::vector<Row>& rows) {
#ifdef RESECTION_BENCH_RESECT
  const std::string path = "/tmp/resection-bench-" + std::to_string(getpid()) + ".txt";
  {
    const auto scene = testdata::near_vertical(n, 99, 0.005);
    std::ofstream out(path);
    out << camera_lines(scene) << approx_line(scene);
    write_rows(out, scene.problem);
  }
  time_modes(
      "cli_n" + std::to_string(n), path,
      {{"--check", "resect_cli_parse_only"}, {"", "resect_cli"}, {"--json", "resect_cli_json"}},
      rows);
  {
    std::ofstream out(path);
    out << camera_lines(testdata::near_vertical(6, 1, 0.005));
    for (int b = 0; b < blocks; ++b) {
      const auto scene = testdata::near_vertical(6, unsigned(b + 1), 0.005);
      out << "photo P" << b << "\n" << approx_line(scene);
      write_rows(out, scene.problem);
    }
  }
  time_modes("cli_blocks" + std::to_string(blocks), path,
             {{"", "resect_cli"}, {"--json", "resect_cli_json"}}, rows);
  std::remove(path.c_str());
#else
  (void)n;
  (void)blocks;
  (void)rows;
#endif
}

void print_json(const std::vector<Row>& rows) {
  auto num = [](double v) {
    if (!std::isfinite(v)) return std::string("null");
    char b[64];
    std::snprintf(b, sizeof b, "%.6g", v);
    return std::string(b);
  };
  std::printf("[\n");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    std::printf(
        "  {\"case\": \"%s\", \"solver\": \"%s\", \"median_us\": %s, \"diff_m\": %s, "
        "\"diff_deg\": %s",
        r.case_name.c_str(), r.solver.c_str(), num(r.median_us).c_str(), num(r.diff_m).c_str(),
        num(r.diff_deg).c_str());
    if (std::isfinite(r.peak_rss_mib))
      std::printf(", \"peak_rss_mib\": %s, \"input_rss_mib\": %s", num(r.peak_rss_mib).c_str(),
                  num(r.input_rss_mib).c_str());  // input: null for the CLI
    if (r.case_name.rfind("batch", 0) == 0)
      std::printf(", \"failures\": %d, \"threads\": %d", r.failures, r.threads);
    if (std::isfinite(r.min_us)) std::printf(", \"min_us\": %s", num(r.min_us).c_str());
    std::printf("}%s\n", i + 1 < rows.size() ? "," : "");
  }
  std::printf("]\n");
}

void print_table(const std::vector<Row>& rows) {
  std::printf(
      "resection %s benchmark: median time of one solve (batch: mean per problem), and\n"
      "the largest difference from a long-double reference solution\n\n",
      resection::version_string);
  std::printf("%-18s %-22s %13s %10s %10s %10s %14s\n", "case", "solver", "time [us]", "diff [m]",
              "diff [deg]", "peak RSS", "resection is");
  for (const Row& r : rows) {
    double ours = NAN;
    for (const Row& o : rows)
      if (o.case_name == r.case_name && o.solver == "resection") ours = o.median_us;
    if (r.case_name == "batch" && r.solver != "resection")
      for (const Row& o : rows)
        if (o.case_name == "batch" && o.solver == "resection") ours = o.median_us;
    char ratio[32] = "";
    if (r.solver != "resection" && std::isfinite(ours) && r.solver.rfind("resect_cli", 0) != 0)
      std::snprintf(ratio, sizeof ratio, "%.1fx faster", r.median_us / ours);
    char rss[32] = "";
    if (std::isfinite(r.peak_rss_mib)) std::snprintf(rss, sizeof rss, "%.0f MiB", r.peak_rss_mib);
    std::printf("%-18s %-22s %13.3f %10.2g %10.2g %10s %14s", r.case_name.c_str(), r.solver.c_str(),
                r.median_us, r.diff_m, r.diff_deg, rss, ratio);
    if (std::isfinite(r.input_rss_mib)) std::printf("  (input %.0f MiB)", r.input_rss_mib);
    if (r.failures > 0) std::printf("  %d failed", r.failures);
    std::printf("\n");
  }
  for (const Row& r : rows)
    if (r.case_name == "batch_parallel") {
      double one = NAN;
      for (const Row& o : rows)
        if (o.case_name == "batch" && o.solver == "resection") one = o.median_us;
      std::printf("\nbatch: %.0f solves/s on one thread, %.0f on %d threads (%.2fx)\n", 1e6 / one,
                  1e6 / r.median_us, r.threads, one / r.median_us);
      for (const Row& o : rows)
        if (o.case_name == "batch" && o.solver == "resection") one = o.min_us;
      std::printf("  fastest repetitions: %.0f solves/s on one thread, %.0f on %d (%.2fx)\n",
                  1e6 / one, 1e6 / r.min_us, r.threads, one / r.min_us);
      if (batch_per_cpu.size() >= 2) {
        // the sum of the fastest `threads` CPUs' one-thread rates: what the threads could do
        std::vector<double> rates;
        std::printf("  one thread on each CPU:");
        for (const auto& [cpu, us] : batch_per_cpu) {
          std::printf("%s cpu%d %.0f solves/s%s", rates.empty() ? "" : ",", cpu, 1e6 / us,
                      cpu == batch_cpus.fastest ? " (pinned)" : "");
          rates.push_back(1e6 / us);
        }
        std::sort(rates.rbegin(), rates.rend());
        double sum = 0;
        for (std::size_t k = 0; k < rates.size() && k < std::size_t(r.threads); ++k)
          sum += rates[k];
        std::printf("; %d threads: %.0f %% of the sum of the %d fastest\n", r.threads,
                    100 * (1e6 / r.median_us) / sum, r.threads);
      }
    }
  for (std::size_t i = 0; i + 1 < rows.size(); ++i)
    if (rows[i].solver == "resect_cli_parse_only" && rows[i + 1].solver == "resect_cli")
      std::printf("%s: read, solve and report = %.2fx reading alone (fastest runs: %.2fx)\n",
                  rows[i].case_name.c_str(), rows[i + 1].median_us / rows[i].median_us,
                  rows[i + 1].min_us / rows[i].min_us);
  if (!batch_cpus.ghz.empty()) {
    std::printf("CPUs before the batch case (the probe on each):");
    for (std::size_t k = 0; k < batch_cpus.all.size(); ++k)
      std::printf("%s cpu%d %.2f GHz", k == 0 ? "" : ",", batch_cpus.all[k], batch_cpus.ghz[k]);
    if (batch_cpus.fastest >= 0)
      std::printf("; its single-thread runs on cpu%d, the parallel batch on all",
                  batch_cpus.fastest);
    std::printf("\n");
  }
  if (!probes.empty()) {
    std::printf("machine speed (a chain of dependent additions, 1 per cycle):");
    for (std::size_t i = 0; i < probes.size(); ++i)
      std::printf("%s %.2f GHz %s", i == 0 ? "" : ",", probes[i].ghz, probes[i].where.c_str());
    std::printf("\n");
  }
}

}  // namespace

int main(int argc, char** argv) {
  static const char* const kCases[] = {"exercise", "n7",    "n100", "n1000",   "n10000", "n100000",
                                       "n1000000", "batch", "cli",  "kernels", "colmap", "arrays"};
  if (argc == 3 && std::strcmp(argv[1], "--child-rss") == 0) return child_rss_main(argv[2]);
  bool json = false, quick = false, pin = true;
  std::vector<std::string> only;  // --case NAME: run these cases alone
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--json") == 0)
      json = true;
    else if (std::strcmp(argv[i], "--quick") == 0)
      quick = true;
    else if (std::strcmp(argv[i], "--no-pin") == 0)
      pin = false;
    else if (std::strcmp(argv[i], "--case") == 0 && i + 1 < argc &&
             std::find(std::begin(kCases), std::end(kCases), std::string(argv[i + 1])) !=
                 std::end(kCases))
      only.emplace_back(argv[++i]);
    else {
      if (std::strcmp(argv[i], "--case") == 0)
        std::fprintf(stderr, "resection-bench: --case needs one of the names below, not '%s'\n",
                     i + 1 < argc ? argv[i + 1] : "");
      std::fprintf(stderr,
                   "usage: resection-bench [--json] [--quick] [--no-pin] [--case NAME]...\n"
                   "  NAME: exercise (with noapprox_exercise), n7, n100, n1000, n10000, n100000,\n"
                   "  n1000000, batch (with batch_parallel), cli, kernels (each speed kernel\n"
                   "  against its reference, A/B; not in the default run), colmap (a COLMAP\n"
                   "  model of 1000 photos x 2000 matches read, and solved on 2 threads),\n"
                   "  arrays (10^6 points solved from the caller's arrays, conversion included)\n"
                   "  --no-pin: do not pin the single-thread cases to the fastest CPU\n");
      return 2;
    }
  }
  auto wanted = [&](const std::string& name) {
    return only.empty() || std::find(only.begin(), only.end(), name) != only.end();
  };
  const auto t_start = Clock::now();
  std::vector<Row> rows;
  if (pin) find_cpus();
  pin_to_fastest("at the start");
  probe("at the start");
  if (wanted("exercise")) {
    const auto problem = testdata::exercise_problem();
    const auto approx = testdata::exercise_approximation();
    single_case("exercise", problem, &approx, approx, false, rows);
    single_case("noapprox_exercise", problem, nullptr, approx, false, rows);
  }
  const std::vector<int> sizes = quick ? std::vector<int>{7, 100, 1000}
                                       : std::vector<int>{7, 100, 1000, 10000, 100000, 1000000};
  for (int n : sizes) {
    if (!wanted("n" + std::to_string(n))) continue;
    const auto scene = testdata::near_vertical(n, 2024 + unsigned(n), 0.005);
    single_case("n" + std::to_string(n), scene.problem, &scene.approximation, scene.approximation,
                n >= 1000000, rows);
  }
  if (wanted("batch")) {
    // 10⁵ independent near-vertical problems of 7–20 points (seeded).
    const int count = quick ? 2000 : 100000;
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> points(7, 20);
    std::vector<resection::Problem<double>> problems;
    std::vector<EO> approximations;
    problems.reserve(std::size_t(count));
    for (int i = 0; i < count; ++i) {
      auto s = testdata::near_vertical(points(rng), 5000 + unsigned(i), 0.005);
      problems.push_back(std::move(s.problem));
      approximations.push_back(s.approximation);
    }
    pin_to_fastest("before the batch case");
    batch_cpus = cpus;
    probe("before the batch case");
    batch_case(problems, approximations, rows);
    probe("after it");
  }
  if (!only.empty() && wanted("kernels")) {
    pin_to_fastest("before the kernels case");
    kernels_case(quick, rows);
  }
  if (wanted("arrays")) {
    pin_to_fastest("before the arrays case");
    arrays_case(quick, rows);
  }
  if (wanted("colmap")) {
    pin_to_fastest("before the COLMAP case");
    colmap_case(quick, rows);
    probe("after the COLMAP case");
  }
  if (wanted("cli")) {
    pin_to_fastest("before the CLI case");
    cli_case(quick ? 10000 : 1000000, quick ? 1000 : 100000, rows);
    probe("after the CLI case");
  }
  if (json)
    print_json(rows);
  else
    print_table(rows);
  std::fprintf(stderr, "whole run: %.0f s\n", seconds_since(t_start));
  return 0;
}
