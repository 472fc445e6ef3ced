// detail/kernels/: every speed kernel of the plain collinearity model against its plain
// reference (the image-frame normal equations against Σ JᵀPJ of the collinearity Jacobian,
// written out again here; two points at a time against one; the AVX2 copy against the
// portable one), and the whole solver with every kernel off against it with every kernel on.

#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <resection/batch.hpp>
#include <resection/detail/kernels/image_frame_sums.hpp>
#include <resection/detail/kernels/switches.hpp>
#include <resection/models/plain_model.hpp>
#include <resection/solve.hpp>

#include "support/sanitizer.hpp"
#include "support/scenes.hpp"

namespace kernels = resection::detail::kernels;

namespace {

// An accumulator for PlainModel::linearize() that keeps what the model adds.
struct Captured {
  Eigen::Matrix<double, 6, 6> N = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
  double vtpv = 0;
  template <class A, class B>
  void add_normal(const Eigen::MatrixBase<A>& Nb, const Eigen::MatrixBase<B>& gb, double e) {
    N += Nb;
    g += gb;
    vtpv += e;
  }
};

// A strongly tilted scene (φ = 55°, ω = −35°, any κ) so that every term of T = [s_ω s_φ s_κ]
// matters.
resection::Problem<double> tilted_scene(unsigned seed, resection::ExteriorOrientation<double>* eo) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  resection::Problem<double> p;
  p.interior.f = 100;
  p.interior.x0 = 0.3;
  p.interior.y0 = -0.2;
  p.image_sigma << 0.004, 0.007;
  p.sigma_given = true;
  *eo = resection::ExteriorOrientation<double>::from_degrees(310, -220, 90, -35, 55, 170 * U(rng));
  const Eigen::Matrix3d M = resection::rotation_matrix(eo->omega, eo->phi, eo->kappa);
  for (int i = 0; i < 25; ++i) {
    // Points 200–400 m in front of the camera along its axis (−z of the image frame).
    const Eigen::Vector3d q(60 * U(rng), 60 * U(rng), -300 + 100 * U(rng));
    resection::ControlPoint<double> c;
    c.id = std::to_string(i);
    c.ground = eo->position + M.transpose() * q;
    c.image = resection::project(*eo, p.interior, c.ground);
    c.weight = 1 + 0.5 * (i % 3);
    p.points.push_back(c);
  }
  return p;
}

// The pass of the tilted scene away from the truth (so that the residuals are not 0), with
// the first n points taken every `step`.
kernels::PointPass<double> tilted_pass(const resection::Problem<double>& problem,
                                       const resection::ExteriorOrientation<double>& truth,
                                       std::size_t step, std::size_t count) {
  kernels::PointPass<double> pass;
  const auto points = resection::detail::points_of(problem);
  pass.ground = points.ground;
  pass.image = points.image;
  pass.weight = points.weight;
  pass.angles = truth.to_vector().tail<3>() + Eigen::Vector3d(0.01, -0.02, 0.015);
  pass.M = resection::rotation_matrix(pass.angles(0), pass.angles(1), pass.angles(2));
  pass.f = problem.interior.f;
  pass.x0 = problem.interior.x0;
  pass.y0 = problem.interior.y0;
  pass.g0 = Eigen::Vector3d(300, -200, 10);
  pass.c = truth.position + Eigen::Vector3d(3, -2, 1) - pass.g0;
  pass.wx = 1 / (0.004 * 0.004);
  pass.wy = 1 / (0.007 * 0.007);
  pass.step = step;
  pass.n = (count - 1) * step + 1;
  return pass;
}

// Every switch set to `on`, restored to all on at the end of the scope.
struct AllKernels {
  explicit AllKernels(bool on) {
    kernels::switches() = kernels::Switches();
    if (on) return;
    auto& s = kernels::switches();
    s.image_frame_sums = s.lanes = s.avx2 = false;
  }
  ~AllKernels() { kernels::switches() = kernels::Switches(); }
};

}  // namespace

TEST_CASE("the image-frame normal equations equal Σ JᵀPJ of the collinearity Jacobian",
          "[kernels]") {
  for (const bool kernel : {true, false}) {
    kernels::switches().image_frame_sums = kernel;
    for (unsigned seed : {1u, 2u, 3u}) {
      resection::ExteriorOrientation<double> truth;
      const auto problem = tilted_scene(seed, &truth);
      const Eigen::Vector3d g(300, -200, 10);  // any reduction point
      const resection::detail::PlainModel<double> model(problem, g);
      Eigen::Matrix<double, 6, 1> x = truth.to_vector();
      x.head<3>() += Eigen::Vector3d(3, -2, 1) - g;
      x.tail<3>() += Eigen::Vector3d(0.01, -0.02, 0.015);
      Captured got;
      model.linearize(x, got);
      // The 2×6 Jacobian of collinearity.hpp, point by point, written out here.
      auto eo = resection::ExteriorOrientation<double>::from_vector(x);
      Eigen::Matrix<double, 6, 6> N = Eigen::Matrix<double, 6, 6>::Zero();
      Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
      double vtpv = 0;
      for (const auto& c : problem.points) {
        const Eigen::Vector3d X = c.ground - g;
        const auto J = resection::collinearity_jacobian(eo, problem.interior, X);
        const Eigen::Vector2d r = resection::project(eo, problem.interior, X) - c.image;
        const Eigen::Matrix2d P =
            c.weight * problem.image_sigma.cwiseAbs2().cwiseInverse().asDiagonal().toDenseMatrix();
        N += J.transpose() * P * J;
        b += J.transpose() * P * r;
        vtpv += r.dot(P * r);
      }
      INFO("kernel " << kernel << ", seed " << seed);
      CHECK((got.N - N).cwiseAbs().maxCoeff() <= 1e-10 * N.cwiseAbs().maxCoeff());
      CHECK((got.g - b).cwiseAbs().maxCoeff() <= 1e-10 * b.cwiseAbs().maxCoeff());
      CHECK(got.vtpv == Approx(vtpv).epsilon(1e-12));
      CHECK(vtpv > 1.0);  // the point is away from the minimum
    }
  }
  kernels::switches() = kernels::Switches();
}

TEST_CASE("the kernels read column-major arrays as they read the records", "[kernels][arrays]") {
  resection::ExteriorOrientation<double> truth;
  const auto records = tilted_scene(6, &truth);
  const auto n = Eigen::Index(records.points.size());
  Eigen::MatrixX2d image(n, 2);  // column-major: a column stride of n values
  Eigen::MatrixX3d ground(n, 3);
  Eigen::VectorXd weight(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    image.row(i) = records.points[std::size_t(i)].image.transpose();
    ground.row(i) = records.points[std::size_t(i)].ground.transpose();
    weight(i) = records.points[std::size_t(i)].weight;
  }
  resection::Problem<double> arrays = records;
  arrays.points.clear();
  arrays.arrays.image = image;
  arrays.arrays.ground = ground;
  arrays.arrays.weight = weight;
  for (const bool on : {true, false}) {
    const AllKernels kernels_on(on);
    for (std::size_t step = 1; step <= 3; ++step)
      for (std::size_t count : {std::size_t(1), std::size_t(5), std::size_t(8)}) {
        const auto a = tilted_pass(arrays, truth, step, count);
        const auto r = tilted_pass(records, truth, step, count);
        Eigen::Matrix<double, 6, 6> Na, Nr;
        Eigen::Matrix<double, 6, 1> ga, gr;
        double ea = 0, er = 0;
        const double sk = std::sin(a.angles(2)), ck = std::cos(a.angles(2));
        kernels::normal_equations(a, sk, ck, Na, ga, ea);
        kernels::normal_equations(r, sk, ck, Nr, gr, er);
        INFO("kernels " << on << ", step " << step << ", " << count << " points");
        CHECK(Na == Nr);  // the same values in the same order of operations
        CHECK(ga == gr);
        CHECK(ea == er);
        CHECK(er > 0.0);
      }
  }
}

TEST_CASE("the image-frame sums agree with the reference for every count and step", "[kernels]") {
  resection::ExteriorOrientation<double> truth;
  const auto problem = tilted_scene(5, &truth);
  for (std::size_t step = 1; step <= 3; ++step)
    for (std::size_t count = 1; count <= 8; ++count) {  // points i = 0, step, … < n
      const auto pass = tilted_pass(problem, truth, step, count);
      Eigen::Matrix<double, 6, 6> N, Nr;
      Eigen::Matrix<double, 6, 1> g, gr;
      double e = 0, er = 0;
      kernels::normal_equations(pass, std::sin(pass.angles(2)), std::cos(pass.angles(2)), N, g, e);
      kernels::normal_equations_reference(pass, Nr, gr, er);
      INFO("step " << step << ", " << count << " points");
      CHECK((N - Nr).cwiseAbs().maxCoeff() <= 1e-12 * Nr.cwiseAbs().maxCoeff());
      CHECK((g - gr).cwiseAbs().maxCoeff() <= 1e-11 * gr.cwiseAbs().maxCoeff());
      CHECK(e == Approx(er).epsilon(1e-12));
      CHECK(er > 1.0);
    }
}

TEST_CASE("the AVX2 image-frame sums equal the portable ones, for every count of the last four",
          "[kernels]") {
  if constexpr (!kernels::kAvx2) {
    WARN("this build has no AVX2 copy (header-only, or not x86-64): nothing to compare");
  } else {
    if (!kernels::avx2_usable()) {
      WARN("this CPU has no AVX2 and FMA: image_frame_sums_avx2() is not run here");
      return;
    }
    resection::ExteriorOrientation<double> truth;
    const auto problem = tilted_scene(5, &truth);
    for (std::size_t step = 1; step <= 3; ++step)
      for (std::size_t count = 1; count <= 8; ++count) {
        const auto pass = tilted_pass(problem, truth, step, count);
        kernels::PointSums<double> portable, avx;
        kernels::image_frame_sums(pass, portable);
        kernels::image_frame_sums_avx2(pass, avx);
        INFO("step " << step << ", " << count << " points");
        auto close = [](const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
          return (a - b).cwiseAbs().maxCoeff() <= 1e-13 * b.cwiseAbs().maxCoeff();
        };
        CHECK(close(avx.A, portable.A));
        CHECK(close(avx.B, portable.B));
        CHECK(close(avx.C, portable.C));
        CHECK(avx.A(0, 1) == 0.0);
        for (int k = 0; k < 6; ++k) CHECK(avx.gH[k] == Approx(portable.gH[k]).epsilon(1e-12));
        CHECK(avx.vtpv == Approx(portable.vtpv).epsilon(1e-13));
        CHECK(portable.vtpv > 1.0);  // away from the minimum: the sums are not trivially 0
      }
  }
}

TEST_CASE("the image-frame sums two points at a time equal those of one point at a time",
          "[kernels]") {
  resection::ExteriorOrientation<double> truth;
  const auto problem = tilted_scene(7, &truth);
  for (std::size_t step = 1; step <= 3; ++step)
    for (std::size_t count = 1; count <= 8; ++count) {
      const auto pass = tilted_pass(problem, truth, step, count);
      kernels::PointSums<double> two, one;
      kernels::image_frame_sums(pass, two);
      kernels::image_frame_sums_one_by_one(pass, one);
      INFO("step " << step << ", " << count << " points");
      CHECK((two.A - one.A).cwiseAbs().maxCoeff() <= 1e-13 * one.A.cwiseAbs().maxCoeff());
      CHECK((two.B - one.B).cwiseAbs().maxCoeff() <= 1e-13 * one.B.cwiseAbs().maxCoeff());
      CHECK((two.C - one.C).cwiseAbs().maxCoeff() <= 1e-13 * one.C.cwiseAbs().maxCoeff());
      for (int k = 0; k < 6; ++k) CHECK(two.gH[k] == Approx(one.gH[k]).epsilon(1e-12));
      CHECK(two.vtpv == Approx(one.vtpv).epsilon(1e-13));
      CHECK(one.vtpv > 1.0);
    }
}

TEST_CASE("the solver with every kernel off gives the answers it gives with every kernel on",
          "[kernels][solve]") {
  // 25 001 points: the subsampled first iterations (10 s under ASan, where "solve: the
  // subsampled first iterations …" runs that path)
  for (int n : {5, 12, 40, testdata::kSceneShare == 1 ? 25001 : 40}) {
    const auto s = testdata::near_vertical(n, unsigned(n) + 7, 0.005);
    resection::Report<double> on, off;
    {
      const AllKernels all(true);
      on = resection::solve(s.problem, s.approximation);
    }
    {
      const AllKernels none(false);
      off = resection::solve(s.problem, s.approximation);
    }
    INFO(n << " points");
    REQUIRE(on.usable());
    REQUIRE(off.usable());
    CHECK((on.estimate.position - off.estimate.position).norm() <= 1e-9);
    CHECK((on.estimate.to_vector() - off.estimate.to_vector()).tail<3>().norm() <= 1e-12);
    CHECK(on.precision.vtpv == Approx(off.precision.vtpv).epsilon(1e-9));
    CHECK((on.precision.covariance_apriori - off.precision.covariance_apriori).norm() <=
          1e-9 * on.precision.covariance_apriori.norm());
    const auto compact_on = resection::solve_compact(s.problem, s.approximation);
    CHECK((compact_on.estimate.position - on.estimate.position).norm() <= 1e-9);
  }
}
