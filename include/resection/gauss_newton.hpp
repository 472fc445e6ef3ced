#pragma once
/// \file gauss_newton.hpp
/// A generic dense normal-equation Gauss–Newton adjuster: the parametric method (Gauss–Markov
/// model La = F(Xa)). No photogrammetry inside; resection's models live in models/.
///
/// At each iteration, with r = F(x) − Lb the residual of the current estimate, A = ∂F/∂x and P the
/// weight matrix, the model adds its observation blocks one by one to
///
///   N = AᵀPA (u×u),   g = AᵀPr (u),   vᵀPv = rᵀPr,
///
/// so neither the 2n×2n weight matrix nor the 2n×u design matrix is ever formed: the cost of an
/// iteration grows linearly with the number of blocks and the memory not at all. The correction
/// is dx = −N⁻¹g (square-root-free Cholesky factorisation of N, whose conditioning is checked
/// on the Jacobi-scaled matrix),
/// and x ← x + dx. Parameter count: the compile-time `Model::kNumParams`, or Eigen::Dynamic with
/// `model.num_params()`; a fixed count keeps every matrix on the stack (no heap allocation in the
/// loop).
///
/// Model requirements:
///   using Scalar = ...;
///   static constexpr int kNumParams = ...;                      // or Eigen::Dynamic
///   int num_params() const;
///   template <class Acc> Eigen::Index linearize(const Vector& x, Acc& acc) const;
///     // calls acc.add(J, r, P) or acc.add_diagonal(J, r, w) for every observation block;
///     // returns −1, or the index of a block it knows to be unusable at x (the adjuster also
///     // checks that N, g and vᵀPv are finite)
///   Scalar vtpv(const Vector& x) const;  // rᵀPr at x (no Jacobian)
/// Optionally, for models with local parameters eliminated block by block (Schur complement,
/// added with acc.add_normal()):
///   bool step_local(const Vector& dx) const;
///     // called after x ← x + dx: applies the back-substituted local corrections (mutable
///     // state of the model) and returns true when they are all within the model's tolerance

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include "detail/not_computed.hpp"

namespace resection {

/// Accumulates the normal equations N = AᵀPA, g = AᵀPr and vᵀPv = rᵀPr block by block.
template <typename Scalar, int NumParams>
class NormalEquations {
 public:
  using Matrix = Eigen::Matrix<Scalar, NumParams, NumParams>;
  using Vector = Eigen::Matrix<Scalar, NumParams, 1>;

  /// num_params: the parameter count u (must equal NumParams when that is fixed).
  explicit NormalEquations(int num_params) : N_(num_params, num_params), g_(num_params) { reset(); }

  /// Sets N, g and vᵀPv to zero.
  void reset() {
    detail::fill(N_, Scalar(0));
    g_.setZero();
    vtpv_ = Scalar(0);
    lower_pending_ = false;
  }

  /// Adds one observation block: J = ∂F/∂x (k×u), r = F(x) − Lb (k), P its weight (k×k, SPD):
  /// N += Jᵀ·(P·J), g += Jᵀ·(P·r), vᵀPv += rᵀ·(P·r), each product summed in the order of its
  /// inner index.
  template <typename DerivedJ, typename DerivedR, typename DerivedP>
  void add(const Eigen::MatrixBase<DerivedJ>& J, const Eigen::MatrixBase<DerivedR>& r,
           const Eigen::MatrixBase<DerivedP>& P) {
    if (lower_pending_) normal_matrix();
    const Eigen::Index k = J.rows(), u = J.cols();
    // P·x for a column x of k entries
    auto times_P = [&](auto&& x, Eigen::Index row) {
      Scalar s = P(row, 0) * x(0);
      for (Eigen::Index m = 1; m < k; ++m) s += P(row, m) * x(m);
      return s;
    };
    Eigen::Matrix<Scalar, DerivedJ::RowsAtCompileTime, 1, 0, DerivedJ::MaxRowsAtCompileTime, 1> PJ(
        k),
        Pr(k);
    for (Eigen::Index b = 0; b < u; ++b) {
      for (Eigen::Index row = 0; row < k; ++row) PJ(row) = times_P(J.col(b), row);
      for (Eigen::Index a = 0; a < u; ++a) {
        Scalar s = J(0, a) * PJ(0);
        for (Eigen::Index row = 1; row < k; ++row) s += J(row, a) * PJ(row);
        N_(a, b) += s;
      }
    }
    for (Eigen::Index row = 0; row < k; ++row) Pr(row) = times_P(r, row);
    Scalar e = r(0) * Pr(0);
    for (Eigen::Index row = 1; row < k; ++row) e += r(row) * Pr(row);
    for (Eigen::Index b = 0; b < u; ++b) {
      Scalar s = J(0, b) * Pr(0);
      for (Eigen::Index row = 1; row < k; ++row) s += J(row, b) * Pr(row);
      g_(b) += s;
    }
    vtpv_ += e;
  }

  /// Adds one block with a diagonal weight matrix P = diag(w): the common case, summed over the
  /// upper triangle of N only (N is symmetric) to halve the work.
  template <typename DerivedJ, typename DerivedR, typename DerivedW>
  void add_diagonal(const Eigen::MatrixBase<DerivedJ>& J, const Eigen::MatrixBase<DerivedR>& r,
                    const Eigen::MatrixBase<DerivedW>& w) {
    const auto WJ = (w.asDiagonal() * J).eval();
    const Eigen::Index k = J.rows();
    for (Eigen::Index j = 0; j < J.cols(); ++j) {
      for (Eigen::Index i = 0; i <= j; ++i) {
        Scalar sum = N_(i, j);
        for (Eigen::Index row = 0; row < k; ++row) sum += J(row, i) * WJ(row, j);
        N_(i, j) = sum;
      }
      Scalar gj = g_(j);
      for (Eigen::Index row = 0; row < k; ++row) gj += WJ(row, j) * r(row);
      g_(j) = gj;
    }
    for (Eigen::Index row = 0; row < k; ++row) vtpv_ += w(row) * r(row) * r(row);
    lower_pending_ = true;
  }

  /// Adds a contribution already in normal form: N += Nb (u×u, symmetric), g += gb, vᵀPv += e
  /// (the reduced normal equations of a block whose local parameters were eliminated).
  template <typename DerivedN, typename DerivedG>
  void add_normal(const Eigen::MatrixBase<DerivedN>& Nb, const Eigen::MatrixBase<DerivedG>& gb,
                  const Scalar& e) {
    if (lower_pending_) normal_matrix();
    N_ += Nb;
    g_ += gb;
    vtpv_ += e;
  }

  /// N = AᵀPA.
  const Matrix& normal_matrix() const {
    if (lower_pending_) {  // mirror what add_diagonal summed into the upper triangle
      N_.template triangularView<Eigen::StrictlyLower>() = N_.transpose();
      lower_pending_ = false;
    }
    return N_;
  }
  const Vector& gradient() const { return g_; }  ///< g = AᵀPr (half the gradient of vᵀPv)
  Scalar vtpv() const { return vtpv_; }          ///< vᵀPv = rᵀPr
  /// True when N, g and vᵀPv are all finite: x·0 is 0 for a finite x and NaN otherwise, so the
  /// sum of those products is 0 exactly when all are (it cannot overflow), without a branch per
  /// entry.
  bool all_finite() const {
    Scalar zero = vtpv_ * Scalar(0);
    for (Eigen::Index i = 0; i < N_.size(); ++i) zero += N_.data()[i] * Scalar(0);
    for (Eigen::Index i = 0; i < g_.size(); ++i) zero += g_(i) * Scalar(0);
    return zero == Scalar(0);
  }

 private:
  mutable Matrix N_;                    // mutable: the lower triangle is filled on demand
  mutable bool lower_pending_ = false;  // add_diagonal summed the upper triangle only
  Vector g_;
  Scalar vtpv_ = Scalar(0);
};

/// A Cholesky factorisation of the normal matrix in its square-root-free form N = L·diag(p)·Lᵀ
/// (L unit lower triangular), with the conditioning tests made on the Jacobi-scaled matrix
/// Ns = D·N·D, D = diag(1/√N_ii), which makes them independent of the parameters' units (metres
/// against radians). Ns has the same L up to the scaling (L_s = D·L·D⁻¹) and the pivots
/// p_s,j = p_j/N_jj, the squared diagonal of its Cholesky factor: so neither the scaling nor a
/// square root is needed while iterating (the square roots of D are taken once, for the
/// condition number). Written out (not Eigen::LDLT, which pivots) so that the fixed-size path
/// is unrolled and its inverse needs no blocked triangular solve.
template <typename Scalar, int NumParams>
class ScaledCholesky {
 public:
  using Matrix = Eigen::Matrix<Scalar, NumParams, NumParams>;
  using Vector = Eigen::Matrix<Scalar, NumParams, 1>;

  explicit ScaledCholesky(int num_params)
      : diag_(num_params), inv_pivot_(num_params), L_(num_params, num_params) {}

  /// Factorises N. False when a diagonal entry is not finite and > 0, or a scaled pivot is not
  /// > 0. min_pivot() is then min_j p_j/N_jj ∈ [λmin(Ns), 1] (0 on failure).
  bool compute(const Matrix& N) {
    const Eigen::Index u = N.rows();
    min_pivot_ = Scalar(0);
    const Scalar max = std::numeric_limits<Scalar>::max();
    Vector inv_diag(u);  // 1/N_jj, off the factorisation's chain of divisions
    for (Eigen::Index i = 0; i < u; ++i) {
      const Scalar n = N(i, i);
      if (!(n > Scalar(0) && n <= max)) {  // not finite and > 0 (NaN fails both tests)
        failed_pivot_ = i;
        return false;
      }
      diag_(i) = n;
      inv_diag(i) = Scalar(1) / n;
    }
    // Strict lower triangle of L_: L; its strict upper triangle holds L_jk·p_k (row k, column
    // j) for the updates.
    Scalar min_pivot = Scalar(1);
    Eigen::Index smallest = 0;
    for (Eigen::Index j = 0; j < u; ++j) {
      Scalar pivot = diag_(j);
      for (Eigen::Index k = 0; k < j; ++k) pivot -= L_(j, k) * L_(k, j);
      const Scalar scaled = pivot * inv_diag(j);  // the pivot of D·N·D
      if (!(scaled > Scalar(0) && scaled <= max)) {
        failed_pivot_ = j;
        return false;
      }
      // the smallest so far, selected without a branch (which one it is follows the data)
      const bool smaller = scaled < min_pivot;
      min_pivot = smaller ? scaled : min_pivot;
      smallest = smaller ? j : smallest;
      const Scalar inv = Scalar(1) / pivot;
      inv_pivot_(j) = inv;
      for (Eigen::Index i = j + 1; i < u; ++i) {
        Scalar a = N(i, j);
        for (Eigen::Index k = 0; k < j; ++k) a -= L_(i, k) * L_(k, j);
        L_(j, i) = a;  // L_ij·p_j
        L_(i, j) = a * inv;
      }
    }
    min_pivot_ = min_pivot;
    smallest_pivot_ = smallest;
    failed_pivot_ = -1;
    return true;
  }

  /// N⁻¹·b.
  Vector solve(const Vector& b) const {
    const Eigen::Index u = b.size();
    Vector z = b;
    for (Eigen::Index i = 0; i < u; ++i) {  // L·y = b
      for (Eigen::Index k = 0; k < i; ++k) z(i) -= L_(i, k) * z(k);
    }
    z.array() *= inv_pivot_.array();
    // Lᵀ·w = diag(p)⁻¹·y; z(i + 1), the last one found, subtracted last, so that the chain
    // of dependent operations is one multiply-subtract per row (as in L·y = b above).
    for (Eigen::Index i = u - 1; i >= 0; --i) {
      for (Eigen::Index k = u - 1; k > i; --k) z(i) -= L_(k, i) * z(k);
    }
    return z;
  }

  /// N⁻¹ = L⁻ᵀ·diag(p)⁻¹·L⁻¹, the cofactor matrix of the parameters; *rcond (when not null)
  /// receives the reciprocal 1-norm condition number 1/(‖Ns‖₁·‖Ns⁻¹‖₁) of the scaled matrix
  /// Ns = D·N·D (Ns⁻¹ = D⁻¹·N⁻¹·D⁻¹).
  Matrix inverse(Scalar* rcond = nullptr) const {
    Matrix N_inv = inverse_only();  // not const: returned by move
    if (rcond != nullptr) {
      Matrix Lunit = L_.template triangularView<Eigen::StrictlyLower>();
      Lunit.diagonal().setOnes();
      const Matrix N =
          Lunit.lazyProduct(inv_pivot_.cwiseInverse().asDiagonal() * Lunit.transpose());
      *rcond = scaled_rcond(N, N_inv);
    }
    return N_inv;
  }

  /// The reciprocal 1-norm condition number 1/(‖Ns‖₁·‖Ns⁻¹‖₁) of Ns = D·N·D, D = diag(1/√N_ii),
  /// from N and N⁻¹ (Ns⁻¹ = D⁻¹·N⁻¹·D⁻¹); NaN when either holds a NaN.
  static Scalar scaled_rcond(const Matrix& N, const Matrix& N_inv) {
    using std::abs;
    const Vector d = N.diagonal().cwiseSqrt();  // D⁻¹
    const Vector d_inv = d.cwiseInverse();      // D
    const Eigen::Index u = N.rows();
    Scalar norm(0), norm_inv(0);
    for (Eigen::Index j = 0; j < u; ++j) {
      Scalar c(0), c_inv(0);
      for (Eigen::Index i = 0; i < u; ++i) {
        c += abs(N(i, j)) * d_inv(i);
        c_inv += abs(N_inv(i, j)) * d(i);
      }
      c *= d_inv(j);
      c_inv *= d(j);
      if (!(c >= Scalar(0) && c_inv >= Scalar(0)))  // NaN
        return std::numeric_limits<Scalar>::quiet_NaN();
      norm = c > norm ? c : norm;
      norm_inv = c_inv > norm_inv ? c_inv : norm_inv;
    }
    return Scalar(1) / (norm * norm_inv);
  }

  /// N⁻¹ alone (see inverse()).
  Matrix inverse_only() const {
    const Eigen::Index u = diag_.size();
    Matrix Linv(u, u);  // L⁻¹, unit lower triangular
    detail::fill(Linv, Scalar(0));
    for (Eigen::Index j = 0; j < u; ++j) {
      Linv(j, j) = Scalar(1);
      for (Eigen::Index i = j + 1; i < u; ++i) {
        Scalar a = -L_(i, j);
        for (Eigen::Index k = j + 1; k < i; ++k) a -= L_(i, k) * Linv(k, j);
        Linv(i, j) = a;
      }
    }
    return Linv.transpose().lazyProduct(inv_pivot_.asDiagonal() * Linv);  // (lazy: no GEMM)
  }

  /// min_j p_j/N_jj of the last successful compute(): a cheap bound, λmin(Ns) ≤ min_pivot ≤ 1.
  Scalar min_pivot() const { return min_pivot_; }
  /// The parameter whose pivot failed in the last compute() (−1 when it succeeded): it depends
  /// linearly on the parameters before it.
  Eigen::Index failed_pivot() const { return failed_pivot_; }
  /// The parameter of the smallest pivot of the last successful compute().
  Eigen::Index smallest_pivot() const { return smallest_pivot_; }

 private:
  Vector diag_;       // N_ii
  Vector inv_pivot_;  // 1/p
  Matrix L_;          // strict lower triangle: L; strict upper: L·diag(p) transposed
  Scalar min_pivot_ = Scalar(0);
  Eigen::Index failed_pivot_ = -1;
  Eigen::Index smallest_pivot_ = 0;
};

namespace detail {
/// Whether Model has step_local(dx) (local parameters eliminated by the Schur complement).
template <class Model, class Vector, class = void>
struct has_step_local : std::false_type {};
template <class Model, class Vector>
struct has_step_local<
    Model, Vector,
    std::void_t<decltype(std::declval<const Model&>().step_local(std::declval<const Vector&>()))>>
    : std::true_type {};
}  // namespace detail

/// Why the adjuster stopped.
enum class GaussNewtonStatus {
  converged,       ///< every |dx_i| ≤ tolerance_i
  max_iterations,  ///< max_iterations corrections applied without converging
  diverged,        ///< vᵀPv grew in divergence_increases consecutive iterations
  singular,        ///< N not positive definite, or rcond(D·N·D) < min_rcond
  non_finite,      ///< F, its Jacobian, N or the correction not finite
};

/// Stopping rules of the adjuster; every field has a default.
template <typename Scalar>
struct GaussNewtonOptions {
  /// Stop (max_iterations) after this many corrections.
  int max_iterations = 50;
  /// Stop (diverged) when vᵀPv_k > vᵀPv_{k−1}·(1 + divergence_margin) in this many consecutive
  /// iterations.
  int divergence_increases = 3;
  /// Relative growth of vᵀPv that counts as an increase (absorbs rounding near the minimum).
  Scalar divergence_margin = Scalar(1e-9);
  /// Stop (singular) when the reciprocal 1-norm condition number of the Jacobi-scaled normal
  /// matrix D·N·D at the final estimate, or the smallest Cholesky pivot of D·N·D during the
  /// iterations, is below this.
  Scalar min_rcond = Scalar(1e-12);
  /// Keep the history of the corrections (one heap allocation per adjustment); false: none.
  bool record_history = true;
};

/// One iteration: the correction applied and vᵀPv before and after it.
template <typename Scalar, int NumParams>
struct GaussNewtonIteration {
  int number = 0;  ///< 1-based
  /// dx = −N⁻¹g
  Eigen::Matrix<Scalar, NumParams, 1> correction =
      detail::not_computed<Eigen::Matrix<Scalar, NumParams, 1>>();
  Scalar vtpv_before = std::numeric_limits<Scalar>::quiet_NaN();  ///< rᵀPr at x_{k−1}
  Scalar vtpv_after = std::numeric_limits<Scalar>::quiet_NaN();  ///< rᵀPr at x_k = x_{k−1} + dx
};

/// What the adjuster returns. `x` is the final estimate and `vtpv` its rᵀPr. `normal_matrix`,
/// `inverse` and `rcond` come from the last linearisation: on `converged` that is at x_{k−1},
/// the point from which the last correction (below the tolerances) was computed, as in the
/// usual practice of the parametric method; its difference from N(x_k) is of the order of that
/// correction.
template <typename Scalar, int NumParams>
struct GaussNewtonSummary {
  using Matrix = Eigen::Matrix<Scalar, NumParams, NumParams>;
  using Vector = Eigen::Matrix<Scalar, NumParams, 1>;

  /// Every matrix NaN (not computed; a dynamic-size one empty), filled in place (not from a
  /// temporary: a fixed-size Eigen matrix is moved by copying).
  GaussNewtonSummary() {
    detail::fill(x, std::numeric_limits<Scalar>::quiet_NaN());
    detail::fill(normal_matrix, std::numeric_limits<Scalar>::quiet_NaN());
    detail::fill(inverse, std::numeric_limits<Scalar>::quiet_NaN());
  }

  GaussNewtonStatus status = GaussNewtonStatus::non_finite;
  int iterations = 0;  ///< corrections applied
  Vector x;            ///< final estimate
  /// N = AᵀPA of the last linearisation
  Matrix normal_matrix;
  /// N⁻¹ of the last linearisation (NaN unless converged or max_iterations)
  Matrix inverse;
  Scalar vtpv = std::numeric_limits<Scalar>::quiet_NaN();  ///< vᵀPv at x
  /// Reciprocal 1-norm condition number of D·N·D (on singular: the smallest pivot, or 0).
  Scalar rcond = std::numeric_limits<Scalar>::quiet_NaN();
  Eigen::Index failed_block = -1;  ///< block that was not finite (non_finite), else −1
  /// On singular: the parameter whose Cholesky pivot failed (or was the smallest), else −1.
  Eigen::Index failed_parameter = -1;
  std::vector<GaussNewtonIteration<Scalar, NumParams>> history;
};

/// Runs Gauss–Newton from x0 until every |dx_i| ≤ tolerance(i) (absolute, in the parameters'
/// units), or another stopping rule of `options` fires: max_iterations corrections, vᵀPv
/// growing in divergence_increases consecutive iterations, N singular, or a non-finite value.
/// Never throws on bad data.
///
/// Longer than our ~80 lines on purpose: the loop reads as the textbook iteration (linearise,
/// factorise, correct, test, relinearise) in one place. Splitting it into a class of steps
/// moved the results by rounding (the compiler inlines and contracts the steps differently)
/// and cost about 4 % on the exercise, for no gain in clarity.
template <typename Model>
GaussNewtonSummary<typename Model::Scalar, Model::kNumParams> gauss_newton(
    const Model& model, const Eigen::Matrix<typename Model::Scalar, Model::kNumParams, 1>& x0,
    const Eigen::Matrix<typename Model::Scalar, Model::kNumParams, 1>& tolerance,
    const GaussNewtonOptions<typename Model::Scalar>& options = {}) {
  using Scalar = typename Model::Scalar;
  constexpr int U = Model::kNumParams;
  using Summary = GaussNewtonSummary<Scalar, U>;
  using Vector = typename Summary::Vector;
  using Matrix = typename Summary::Matrix;
  using std::isfinite;
  const int u = model.num_params();
  const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();

  Summary out;  // fixed-size matrices: NaN already (not_computed)
  out.x = x0;
  if constexpr (U == Eigen::Dynamic) {
    out.normal_matrix.setConstant(u, u, nan);
    out.inverse.setConstant(u, u, nan);
  }
  if (options.record_history)
    out.history.reserve(
        static_cast<std::size_t>(std::min(std::max(options.max_iterations, 0), 16)));

  NormalEquations<Scalar, U> ne(u);
  ScaledCholesky<Scalar, U> chol(u);

  // Linearises at out.x; false (status non_finite) when anything is not finite.
  auto linearize = [&]() {
    ne.reset();
    out.failed_block = model.linearize(out.x, ne);
    out.vtpv = ne.vtpv();
    if (out.failed_block >= 0 || !ne.all_finite()) {
      out.normal_matrix = ne.normal_matrix();
      out.status = GaussNewtonStatus::non_finite;
      return false;
    }
    return true;
  };

  if (!linearize()) return out;
  int increases = 0;
  for (int k = 1;; ++k) {
    const bool factored = chol.compute(ne.normal_matrix());
    out.rcond = factored ? chol.min_pivot() : Scalar(0);
    if (!factored || !(out.rcond >= options.min_rcond)) {
      out.normal_matrix = ne.normal_matrix();
      out.status = GaussNewtonStatus::singular;
      out.failed_parameter = factored ? chol.smallest_pivot() : chol.failed_pivot();
      return out;
    }
    if (k > options.max_iterations) {
      out.status = GaussNewtonStatus::max_iterations;
      break;
    }
    const Vector dx = -chol.solve(ne.gradient());
    if (!dx.allFinite()) {
      out.status = GaussNewtonStatus::non_finite;
      return out;
    }
    GaussNewtonIteration<Scalar, U> it;
    it.number = k;
    it.correction = dx;
    it.vtpv_before = out.vtpv;
    out.x += dx;
    ++out.iterations;
    bool local_converged = true;
    if constexpr (detail::has_step_local<Model, Vector>::value)
      local_converged = model.step_local(dx);
    if (local_converged && (dx.cwiseAbs().array() <= tolerance.array()).all()) {
      // Converged: keep N of x_{k−1} (see GaussNewtonSummary), take vᵀPv at x_k.
      out.vtpv = model.vtpv(out.x);
      it.vtpv_after = out.vtpv;
      if (options.record_history) out.history.push_back(it);
      if (!isfinite(out.vtpv)) {
        out.status = GaussNewtonStatus::non_finite;
        return out;
      }
      out.status = GaussNewtonStatus::converged;
      break;
    }
    const bool finite = linearize();
    it.vtpv_after = out.vtpv;
    if (options.record_history) out.history.push_back(it);
    if (!finite) return out;
    increases =
        out.vtpv > it.vtpv_before * (Scalar(1) + options.divergence_margin) ? increases + 1 : 0;
    if (increases >= options.divergence_increases) {
      out.status = GaussNewtonStatus::diverged;
      return out;
    }
  }
  out.normal_matrix = ne.normal_matrix();
  const Matrix inverse = chol.inverse_only();
  const Scalar rcond = chol.scaled_rcond(out.normal_matrix, inverse);
  out.rcond = rcond;
  if (!(rcond >= options.min_rcond) || !inverse.allFinite()) {
    out.status = GaussNewtonStatus::singular;
    out.failed_parameter = chol.smallest_pivot();
    return out;
  }
  out.inverse = inverse;
  return out;
}

}  // namespace resection
