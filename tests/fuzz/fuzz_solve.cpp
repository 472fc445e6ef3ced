// libFuzzer target: solve() and assess() on every problem the reader accepts.
//
// Invariants checked on every accepted input (a violation aborts, which libFuzzer reports):
//  - a report that says it is usable has a finite estimate, finite precision (σ̂0², both
//    covariances, std devs) and finite residuals, and its angles are wrapped into (−π, π];
//  - a report that is not usable has a message;
//  - the quality control of a usable report has finite redundancy numbers in [0, 1] (up to
//    rounding) and a defined global test when the redundancy is positive and σ was given (none
//    without: the precision is then relative, and the flags use τ);
//  - without stored records (QualityOptions::store_points = false) it finds the same worst
//    statistic and number of flagged points, and PointAssessor gives every record bit for bit.
// Crashes, hangs, leaks and undefined behaviour are caught by libFuzzer and the sanitizers.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <resection/io.hpp>
#include <resection/resection.hpp>
#include <string_view>

namespace {

void require(bool condition) {
  if (!condition) std::abort();
}

/// a and b are the same number, or both NaN.
bool same(double a, double b) {
  return a == b || (std::isnan(a) && std::isnan(b));
}
template <class M>
bool same(const M& a, const M& b) {
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (!same(a.data()[i], b.data()[i])) return false;
  return true;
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
  require(q.global.defined == (p.redundancy > 0 && !r.relative_precision));
  require(q.global.relative == r.relative_precision);
  require(!r.relative_precision || q.tau_test);
  std::size_t flagged = 0;
  for (const auto& pq : q.points) {
    for (int k = 0; k < 2; ++k)
      require(std::isfinite(pq.redundancy(k)) && pq.redundancy(k) > -1e-6 &&
              pq.redundancy(k) < 1 + 1e-6);
    flagged += pq.flagged ? 1 : 0;
  }
  require(q.num_flagged == flagged);
  resection::QualityOptions<double> lean;
  lean.store_points = false;
  const auto ql = resection::assess(data.problem, r, lean);
  require(ql.computed && ql.points.empty() && ql.num_flagged == flagged);
  require(ql.worst_point == q.worst_point && ql.worst_coordinate == q.worst_coordinate &&
          same(ql.worst_statistic, q.worst_statistic));
  const resection::PointAssessor<double> assessor(data.problem, r);
  require(assessor.valid());
  for (std::size_t i = 0; i < q.points.size(); ++i) {
    const auto& pq = q.points[i];
    const auto a = assessor.point(i);
    require(same(a.redundancy, pq.redundancy) && same(a.w, pq.w) && same(a.tau, pq.tau) &&
            same(a.mdb, pq.mdb) && same(a.external, pq.external) &&
            same(a.external_max, pq.external_max) && a.flagged == pq.flagged);
    const auto t = assessor.tests(i);
    require(same(t.redundancy, pq.redundancy) && same(t.w, pq.w) && same(t.tau, pq.tau) &&
            t.flagged == pq.flagged);
  }
  return 0;
}
