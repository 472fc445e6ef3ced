// libFuzzer target: solve() and assess() on every problem the reader accepts.
//
// Invariants checked on every accepted input (a violation aborts, which libFuzzer reports):
//  - a report that says it is usable has a finite estimate, finite precision (σ̂0², both
//    covariances, std devs) and finite residuals, and its angles are wrapped into (−π, π];
//  - a report that is not usable has a message;
//  - the quality control of a usable report has finite redundancy numbers in [0, 1] (up to
//    rounding) and a defined global test when the redundancy is positive.
// Crashes, hangs, leaks and undefined behaviour are caught by libFuzzer and the sanitizers.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <resection/resection.hpp>
#include <string_view>

namespace {

void require(bool condition) {
  if (!condition) std::abort();
}

/// Problems above this many points are skipped: the reader target covers them, and a solve
/// costs O(n) — the fuzzer's time goes further on many small problems.
constexpr std::size_t kMaxPoints = 200;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(bytes), size);
  const resection::ReadResult read = resection::parse_observations(text, "fuzz.txt");
  if (!read.ok() || read.data.problem.points.size() > kMaxPoints) return 0;
  const auto& data = read.data;
  resection::Options<double> options;
  options.gauss_newton.max_iterations = 30;
  const resection::Report<double> r =
      data.approximation ? resection::solve(data.problem, *data.approximation, options)
                         : resection::solve(data.problem, options);
  if (!r.usable()) {
    require(!r.message.empty());
    return 0;
  }
  const double pi = resection::pi<double>();
  require(r.estimate.to_vector().allFinite());
  for (const double a : {r.estimate.omega, r.estimate.phi, r.estimate.kappa})
    require(a > -pi && a <= pi);
  const auto& p = r.precision;
  require(std::isfinite(p.vtpv) && p.vtpv >= 0);
  require(p.covariance_apriori.allFinite() && p.std_dev_apriori.allFinite());
  if (p.redundancy > 0) require(std::isfinite(p.sigma0_squared) && p.covariance.allFinite());
  require(std::isfinite(r.rcond));
  for (const auto& v : r.residuals) require(v.allFinite());
  const auto q = resection::assess(data.problem, r);
  require(q.computed);
  require(q.global.defined == (p.redundancy > 0));
  for (const auto& pq : q.points)
    for (int k = 0; k < 2; ++k)
      require(std::isfinite(pq.redundancy(k)) && pq.redundancy(k) > -1e-6 &&
              pq.redundancy(k) < 1 + 1e-6);
  return 0;
}
