// resection-bench: times solve() with the whole precision report (a plain steady_clock harness,
// medians over repetitions). Cases: the seed's exercise from its approximation, and a seeded
// near-vertical scene of 10⁶ points. Run from a Release build:
//   cmake --preset release && cmake --build --preset release && build/release/bench/resection-bench

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <resection/resection.hpp>
#include <vector>

#include "support/exercise.hpp"
#include "support/scenes.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;  // Linux: KiB
}

// Median over `reps` timings of `batch` calls each, in microseconds per call.
template <class F>
double median_us(int reps, int batch, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    for (int i = 0; i < batch; ++i) f();
    t.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / batch);
  }
  std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
  return t[t.size() / 2];
}

volatile double sink = 0;  // keeps the optimiser from dropping the solves

}  // namespace

int main() {
  std::printf("resection %s benchmark (median of repetitions; one core)\n\n",
              resection::version_string);
  std::printf("%-34s %14s %12s %14s\n", "case", "time", "iterations", "peak RSS");

  {
    const auto problem = testdata::exercise_problem();
    const auto approx = testdata::exercise_approximation();
    const auto r = resection::solve(problem, approx);
    const double us = median_us(31, 20000, [&] {
      const auto rep = resection::solve(problem, approx);
      sink = sink + rep.precision.std_dev(0);
    });
    std::printf("%-34s %11.3f us %12d %10.1f MiB\n", "exercise (7 points, full report)", us,
                r.iterations, peak_rss_mib());
    const double cf_us = median_us(31, 20000, [&] {
      const auto cf = resection::closed_form_start(problem);
      sink = sink + cf.best.cost;
    });
    std::printf("%-34s %11.3f us %12s\n", "exercise: closed-form start only", cf_us, "-");
    const auto rn = resection::solve(problem);
    const double noapprox_us = median_us(31, 5000, [&] {
      const auto rep = resection::solve(problem);
      sink = sink + rep.precision.std_dev(0);
    });
    std::printf("%-34s %11.3f us %12d   (%.2fx the solve from the approximation)\n",
                "exercise without approximation", noapprox_us, rn.iterations, noapprox_us / us);
  }
  for (int n : {100, 1000, 10000}) {
    const auto scene = testdata::near_vertical(n, 77, 0.005);
    const int batch = n <= 100 ? 2000 : (n <= 1000 ? 200 : 20);
    const double with_us = median_us(15, batch, [&] {
      const auto rep = resection::solve(scene.problem, scene.approximation);
      sink = sink + rep.precision.std_dev(0);
    });
    const double without_us = median_us(15, batch, [&] {
      const auto rep = resection::solve(scene.problem);
      sink = sink + rep.precision.std_dev(0);
    });
    char label[64];
    std::snprintf(label, sizeof label, "n = %d: with / without approx", n);
    std::printf("%-34s %8.1f / %.1f us   (ratio %.2f)\n", label, with_us, without_us,
                without_us / with_us);
  }
  // The general model (general_model.hpp): weighted ground points eliminated by the Schur
  // complement, and self-calibration of f x0 y0 K1; the cost per point should stay constant.
  for (int n : {1000, 10000, 100000}) {
    auto scene = testdata::near_vertical(n, 78, 0.005);
    auto weighted = scene.problem;
    weighted.ground_sigma << 0.05, 0.05, 0.05;
    auto selfcal = scene.problem;
    for (int k : {resection::kF, resection::kPpx, resection::kPpy, resection::kK1})
      selfcal.estimate[std::size_t(k)] = true;
    const int batch = n <= 1000 ? 50 : (n <= 10000 ? 5 : 1);
    const auto rp = resection::solve(scene.problem, scene.approximation);
    const auto rw = resection::solve(weighted, scene.approximation);
    const auto rs = resection::solve(selfcal, scene.approximation);
    if (!rw.usable() || !rs.usable()) {
      std::printf("general model, n = %d failed: %s / %s\n", n, rw.message.c_str(),
                  rs.message.c_str());
      return 1;
    }
    const double plain_us = median_us(9, batch, [&] {
      const auto rep = resection::solve(scene.problem, scene.approximation);
      sink = sink + rep.precision.std_dev(0);
    });
    const double w_us = median_us(9, batch, [&] {
      const auto rep = resection::solve(weighted, scene.approximation);
      sink = sink + rep.precision.std_dev(0);
    });
    const double s_us = median_us(9, batch, [&] {
      const auto rep = resection::solve(selfcal, scene.approximation);
      sink = sink + rep.precision.std_dev(0);
    });
    char label[64];
    std::snprintf(label, sizeof label, "n = %d: seed / ground / selfcal", n);
    std::printf("%-34s %.3f / %.3f / %.3f us per point (%d / %d / %d it.)\n", label, plain_us / n,
                w_us / n, s_us / n, rp.iterations, rw.iterations, rs.iterations);
  }
  {
    const int n = 1000000;
    const auto scene = testdata::near_vertical(n, 2024, 0.005);
    const double rss_input = peak_rss_mib();
    for (bool store : {false, true}) {
      resection::Options<double> o;
      o.store_residuals = store;
      const auto r = resection::solve(scene.problem, scene.approximation, o);
      if (!r.usable()) {
        std::printf("n = 10^6 failed: %s\n", r.message.c_str());
        return 1;
      }
      const double us = median_us(7, 1, [&] {
        const auto rep = resection::solve(scene.problem, scene.approximation, o);
        sink = sink + rep.precision.std_dev(0);
      });
      std::printf("%-34s %11.3f ms %12d %10.1f MiB (input alone: %.1f MiB)\n",
                  store ? "10^6 points, residuals stored" : "10^6 points, no residual vector",
                  us / 1000.0, r.iterations, peak_rss_mib(), rss_input);
    }
  }
  return 0;
}
