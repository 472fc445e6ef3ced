// outliers.hpp: data snooping on seeded scenes with one blunder, its refusal at low redundancy,
// and robust estimation with two blunders.

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <resection/outliers.hpp>
#include <vector>

#include "support/exercise.hpp"
#include "support/sanitizer.hpp"
#include "support/scenes.hpp"

TEST_CASE("snooping removes the blundered point first in at least 99 percent of scenes",
          "[outliers][monte_carlo]") {
  // A 10σ blunder on one random coordinate of 12 points. After it is removed, the other 22
  // observations still raise a false alarm with probability 1 − 0.999²² ≈ 2.2 %, so "only that
  // point" is checked against that rate, "that point first" against 99 %.
  const double sigma = 0.005;
  int exact = 0, first = 0;
  for (unsigned seed = 1; seed <= 200; ++seed) {
    auto s = testdata::near_vertical(12, 5000 + seed, sigma);
    std::mt19937 rng(seed);
    const std::size_t i = rng() % 12;
    const int k = int(rng() % 2);
    s.problem.points[i].image(k) += (rng() % 2 ? 10.0 : -10.0) * sigma;
    const auto sc = resection::data_snooping(s.problem, s.approximation);
    REQUIRE(sc.report.usable());
    if (!sc.rejected.empty() && sc.rejected[0].index == i) ++first;
    if (sc.rejected.size() == 1 && sc.rejected[0].index == i) ++exact;
  }
  INFO("first in " << first << ", exactly in " << exact << " of 200");
  CHECK(first >= 198);
  CHECK(exact >= 190);  // 200·(1 − 0.022) = 195.6 expected
}

TEST_CASE("snooping reports what it removed and leaves a clean adjustment", "[outliers]") {
  auto problem = testdata::exercise_problem();
  problem.points[2].image(0) = -11.803;  // -15.803 with one digit misread
  const auto sc = resection::data_snooping(problem, testdata::exercise_approximation());
  REQUIRE(sc.report.usable());
  REQUIRE(sc.rejected.size() == 1);
  CHECK(sc.rejected[0].id == "3");
  CHECK(sc.rejected[0].coordinate == 0);
  CHECK(sc.rejected[0].statistic < -3.29);
  CHECK(sc.problem.points.size() == 6);
  CHECK(sc.kept == std::vector<std::size_t>{0, 1, 3, 4, 5, 6});
  CHECK(sc.weights[2] == 0.0);
  CHECK(sc.report.precision.redundancy == 6);
  CHECK(sc.quality.computed);
  CHECK(sc.message.find("removed 1 point") != std::string::npos);
  CHECK_FALSE(sc.from_consensus);  // the first adjustment was fit to go on from
  // On the clean exercise nothing is removed.
  const auto clean =
      resection::data_snooping(testdata::exercise_problem(), testdata::exercise_approximation());
  CHECK(clean.rejected.empty());
  CHECK(clean.message.find("nothing removed") != std::string::npos);
}

TEST_CASE("a screening reports where its first adjustment started", "[outliers]") {
  // The rounds after the first start from the previous round's estimate; the final report must
  // still say where the screening started: the caller's approximation, or the closed-form start
  // (the same start a plain solve() of all points takes).
  auto problem = testdata::exercise_problem();
  problem.points[2].image(0) = -11.803;
  const auto given = testdata::exercise_approximation();
  const resection::Screening<double> from_given[] = {
      resection::data_snooping(problem, given),
      resection::robust_adjustment(problem, given, resection::Options<double>(), {}, {})};
  for (const auto& sc : from_given) {
    REQUIRE(sc.report.usable());
    REQUIRE(sc.rounds > 1);
    CHECK(sc.report.approximation_source == resection::ApproximationSource::given);
    CHECK(sc.report.approximation.to_vector() == given.to_vector());
  }
  const auto plain = resection::solve(problem);
  REQUIRE(plain.approximation_source == resection::ApproximationSource::closed_form);
  const resection::Screening<double> from_closed_form[] = {
      resection::data_snooping(problem),
      resection::robust_adjustment(problem, resection::Options<double>(), {}, {})};
  for (const auto& sc : from_closed_form) {
    REQUIRE(sc.report.usable());
    REQUIRE(sc.rounds > 1);
    CHECK(sc.report.approximation_source == resection::ApproximationSource::closed_form);
    CHECK(sc.report.approximation.to_vector() == plain.approximation.to_vector());
  }
}

TEST_CASE("snooping removes the same points when the quality records are not stored",
          "[outliers]") {
  // Two blunders among 20 points: two rounds remove them, a third finds nothing; the rounds'
  // decisions use the worst statistic alone, so QualityOptions::store_points changes none.
  auto s = testdata::near_vertical(20, 31, 0.005);
  s.problem.points[4].image(0) += 0.15;
  s.problem.points[13].image(1) -= 0.12;
  resection::QualityOptions<double> lean;
  lean.store_points = false;
  const auto a = resection::data_snooping(s.problem, s.approximation);
  const auto b = resection::data_snooping(s.problem, s.approximation, {}, lean);
  REQUIRE(a.rejected.size() == 2);
  CHECK(a.rejected[0].index + a.rejected[1].index == 4 + 13);
  REQUIRE(b.rejected.size() == a.rejected.size());
  for (std::size_t i = 0; i < a.rejected.size(); ++i) {
    CHECK(b.rejected[i].index == a.rejected[i].index);
    CHECK(b.rejected[i].statistic == a.rejected[i].statistic);
  }
  CHECK(b.kept == a.kept);
  CHECK(b.quality.points.empty());
  CHECK(a.quality.points.size() == 18);
  CHECK(b.quality.worst_statistic == a.quality.worst_statistic);
}

TEST_CASE("snooping refuses to remove anything at redundancy 2", "[outliers]") {
  auto s = testdata::near_vertical(4, 3, 0.005);  // 8 observations, 6 unknowns
  s.problem.points[1].image(0) += 0.2;            // 40σ
  const auto sc = resection::data_snooping(s.problem, s.approximation);
  REQUIRE(sc.report.usable());
  CHECK(sc.refused);
  CHECK(sc.rejected.empty());
  CHECK(sc.problem.points.size() == 4);
  CHECK(sc.message.find("cannot be located") != std::string::npos);
  CHECK(sc.message.find("redundancy 2") != std::string::npos);
}

TEST_CASE("robust estimation rejects two 20-sigma blunders among 15 points", "[outliers]") {
  for (auto function : {resection::RobustFunction::danish, resection::RobustFunction::huber}) {
    for (unsigned seed : {11u, 12u, 13u, 14u, 15u}) {
      const double sigma = 0.005;
      auto s = testdata::near_vertical(15, seed, sigma);
      const auto clean = resection::solve(s.problem, s.approximation);
      REQUIRE(clean.usable());
      s.problem.points[3].image(0) += 20 * sigma;
      s.problem.points[11].image(1) -= 20 * sigma;
      resection::RobustOptions<double> ro;
      ro.function = function;
      const auto sc = resection::robust_adjustment(s.problem, s.approximation, {}, {}, ro);
      INFO(resection::to_string(function) << " seed " << seed << ": " << sc.message);
      REQUIRE(sc.report.usable());
      REQUIRE(sc.rejected.size() == 2);
      CHECK(sc.rejected[0].index == 3);
      CHECK(sc.rejected[0].coordinate == 0);
      CHECK(sc.rejected[1].index == 11);
      CHECK(sc.rejected[1].coordinate == 1);
      CHECK(sc.weights.size() == 15);
      CHECK(sc.weights[3] < 0.5);
      CHECK(sc.weights[0] == 1.0);
      // The answer is the clean one of the points kept: the plain adjustment of the same 13
      // points without the blunders (to 1e-9 σ).
      auto clean13 = s.problem;
      clean13.points.clear();
      const auto unblundered = testdata::near_vertical(15, seed, sigma);
      for (const std::size_t i : sc.kept) clean13.points.push_back(unblundered.problem.points[i]);
      const auto c13 = resection::solve(clean13, s.approximation);
      REQUIRE(c13.usable());
      const auto sd = sc.report.precision.std_dev_apriori;
      const auto d13 =
          (sc.report.estimate.to_vector() - c13.estimate.to_vector()).cwiseQuotient(sd).eval();
      CHECK(d13.cwiseAbs().maxCoeff() < 1e-6);
      // And the clean answer of all 15 points is within the precision of the final one: 1σ is
      // not guaranteed (dropping two good coordinates moves the estimate by up to about 1.4σ in
      // these scenes), 2σ is.
      const auto d =
          (sc.report.estimate.to_vector() - clean.estimate.to_vector()).cwiseQuotient(sd).eval();
      CHECK(d.cwiseAbs().maxCoeff() < 2.0);
      // The final precision is that of a plain adjustment of the 13 kept points.
      CHECK(sc.report.precision.redundancy == 2 * 13 - 6);
      for (const auto& p : sc.problem.points) CHECK(p.weight == 1.0);
    }
  }
}

TEST_CASE("robust weight functions", "[outliers]") {
  resection::RobustOptions<double> o;
  o.function = resection::RobustFunction::huber;
  CHECK(resection::robust_weight(o, 1.0) == 1.0);
  CHECK(resection::robust_weight(o, 3.0) == Approx(0.5));
  o.function = resection::RobustFunction::danish;
  CHECK(resection::robust_weight(o, 2.5) == 1.0);
  CHECK(resection::robust_weight(o, 5.0) == Approx(std::exp(1.0 - 4.0)));
  CHECK(resection::robust_weight(o, 100.0) == o.min_weight);
}

TEST_CASE("screening stops at a systematic error instead of removing points until the rest agree",
          "[outliers][limits]") {
  // Swapped x and y, or swapped E and N: every point is off, none is a blunder. Whatever
  // screening does, it must not end usable.
  const double sigma = 0.005;
  int failed = 0, cases = 0;
  for (unsigned seed = 1; seed <= 20 / testdata::kSeedShare; ++seed)
    for (int mistake = 0; mistake < 2; ++mistake) {
      auto s = testdata::near_vertical(12, 700 + seed, sigma);
      for (auto& p : s.problem.points)
        if (mistake == 0)
          std::swap(p.image.x(), p.image.y());
        else
          std::swap(p.ground.x(), p.ground.y());
      const auto snooped = resection::data_snooping(s.problem, s.approximation);
      const auto robust = resection::robust_adjustment(s.problem, s.approximation);
      for (const auto* sc : {&snooped, &robust}) {
        INFO("seed " << seed << ", mistake " << mistake << ": " << sc->report.message);
        CHECK_FALSE(sc->report.usable());
        ++cases;
        failed += sc->report.status == resection::Status::screening_failed ||
                  sc->report.status == resection::Status::camera_below_control;
      }
    }
  INFO(failed << " of " << cases << " named screening_failed or camera_below_control");
  CHECK(failed >= cases * 9 / 10);
}

TEST_CASE("screening removes at most its share of the points", "[outliers][limits]") {
  // Three 40σ blunders among 10 points: two may go (max(1, ⌊0.2·10⌋)), a third is refused
  // (the first fit being far worse than σ says, by the closed-form consensus, which leaves out
  // all three, before anything is removed).
  const double sigma = 0.005;
  int found = 0;
  for (unsigned seed : {31u, 32u, 33u}) {
    auto s = testdata::near_vertical(10, seed, sigma);
    for (const std::size_t i : {1u, 4u, 7u}) s.problem.points[i].image(0) += 40 * sigma;
    const auto sc = resection::data_snooping(s.problem, s.approximation);
    INFO("seed " << seed << ": " << sc.message);
    CHECK(sc.report.status == resection::Status::screening_failed);
    CHECK(sc.rejected.size() <= 2);
    CHECK(sc.message.find("it would remove 3 of 10 points, more than the 2 it may") !=
          std::string::npos);
    // Robust estimation ends unusable too (screening_failed, or a diagnosis of the weighted
    // adjustment that depends on the compiler's rounding).
    CHECK_FALSE(resection::robust_adjustment(s.problem, s.approximation).report.usable());
    // With a larger share the same blunders may all be found, and then nothing else.
    resection::QualityOptions<double> q;
    q.max_removed_share = 0.3;
    const auto more = resection::data_snooping(s.problem, s.approximation, {}, q);
    found += more.report.usable();
    if (!more.report.usable()) continue;
    REQUIRE(more.rejected.size() == 3);
    std::vector<std::size_t> removed;
    for (const auto& r : more.rejected) removed.push_back(r.index);
    std::sort(removed.begin(), removed.end());
    CHECK(removed == std::vector<std::size_t>{1, 4, 7});
  }
  CHECK(found >= 1);
}

TEST_CASE("max_removed and systematic follow their definitions", "[outliers][limits]") {
  const resection::QualityOptions<double> q;  // 0.2 and 0.5
  CHECK(resection::max_removed(q, 4) == 1);
  CHECK(resection::max_removed(q, 9) == 1);
  CHECK(resection::max_removed(q, 10) == 2);
  CHECK(resection::max_removed(q, 51) == 10);
  CHECK_FALSE(resection::systematic(q, 6, 12));
  CHECK(resection::systematic(q, 7, 12));
  CHECK_FALSE(resection::systematic(q, 0, 0));
}

namespace {

// The plain adjustment of the exercise without point 3: the answer a screening of the exercise
// with a blunder in point 3 must reach.
resection::Report<double> six_good_points() {
  auto six = testdata::exercise_problem();
  six.points.erase(six.points.begin() + 2);
  return resection::solve(six);
}

// The exercise with x of point 3 off by d [mm].
resection::Problem<double> blunder_in_point_3(double d) {
  auto p = testdata::exercise_problem();
  p.points[2].image.x() += d;
  return p;
}

}  // namespace

TEST_CASE("snooping finds one gross blunder of any size, from the consensus when it must",
          "[outliers][limits]") {
  // The exercise with x of point 3 off by 5 cm to 10 m. From 20 cm on, the adjustment of all
  // seven points fails (it diverges or N turns singular), at 5 cm it fits far worse than σ says
  // (a blunder of 125σ); snooping then removes the point that disagrees with the closed-form
  // consensus and starts from there. The answer must be the adjustment of the six good points.
  const auto clean = six_good_points();
  REQUIRE(clean.usable());
  for (const double d : {50.0, 200.0, 400.0, 1000.0, 10000.0}) {
    const auto p = blunder_in_point_3(d);
    const auto sc = resection::data_snooping(p);
    INFO("blunder " << d << " mm: " << sc.message);
    REQUIRE(sc.report.usable());
    REQUIRE(sc.rejected.size() == 1);
    CHECK(sc.rejected[0].index == 2);
    CHECK(sc.rejected[0].coordinate == 0);
    // Against the consensus v/σ is the blunder in σ = 0.40 mm.
    CHECK(std::abs(sc.rejected[0].statistic) > 0.9 * d / 0.40);
    CHECK(sc.rejected[0].by_consensus);
    CHECK(sc.from_consensus);
    CHECK((sc.report.estimate.position - clean.estimate.position).norm() < 1e-6);
  }
}

TEST_CASE("robust estimation finds one gross blunder of any size, from the consensus when it must",
          "[outliers][limits]") {
  // As above, with Danish and Huber weights: from 5 cm on the adjustment of all seven points
  // fails or fits far worse than σ = 0.40 mm says (a blunder of 125σ and more), so the IRLS
  // starts from the consensus pose and its weights. The answer must be the adjustment of the
  // six good points.
  const auto clean = six_good_points();
  REQUIRE(clean.usable());
  for (const auto function : {resection::RobustFunction::danish, resection::RobustFunction::huber})
    for (const double d : {50.0, 100.0, 200.0, 400.0, 1000.0, 10000.0}) {
      const auto p = blunder_in_point_3(d);
      resection::RobustOptions<double> robust;
      robust.function = function;
      const auto sc = resection::robust_adjustment(p, resection::Options<double>(), {}, robust);
      INFO(resection::to_string(function) << ", blunder " << d << " mm: " << sc.message);
      REQUIRE(sc.report.usable());
      REQUIRE(sc.rejected.size() == 1);
      CHECK(sc.rejected[0].index == 2);
      CHECK(sc.rejected[0].coordinate == 0);
      CHECK(sc.message.find("from the consensus") != std::string::npos);
      CHECK(sc.from_consensus);
      CHECK((sc.report.estimate.position - clean.estimate.position).norm() < 1e-6);
    }
}
