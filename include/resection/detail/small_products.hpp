#pragma once
/// \file detail/small_products.hpp
/// Products of the small matrices of the general model and of the quality control (2×u, 3×u,
/// u×u with u ≤ 16), each entry summed in the order of the inner index. Written as loops over
/// the entries rather than Eigen product expressions: the same numbers, a fraction of the
/// templates to instantiate in every file that compiles the library.

#include <Eigen/Core>

namespace resection::detail {

/// c = a·b (a or b may be a .transpose() view).
template <class A, class B, class C>
void multiply(const A& a, const B& b, C& c) {
  c.resize(a.rows(), b.cols());
  for (Eigen::Index j = 0; j < b.cols(); ++j)
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      typename C::Scalar s = a(i, 0) * b(0, j);
      for (Eigen::Index k = 1; k < a.cols(); ++k) s += a(i, k) * b(k, j);
      c(i, j) = s;
    }
}

/// The inverse of a 3×3 matrix by its cofactors, m⁻¹(i, j) = cof(j, i)/det with
/// det = Σ_k cof(k, 0)·m(k, 0), as Eigen's inverse() computes it (the same numbers).
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> inverse3(const Eigen::Matrix<Scalar, 3, 3>& m) {
  auto cof = [&](int i, int j) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
    return m(i1, j1) * m(i2, j2) - m(i1, j2) * m(i2, j1);
  };
  const Scalar c0 = cof(0, 0), c1 = cof(1, 0), c2 = cof(2, 0);
  const Scalar invdet = Scalar(1) / ((c0 * m(0, 0) + c1 * m(1, 0)) + c2 * m(2, 0));
  Eigen::Matrix<Scalar, 3, 3> r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = cof(j, i) * invdet;
  return r;
}

}  // namespace resection::detail
