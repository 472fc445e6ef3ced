#pragma once
/// \file detail/kernels/sincos.hpp
/// Kernel: the sines and cosines of ω, φ, κ at each iterate of an adjustment. After a small
/// change δ of an angle a (a correction of the adjuster, |δ| ≤ 2⁻⁴ rad) they follow from the
/// previous ones by the angle-addition formulas
///   sin(a + δ) = sin a + (sin a·(cos δ − 1) + cos a·sin δ),
///   cos(a + δ) = cos a + (cos a·(cos δ − 1) − sin a·sin δ),
/// with sin δ and cos δ − 1 from their Taylor series to δ⁹ and δ¹⁰ (truncation below
/// 10⁻²⁰·|δ|): a few ulp from std::sin and std::cos at a fraction of their cost. Any other
/// change, and the first call, take std::sin and std::cos (the reference, also with the kernel
/// switched off).

#include <Eigen/Core>
#include <cmath>

#include "switches.hpp"

namespace resection::detail::kernels {

/// sin and cos of ω, φ, κ.
template <typename Scalar>
struct SinCos {
  Scalar s[3] = {Scalar(0), Scalar(0), Scalar(0)};
  Scalar c[3] = {Scalar(1), Scalar(1), Scalar(1)};
};

/// The sines and cosines of the angles of successive parameter vectors (X0 Y0 Z0 ω φ κ); it
/// keeps the last ones, so one object serves one adjustment on one thread.
template <typename Scalar>
class AngleSinCos {
 public:
  /// sin and cos of x(3), x(4), x(5) [rad].
  const SinCos<Scalar>& operator()(const Eigen::Matrix<Scalar, 6, 1>& x) {
    using std::abs;
    using std::cos;
    using std::sin;
    const bool addition = valid_ && (!kSwitchable || switches().angle_addition);
    for (int k = 0; k < 3; ++k) {
      const Scalar a = x(3 + k);
      const Scalar d = a - angle_[k];
      if (addition && abs(d) <= Scalar(0.0625)) {
        if (d == Scalar(0)) continue;
        add(k, d);
      } else {
        v_.s[k] = sin(a);
        v_.c[k] = cos(a);
      }
      angle_[k] = a;
    }
    valid_ = true;
    return v_;
  }

 private:
  /// The angle-addition step of angle k by d (see the file comment).
  void add(int k, const Scalar& d) {
    const Scalar d2 = d * d;
    // 1/k! for the odd and the even terms
    const Scalar s3 = Scalar(1) / 6, s5 = Scalar(1) / 120, s7 = Scalar(1) / 5040,
                 s9 = Scalar(1) / 362880;
    const Scalar c2 = Scalar(0.5), c4 = Scalar(1) / 24, c6 = Scalar(1) / 720,
                 c8 = Scalar(1) / 40320, c10 = Scalar(1) / 3628800;
    const Scalar sd = d * (Scalar(1) - d2 * (s3 - d2 * (s5 - d2 * (s7 - d2 * s9))));
    const Scalar cd_minus_1 = -d2 * (c2 - d2 * (c4 - d2 * (c6 - d2 * (c8 - d2 * c10))));
    const Scalar s0 = v_.s[k], c0 = v_.c[k];
    v_.s[k] = s0 + (s0 * cd_minus_1 + c0 * sd);
    v_.c[k] = c0 + (c0 * cd_minus_1 - s0 * sd);
  }

  SinCos<Scalar> v_;
  Scalar angle_[3] = {Scalar(0), Scalar(0), Scalar(0)};
  bool valid_ = false;
};

}  // namespace resection::detail::kernels
