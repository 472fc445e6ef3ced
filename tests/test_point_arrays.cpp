// The control points as the caller's arrays (point_arrays.hpp, Problem::arrays): read in place
// in every layout a caller has, they give the same adjustment as the records of a file, for
// every entry point (solve, solve_compact, assess, the batch, the screening); and every
// malformed array is refused with a status and a message, never read out of bounds.

#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <resection/batch.hpp>
#include <resection/closed_form.hpp>
#include <resection/outliers.hpp>
#include <resection/quality.hpp>
#include <resection/simulation.hpp>
#include <resection/solve.hpp>
#include <string>
#include <vector>

#include "support/scenes.hpp"

namespace {

using resection::Problem;
using resection::Status;
using RowMajor2 = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;
using RowMajor3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

// The settings of a problem without its points.
Problem<double> settings_of(const Problem<double>& problem) {
  Problem<double> p = problem;
  p.points.clear();
  return p;
}

// The photo and ground coordinates of the records as n × 2 and n × 3 matrices.
template <class M2, class M3>
void coordinates(const Problem<double>& problem, M2& image, M3& ground) {
  const auto n = Eigen::Index(problem.points.size());
  image.resize(n, 2);
  ground.resize(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    image.row(i) = problem.points[std::size_t(i)].image.transpose();
    ground.row(i) = problem.points[std::size_t(i)].ground.transpose();
  }
}

// The records' coordinates as row-major matrices, which problems view (Problem::arrays).
struct RowArrays {
  RowMajor2 image;
  RowMajor3 ground;
  explicit RowArrays(const Problem<double>& records) { coordinates(records, image, ground); }
  void view_in(Problem<double>& p) const {
    p.arrays.image = image;
    p.arrays.ground = ground;
  }
};

struct Observation {
  double x, y, X, Y, Z;
};

// Same estimate and precision to rounding (the same arithmetic on the same numbers; the
// truth of the synthetic scene is checked separately).
void check_same(const resection::Solution<double>& a, const resection::Solution<double>& b) {
  REQUIRE(a.status == b.status);
  CHECK(a.iterations == b.iterations);
  CHECK((a.estimate.position - b.estimate.position).norm() < 1e-9);
  CHECK((a.estimate.to_vector() - b.estimate.to_vector()).tail<3>().norm() < 1e-12);
  CHECK(a.precision.sigma0_squared == Approx(b.precision.sigma0_squared).epsilon(1e-10));
  CHECK(a.precision.covariance.isApprox(b.precision.covariance, 1e-9));
  CHECK(a.model == b.model);
}

}  // namespace

TEST_CASE("arrays of every layout give the records' adjustment, near the synthetic truth",
          "[arrays]") {
  // UTM-sized coordinates: the reduction to the centroid must not depend on the layout.
  const auto scene =
      testdata::near_vertical(60, 11, 0.004, Eigen::Vector3d(512345.0, 7412345.0, 830.0));
  const auto records = resection::solve(scene.problem, scene.approximation);
  REQUIRE(records.usable());
  // Independent of the program: the noise is 0.004 mm at 1:10 000, so the centre is within a
  // few decimetres of the truth that made the photo coordinates.
  CHECK((records.estimate.position - scene.truth.position).norm() < 0.5);

  Problem<double> p = settings_of(scene.problem);
  SECTION("row-major Eigen matrices") {
    const RowArrays arrays(scene.problem);
    arrays.view_in(p);
    check_same(resection::solve(p, scene.approximation), records);
  }
  SECTION("column-major Eigen matrices, and blocks of a wider one") {
    Eigen::MatrixX2d image;
    Eigen::MatrixX3d ground;
    coordinates(scene.problem, image, ground);
    p.arrays.image = image;
    p.arrays.ground = ground;
    check_same(resection::solve(p, scene.approximation), records);
    Eigen::MatrixXd table(image.rows(), 7);  // id, x, y, X, Y, Z, something else
    table << Eigen::VectorXd::LinSpaced(image.rows(), 1, double(image.rows())), image, ground,
        Eigen::VectorXd::Zero(image.rows());
    p.arrays.image = table.middleCols(1, 2);
    p.arrays.ground = table.middleCols(3, 3);
    check_same(resection::solve(p, scene.approximation), records);
  }
  SECTION("an array of structs, and vectors of Eigen vectors") {
    std::vector<Observation> obs;
    for (const auto& c : scene.problem.points)
      obs.push_back({c.image.x(), c.image.y(), c.ground.x(), c.ground.y(), c.ground.z()});
    const auto stride = std::ptrdiff_t(sizeof(Observation));
    p.arrays.image = resection::StridedRows<double, 2>(&obs[0].x, obs.size(), stride);
    p.arrays.ground = resection::StridedRows<double, 3>(&obs[0].X, obs.size(), stride);
    check_same(resection::solve(p, scene.approximation), records);
    check_same(resection::solve_compact(p, scene.approximation),
               resection::solve_compact(scene.problem, scene.approximation));
    std::vector<Eigen::Vector2d> image;
    std::vector<Eigen::Vector3d> ground;
    for (const auto& c : scene.problem.points) image.push_back(c.image), ground.push_back(c.ground);
    p.arrays.image = image;
    p.arrays.ground = ground;
    check_same(resection::solve(p, scene.approximation), records);
  }
  SECTION("without an approximation: the closed-form start reads them too") {
    const RowArrays arrays(scene.problem);
    arrays.view_in(p);
    const auto r = resection::solve(p);
    REQUIRE(r.usable());
    CHECK(r.approximation_source == resection::ApproximationSource::closed_form);
    check_same(r, resection::solve(scene.problem));
  }
}

TEST_CASE("per-point σ, ρ, weights and ground σ from arrays take the general model as records",
          "[arrays]") {
  auto scene = testdata::near_vertical(40, 12, 0.004);
  const std::size_t n = scene.problem.points.size();
  Eigen::MatrixX2d sigma(Eigen::Index(n), 2);
  Eigen::VectorXd rho(static_cast<Eigen::Index>(n)), weight(static_cast<Eigen::Index>(n));
  Eigen::MatrixX3d ground_sigma(Eigen::Index(n), 3);
  for (std::size_t i = 0; i < n; ++i) {
    auto& c = scene.problem.points[i];
    c.sigma << 0.003 + 0.001 * double(i % 3), 0.004;
    c.rho = i % 4 == 0 ? 0.2 : 0.0;
    c.weight = i % 5 == 0 ? 0.5 : 1.0;
    c.ground_sigma = i % 7 == 0 ? Eigen::Vector3d(0.05, 0.05, 0.1) : Eigen::Vector3d::Zero();
    sigma.row(Eigen::Index(i)) = c.sigma.transpose();
    rho(Eigen::Index(i)) = c.rho;
    weight(Eigen::Index(i)) = c.weight;
    ground_sigma.row(Eigen::Index(i)) = c.ground_sigma.transpose();
  }
  const auto records = resection::solve(scene.problem, scene.approximation);
  REQUIRE(records.usable());
  REQUIRE(records.model == resection::ModelKind::general);
  Problem<double> p = settings_of(scene.problem);
  const RowArrays arrays(scene.problem);
  arrays.view_in(p);
  p.arrays.sigma = sigma;
  p.arrays.rho = rho;
  p.arrays.weight = weight;
  p.arrays.ground_sigma = ground_sigma;
  const auto r = resection::solve(p, scene.approximation);
  check_same(r, records);
  REQUIRE(r.ground.size() == records.ground.size());
  for (std::size_t k = 0; k < r.ground.size(); ++k)
    CHECK((r.ground[k].adjusted - records.ground[k].adjusted).norm() < 1e-9);
  CHECK(r.relative_precision == records.relative_precision);
}

TEST_CASE("assess(), the batch and the screening take arrays", "[arrays]") {
  auto scene = testdata::near_vertical(30, 13, 0.004);
  scene.problem.points[7].image += Eigen::Vector2d(0.08, -0.05);  // a blunder, 20 σ
  Problem<double> p = settings_of(scene.problem);
  const RowArrays arrays(scene.problem);
  arrays.view_in(p);
  std::vector<std::string> ids;
  for (const auto& c : scene.problem.points) ids.push_back(c.id);
  p.arrays.id = ids;

  const auto ra = resection::solve(p, scene.approximation);
  const auto rr = resection::solve(scene.problem, scene.approximation);
  const auto qa = resection::assess(p, ra);
  const auto qr = resection::assess(scene.problem, rr);
  REQUIRE(qa.points.size() == 30);
  REQUIRE(qr.points.size() == 30);
  CHECK(qa.worst_point == 7);
  CHECK(qa.worst_point == qr.worst_point);
  for (std::size_t i = 0; i < 30; ++i) {
    CHECK(qa.points[i].redundancy.isApprox(qr.points[i].redundancy, 1e-9));
    CHECK(qa.points[i].w.isApprox(qr.points[i].w, 1e-9));
  }
  // Redundancy numbers sum to the redundancy r = 2n − 6.
  double sum = 0;
  for (const auto& q : qa.points) sum += q.redundancy.sum();
  CHECK(sum == Approx(2 * 30 - 6).epsilon(1e-9));

  const std::vector<Problem<double>> problems = {p, scene.problem};
  const std::vector<resection::ExteriorOrientation<double>> starts = {scene.approximation,
                                                                      scene.approximation};
  const auto batch = resection::solve_batch(problems, starts, {}, 2);
  REQUIRE(batch.size() == 2);
  check_same(batch[0], batch[1]);

  const auto snooped = resection::data_snooping(p, scene.approximation);
  const auto snooped_records = resection::data_snooping(scene.problem, scene.approximation);
  REQUIRE(snooped.report.usable());
  REQUIRE(!snooped.rejected.empty());
  CHECK(snooped.rejected[0].id == scene.problem.points[7].id);  // named by the caller's id
  REQUIRE(snooped.rejected.size() == snooped_records.rejected.size());
  for (std::size_t k = 0; k < snooped.rejected.size(); ++k)
    CHECK(snooped.rejected[k].id == snooped_records.rejected[k].id);
  CHECK(snooped.problem.points.size() == 30 - snooped.rejected.size());  // records
  check_same(snooped.report, snooped_records.report);
}

TEST_CASE("messages name an array's point by its id, or by #row counted from 0", "[arrays]") {
  const auto scene = testdata::near_vertical(12, 14, 0.004);
  Problem<double> p = settings_of(scene.problem);
  RowMajor2 image;
  RowMajor3 ground;
  coordinates(scene.problem, image, ground);
  image(5, 1) = std::nan("");
  p.arrays.image = image;
  p.arrays.ground = ground;
  auto r = resection::solve(p, scene.approximation);
  CHECK(r.status == Status::invalid_input);
  CHECK(r.point == 5);
  CHECK_THAT(r.message, Catch::Contains("point #5 has a coordinate that is not a finite number"));
  std::vector<std::string> ids(12, "x");
  ids[5] = "BM17";
  p.arrays.id = ids;
  r = resection::solve(p, scene.approximation);
  CHECK_THAT(r.message, Catch::Contains("point BM17 has a coordinate"));
}

TEST_CASE("malformed arrays are refused with invalid_input, never read", "[arrays]") {
  const auto scene = testdata::near_vertical(10, 15, 0.004);
  RowMajor2 image;
  RowMajor3 ground;
  coordinates(scene.problem, image, ground);
  auto refused = [&](const Problem<double>& p, const char* why) {
    const auto r = resection::solve(p, scene.approximation);
    CHECK(r.status == Status::invalid_input);
    CHECK_THAT(r.message, Catch::Contains(why));
    CHECK(resection::solve_compact(p, scene.approximation).status == Status::invalid_input);
    CHECK(resection::solve(p).status == Status::invalid_input);
    CHECK_FALSE(resection::validate(p).ok);
  };
  Problem<double> p = settings_of(scene.problem);
  p.arrays.image = image;
  p.arrays.ground = ground;
  REQUIRE(resection::solve(p, scene.approximation).usable());

  SECTION("fewer ground rows than photo rows") {
    p.arrays.ground = ground.topRows(9);
    refused(p, "the array of ground coordinates has 9 rows, the photo coordinates 10");
  }
  SECTION("a matrix with the wrong number of columns") {
    const Eigen::MatrixXd wide = Eigen::MatrixXd::Ones(10, 3);
    p.arrays.image = wide;
    refused(p, "the array of photo coordinates needs 2 (x, y) columns");
  }
  SECTION("an optional array of another length") {
    const Eigen::MatrixX2d sigma = Eigen::MatrixX2d::Constant(4, 2, 0.004);
    p.arrays.sigma = sigma;
    refused(p, "the array of photo standard deviations has 4 rows");
  }
  SECTION("records and arrays at once") {
    p.points = scene.problem.points;
    refused(p, "both as records (points) and as arrays");
  }
  SECTION("a photo array without ground coordinates") {
    p.arrays.ground = resection::StridedRows<double, 3>();
    refused(p, "the array of ground coordinates has 0 rows");
  }
  SECTION("a negative σ and a ρ of 1 in the arrays, named by row") {
    Eigen::MatrixX2d sigma = Eigen::MatrixX2d::Constant(10, 2, 0.004);
    sigma(3, 0) = -0.004;
    p.arrays.sigma = sigma;
    refused(p, "point #3 has a standard deviation");
    p.arrays.sigma = resection::StridedRows<double, 2>();
    const Eigen::VectorXd rho = Eigen::VectorXd::Ones(10);
    p.arrays.rho = rho;
    refused(p, "point #0 has a correlation");
  }
  SECTION("too few rows") {
    p.arrays.image = image.topRows(2);
    p.arrays.ground = ground.topRows(2);
    const auto r = resection::solve(p, scene.approximation);
    CHECK(r.status == Status::too_few_points);
  }
}

TEST_CASE("every entry point refuses unreadable arrays without reading them", "[arrays]") {
  const auto scene = testdata::near_vertical(12, 17, 0.004);
  const RowArrays arrays(scene.problem);
  const RowMajor3 five = arrays.ground.topRows(5);  // 5 ground rows for 12 photo rows
  Problem<double> good = settings_of(scene.problem);
  arrays.view_in(good);
  const auto report = resection::solve(good, scene.approximation);
  REQUIRE(report.usable());
  std::vector<Problem<double>> bad(4, good);
  bad[0].arrays.ground = five;
  bad[1].points = scene.problem.points;  // records and arrays at once
  const std::vector<std::string> three_ids = {"a", "b", "c"};
  bad[2].arrays.id = three_ids;
  bad[3].arrays.image = Eigen::Map<const RowMajor2>(nullptr, 12, 2);
  for (const auto& p : bad) {
    CHECK_FALSE(resection::validate(p).ok);
    CHECK(resection::solve(p).status == Status::invalid_input);
    CHECK(resection::data_snooping(p, scene.approximation).report.status == Status::invalid_input);
    CHECK(resection::data_snooping(p).report.status == Status::invalid_input);
    CHECK(resection::robust_adjustment(p).report.status == Status::invalid_input);
    auto r = report;
    CHECK_FALSE(resection::reject_spoilt_fit(p, {}, {}, r));
    CHECK_FALSE(resection::simulate(p, scene.truth).ok());
    CHECK_FALSE(resection::closed_form_start(p).ok);
    CHECK(resection::cast_problem<float>(p).points.empty());
    const auto q = resection::assess(p, report);
    CHECK_FALSE(q.computed);
    CHECK_FALSE(q.message.empty());
    CHECK_FALSE(report.adjusted_observation(p, 0).allFinite());
  }
  CHECK_THAT(resection::validate(bad[3]).message,
             Catch::Contains("the array of photo coordinates has 12 rows but no data"));
  CHECK_THAT(resection::data_snooping(bad[1]).message, Catch::Contains("both as records"));
  CHECK(report.adjusted_observation(good, 11).allFinite());
  CHECK_FALSE(report.adjusted_observation(good, 12).allFinite());  // no point 12
}

TEST_CASE("a point's own sigma counts when any entry is given, and is validated", "[arrays]") {
  auto scene = testdata::near_vertical(12, 18, 0.004);
  auto refused = [&](const Problem<double>& p, const char* why) {
    const auto r = resection::solve(p, scene.approximation);
    CHECK(r.status == Status::invalid_input);
    CHECK_THAT(r.message, Catch::Contains(why));
    CHECK(resection::solve_compact(p, scene.approximation).status == Status::invalid_input);
    CHECK(resection::data_snooping(p, scene.approximation).report.status == Status::invalid_input);
  };
  SECTION("a negative ground sigma, which the plain model would have taken as fixed") {
    scene.problem.points[4].ground_sigma << -1, -1, -1;
    refused(scene.problem, "point P5 has a standard deviation of its ground coordinates");
  }
  SECTION("a NaN beside a negative photo sigma") {
    scene.problem.points[2].sigma << std::nan(""), -5;
    refused(scene.problem, "point P3 has a standard deviation of its photo coordinates");
  }
  SECTION("a bad weight or an infinite coordinate before the screening resets the weights") {
    scene.problem.points[6].weight = -2;
    refused(scene.problem, "point P7 has a weight factor");
    scene.problem.points[6].weight = 1;
    scene.problem.points[6].image.x() = std::numeric_limits<double>::infinity();
    refused(scene.problem, "point P7 has a coordinate that is not a finite number");
  }
}
