#pragma once
/// \file detail/not_computed.hpp
/// The "not computed" value of report fields: quiet NaN, for scalars and fixed-size Eigen types
/// (a dynamic-size matrix stays empty until it is computed).

#include <Eigen/Core>
#include <limits>

namespace resection::detail {

/// m.setConstant(v), column by column: for the small fixed-size matrices of the solver GCC then
/// writes them with vector stores; Eigen's setConstant() of a whole matrix calls std::fill_n,
/// which GCC turns into `rep stos`, whose start-up costs more than the stores at this size.
template <class Derived>
void fill(Eigen::DenseBase<Derived>& m, const typename Derived::Scalar& v) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) m.col(j).setConstant(v);
}

/// Quiet NaN of a scalar, or a fixed-size matrix filled with it (dynamic size: empty).
template <typename T>
T not_computed() {
  if constexpr (std::numeric_limits<T>::is_specialized) {
    return std::numeric_limits<T>::quiet_NaN();
  } else if constexpr (T::SizeAtCompileTime != Eigen::Dynamic) {
    T m;
    fill(m, std::numeric_limits<typename T::Scalar>::quiet_NaN());
    return m;
  } else {
    return T();
  }
}

}  // namespace resection::detail
