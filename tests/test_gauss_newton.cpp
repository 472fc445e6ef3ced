// gauss_newton.hpp: the accumulator against a dense AᵀPA, the scaled Cholesky against Eigen,
// and the generic adjuster on small non-photogrammetric models, one test per status.

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <resection/gauss_newton.hpp>

#include "support/eigen_matchers.hpp"

using resection::GaussNewtonStatus;

namespace {

/// The smallest eigenvalue of a symmetric 6×6 matrix by cyclic Jacobi rotations: each rotation
/// in the (p, q) plane, t = sgn(θ)/(|θ| + √(θ² + 1)) with θ = (a_qq − a_pp)/(2·a_pq), zeroes
/// a_pq, and the sweeps end when the off-diagonal part has vanished. An independent reference
/// (about 19 s less to compile than Eigen's SelfAdjointEigenSolver).
double smallest_eigenvalue(Eigen::Matrix<double, 6, 6> A) {
  for (int sweep = 0; sweep < 50; ++sweep) {
    double off = 0;
    for (int p = 0; p < 6; ++p)
      for (int q = p + 1; q < 6; ++q) off += A(p, q) * A(p, q);
    if (off <= 1e-300) break;
    for (int p = 0; p < 6; ++p)
      for (int q = p + 1; q < 6; ++q) {
        if (A(p, q) == 0) continue;
        const double theta = (A(q, q) - A(p, p)) / (2 * A(p, q));
        const double t = (theta >= 0 ? 1 : -1) / (std::abs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1 / std::sqrt(t * t + 1), sn = t * c;
        for (int k = 0; k < 6; ++k) {  // A·J: columns p and q
          const double kp = A(k, p), kq = A(k, q);
          A(k, p) = c * kp - sn * kq;
          A(k, q) = sn * kp + c * kq;
        }
        for (int k = 0; k < 6; ++k) {  // Jᵀ·(A·J): rows p and q
          const double pk = A(p, k), qk = A(q, k);
          A(p, k) = c * pk - sn * qk;
          A(q, k) = sn * pk + c * qk;
        }
      }
  }
  return A.diagonal().minCoeff();
}

}  // namespace

TEST_CASE("the Jacobi reference finds the smallest eigenvalue of a known spectrum",
          "[gauss_newton]") {
  // Q·diag(λ)·Qᵀ with Q orthogonal (Householder of a fixed vector): the eigenvalues are λ.
  Eigen::Matrix<double, 6, 1> v;
  v << 1, -2, 0.5, 3, -1, 2;
  const Eigen::Matrix<double, 6, 6> Q =
      Eigen::Matrix<double, 6, 6>::Identity() - 2 * v * v.transpose() / v.squaredNorm();
  Eigen::Matrix<double, 6, 1> lambda;
  lambda << 4.0, 0.7, 2.5, 0.013, 1.9, 9.0;
  const Eigen::Matrix<double, 6, 6> A = Q * lambda.asDiagonal() * Q.transpose();
  CHECK(smallest_eigenvalue(A) == Approx(0.013).epsilon(1e-12));
}

TEST_CASE("NormalEquations equals the dense A^T P A, A^T P r, r^T P r", "[gauss_newton]") {
  std::mt19937 rng(31);
  std::normal_distribution<double> G;
  const int blocks = 9, u = 5;
  Eigen::MatrixXd A(2 * blocks, u), P = Eigen::MatrixXd::Zero(2 * blocks, 2 * blocks);
  Eigen::VectorXd r(2 * blocks);
  resection::NormalEquations<double, Eigen::Dynamic> ne(u);
  resection::NormalEquations<double, 5> fixed(u);
  for (int b = 0; b < blocks; ++b) {
    Eigen::Matrix<double, 2, 5> J;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < u; ++j) J(i, j) = G(rng);
    const Eigen::Vector2d rb(G(rng), G(rng));
    Eigen::Matrix2d Pb;
    if (b % 2 == 0) {  // full SPD weight
      const double s = 0.3 * G(rng);
      Pb << 2.0, s, s, 1.5;
      ne.add(J, rb, Pb);
      fixed.add(J, rb, Pb);
    } else {  // diagonal weight
      const Eigen::Vector2d w(1.0 + b, 0.5 + b);
      Pb = w.asDiagonal();
      ne.add_diagonal(J, rb, w);
      fixed.add_diagonal(J, rb, w);
    }
    A.middleRows(2 * b, 2) = J;
    r.segment<2>(2 * b) = rb;
    P.block<2, 2>(2 * b, 2 * b) = Pb;
  }
  const Eigen::MatrixXd N = A.transpose() * P * A;
  CHECK_THAT(testdata::dense(ne.normal_matrix()), testdata::IsApprox(N, 1e-12));
  CHECK_THAT(testdata::dense(fixed.normal_matrix()), testdata::IsApprox(N, 1e-12));
  CHECK_THAT(testdata::dense(ne.gradient()), testdata::IsApprox(A.transpose() * P * r, 1e-12));
  CHECK(ne.vtpv() == Approx(r.dot(P * r)).epsilon(1e-13));
  CHECK(ne.all_finite());
  ne.reset();
  CHECK(ne.normal_matrix().isZero(0.0));
  CHECK(ne.vtpv() == 0.0);
}

TEST_CASE("ScaledCholesky solves, inverts and measures the conditioning", "[gauss_newton]") {
  std::mt19937 rng(32);
  std::normal_distribution<double> G;
  Eigen::Matrix<double, 6, 6> B;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) B(i, j) = G(rng);
  // Badly scaled on purpose (metres against radians): the scaling must not matter.
  const Eigen::Matrix<double, 6, 1> s =
      (Eigen::Matrix<double, 6, 1>() << 1e-2, 1e-2, 1e-2, 1e5, 1e5, 1e5).finished();
  const Eigen::Matrix<double, 6, 6> N =
      s.asDiagonal() * (B * B.transpose() + 0.1 * Eigen::Matrix<double, 6, 6>::Identity()) *
      s.asDiagonal();
  resection::ScaledCholesky<double, 6> chol(6);
  REQUIRE(chol.compute(N));
  const Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Random();
  const Eigen::Matrix<double, 6, 1> x_ref = N.ldlt().solve(b);
  CHECK((chol.solve(b) - x_ref).norm() <= 1e-9 * x_ref.norm());
  double rcond = 0;
  const Eigen::Matrix<double, 6, 6> Ninv = chol.inverse(&rcond);
  CHECK((Ninv - N.inverse()).norm() <= 1e-9 * N.inverse().norm());
  const Eigen::Matrix<double, 6, 1> d = N.diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::Matrix<double, 6, 6> Ns = d.asDiagonal() * N * d.asDiagonal();
  const double exact = 1.0 / (Ns.cwiseAbs().colwise().sum().maxCoeff() *
                              Ns.inverse().cwiseAbs().colwise().sum().maxCoeff());
  CHECK(rcond == Approx(exact).epsilon(1e-8));
  CHECK(chol.min_pivot() >= smallest_eigenvalue(Ns) * (1 - 1e-12));

  Eigen::Matrix<double, 6, 6> not_pd = N;
  not_pd(5, 5) = -1;
  CHECK_FALSE(chol.compute(not_pd));
  Eigen::Matrix<double, 6, 6> rank5 = Ns;
  rank5.row(5) = rank5.row(4);
  rank5.col(5) = rank5.col(4);
  // Exactly singular: a zero or negative pivot, or one at the level of rounding.
  const bool factored = chol.compute(rank5);
  CHECK((!factored || chol.min_pivot() < 1e-12));
}

namespace {

// y = a·exp(b·t) + c: a small nonlinear least-squares problem with a known solution.
template <int U>
struct ExpModel {
  using Scalar = double;
  static constexpr int kNumParams = U;
  using Vector = Eigen::Matrix<double, U, 1>;
  std::vector<double> t, y;
  int num_params() const { return 3; }
  template <class Acc>
  Eigen::Index linearize(const Vector& x, Acc& acc) const {
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double e = std::exp(x(1) * t[i]);
      Eigen::Matrix<double, 1, U> J(1, 3);
      J << e, x(0) * t[i] * e, 1.0;
      const Eigen::Matrix<double, 1, 1> r(x(0) * e + x(2) - y[i]);
      acc.add(J, r, Eigen::Matrix<double, 1, 1>::Identity());
    }
    return -1;
  }
  double vtpv(const Vector& x) const {
    double s = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double r = x(0) * std::exp(x(1) * t[i]) + x(2) - y[i];
      s += r * r;
    }
    return s;
  }
};

template <int U>
ExpModel<U> exp_model() {
  ExpModel<U> m;
  for (int i = 0; i < 20; ++i) {
    m.t.push_back(0.25 * i);
    m.y.push_back(2.0 * std::exp(-0.5 * 0.25 * i) + 1.0);
  }
  return m;
}

// One parameter, r = ∛p: Gauss–Newton maps p to −2p, so vᵀPv = p^(2/3) grows every step.
struct CubeRootModel {
  using Scalar = double;
  static constexpr int kNumParams = 1;
  using Vector = Eigen::Matrix<double, 1, 1>;
  int num_params() const { return 1; }
  template <class Acc>
  Eigen::Index linearize(const Vector& x, Acc& acc) const {
    const double c = std::cbrt(x(0));
    acc.add(Eigen::Matrix<double, 1, 1>(1.0 / (3.0 * c * c)), Eigen::Matrix<double, 1, 1>(c),
            Eigen::Matrix<double, 1, 1>::Identity());
    return -1;
  }
  double vtpv(const Vector& x) const { return std::pow(std::cbrt(x(0)), 2); }
};

// Linear r = p − 10, reporting block 0 as not finite once p > 5.
struct FailingModel {
  using Scalar = double;
  static constexpr int kNumParams = 1;
  using Vector = Eigen::Matrix<double, 1, 1>;
  int num_params() const { return 1; }
  template <class Acc>
  Eigen::Index linearize(const Vector& x, Acc& acc) const {
    acc.add(Eigen::Matrix<double, 1, 1>(1.0), Eigen::Matrix<double, 1, 1>(x(0) - 10.0),
            Eigen::Matrix<double, 1, 1>::Identity());
    return x(0) > 5 ? 0 : -1;
  }
  double vtpv(const Vector& x) const { return (x(0) - 10) * (x(0) - 10); }
};

// y = (a + b)·t: a and b are not separately determined, N is singular.
struct RankDeficientModel {
  using Scalar = double;
  static constexpr int kNumParams = 2;
  using Vector = Eigen::Vector2d;
  int num_params() const { return 2; }
  template <class Acc>
  Eigen::Index linearize(const Vector& x, Acc& acc) const {
    for (int i = 1; i <= 5; ++i) {
      const Eigen::RowVector2d J(i, i);
      acc.add(J, Eigen::Matrix<double, 1, 1>((x(0) + x(1)) * i - 3.0 * i),
              Eigen::Matrix<double, 1, 1>::Identity());
    }
    return -1;
  }
  double vtpv(const Vector&) const { return 0; }
};

}  // namespace

TEST_CASE("converges on a nonlinear model, fixed and dynamic size", "[gauss_newton]") {
  const Eigen::Vector3d truth(2.0, -0.5, 1.0);
  const Eigen::Vector3d tol = Eigen::Vector3d::Constant(1e-12);
  SECTION("fixed size") {
    const auto m = exp_model<3>();
    const auto s = resection::gauss_newton(m, Eigen::Vector3d(1.5, -0.3, 0.5), tol);
    REQUIRE(s.status == GaussNewtonStatus::converged);
    CHECK_THAT(testdata::dense(s.x), testdata::IsApprox(truth, 1e-10));
    CHECK(s.vtpv < 1e-20);
    CHECK(s.history.size() == std::size_t(s.iterations));
    CHECK(s.inverse.allFinite());
    CHECK((s.inverse * s.normal_matrix - Eigen::Matrix3d::Identity()).norm() < 1e-9);
  }
  SECTION("dynamic size") {
    const auto m = exp_model<Eigen::Dynamic>();
    const Eigen::VectorXd x0 = Eigen::Vector3d(1.5, -0.3, 0.5);
    const Eigen::VectorXd tolx = tol;
    const auto s = resection::gauss_newton(m, x0, tolx);
    REQUIRE(s.status == GaussNewtonStatus::converged);
    CHECK_THAT(testdata::dense(s.x), testdata::IsApprox(truth, 1e-10));
  }
}

TEST_CASE("status max_iterations", "[gauss_newton]") {
  resection::GaussNewtonOptions<double> o;
  o.max_iterations = 2;
  const auto s = resection::gauss_newton(exp_model<3>(), Eigen::Vector3d(1.5, -0.3, 0.5),
                                         Eigen::Vector3d::Constant(1e-12), o);
  CHECK(s.status == GaussNewtonStatus::max_iterations);
  CHECK(s.iterations == 2);
  CHECK(s.inverse.allFinite());  // the covariance of the last linearisation is still given
}

TEST_CASE("status diverged", "[gauss_newton]") {
  const auto s = resection::gauss_newton(CubeRootModel{}, Eigen::Matrix<double, 1, 1>(1.0),
                                         Eigen::Matrix<double, 1, 1>(1e-12));
  CHECK(s.status == GaussNewtonStatus::diverged);
  CHECK(s.iterations == 3);  // divergence_increases = 3 consecutive growths
  CHECK(s.x(0) == Approx(-8.0));
}

TEST_CASE("status non_finite", "[gauss_newton]") {
  const auto s = resection::gauss_newton(FailingModel{}, Eigen::Matrix<double, 1, 1>(0.0),
                                         Eigen::Matrix<double, 1, 1>(1e-12));
  CHECK(s.status == GaussNewtonStatus::non_finite);
  CHECK(s.failed_block == 0);
  const auto nan = resection::gauss_newton(CubeRootModel{}, Eigen::Matrix<double, 1, 1>(0.0),
                                           Eigen::Matrix<double, 1, 1>(1e-12));
  CHECK(nan.status == GaussNewtonStatus::non_finite);  // J = 1/0
}

TEST_CASE("status singular", "[gauss_newton]") {
  const auto s = resection::gauss_newton(RankDeficientModel{}, Eigen::Vector2d(1, 1),
                                         Eigen::Vector2d::Constant(1e-12));
  CHECK(s.status == GaussNewtonStatus::singular);
  CHECK(s.iterations == 0);
  CHECK_FALSE(s.inverse.allFinite());
}
