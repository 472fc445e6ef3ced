#pragma once
/// \file detail/not_computed.hpp
/// The "not computed" value of report fields: quiet NaN, for scalars and fixed-size Eigen types
/// (a dynamic-size matrix stays empty until it is computed).

#include <Eigen/Core>
#include <limits>

namespace resection::detail {

/// Quiet NaN of a scalar, or a fixed-size matrix filled with it (dynamic size: empty).
template <typename T>
T not_computed() {
  if constexpr (std::numeric_limits<T>::is_specialized) {
    return std::numeric_limits<T>::quiet_NaN();
  } else if constexpr (T::SizeAtCompileTime != Eigen::Dynamic) {
    return T::Constant(std::numeric_limits<typename T::Scalar>::quiet_NaN());
  } else {
    return T();
  }
}

}  // namespace resection::detail
