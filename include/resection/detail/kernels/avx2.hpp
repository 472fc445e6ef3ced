#pragma once
/// \file detail/kernels/avx2.hpp
/// Kernel: the adjustment of the plain collinearity model in double compiled a second time, for
/// AVX2 and FMA, with the image-frame sums four points at a time (src/resection/kernels_avx2.cpp).
/// Only the precompiled library has it (kAvx2: RESECTION_PRECOMPILED on x86-64 with GCC or
/// Clang); it is taken at run time where the CPU and the operating system run AVX2 and FMA
/// (avx2_usable()), so the build's flags stay the user's (no -march), and headers a user
/// includes hold no code compiled for other instructions. Its results agree with the portable
/// code's to rounding (another order of the additions, a·b + c rounded once), not bit for bit;
/// every solver of one process takes the same copy. RESECTION_NO_RUNTIME_DISPATCH builds the
/// library without it.

#include <Eigen/Core>

#include "../../gauss_newton.hpp"
#include "../../observations.hpp"
#include "point_pass.hpp"
#include "switches.hpp"

#if defined(RESECTION_PRECOMPILED) && !defined(RESECTION_NO_RUNTIME_DISPATCH) && \
    (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#define RESECTION_AVX2_KERNELS 1
#else
#define RESECTION_AVX2_KERNELS 0
#endif

namespace resection::detail {

template <typename Scalar>
class PlainModel;

namespace kernels {

template <typename Scalar>
struct PointSums;

/// Whether this build has the AVX2 copy.
inline constexpr bool kAvx2 = RESECTION_AVX2_KERNELS != 0;

#if RESECTION_AVX2_KERNELS
/// True where this CPU runs AVX2 and FMA (asked once) and switches().avx2 is on.
bool avx2_usable();
#else
constexpr bool avx2_usable() {
  return false;
}
#endif

/// image_frame_sums() four points at a time, compiled for AVX2 and FMA: call only where
/// kAvx2 and avx2_usable().
void image_frame_sums_avx2(const PointPass<double>& pass, PointSums<double>& out);

/// gauss_newton() of the plain model compiled for AVX2 and FMA, everything it calls inlined:
/// call only where kAvx2 and avx2_usable().
GaussNewtonSummary<double, 6> gauss_newton_avx2(const PlainModel<double>& model,
                                                const Eigen::Matrix<double, 6, 1>& x0,
                                                const Eigen::Matrix<double, 6, 1>& tolerance,
                                                const GaussNewtonOptions<double>& options);

/// gauss_newton() of the plain model: the AVX2 copy where there is one and the CPU runs it.
template <typename Scalar>
GaussNewtonSummary<Scalar, 6> gauss_newton_plain(const PlainModel<Scalar>& model,
                                                 const Eigen::Matrix<Scalar, 6, 1>& x0,
                                                 const Eigen::Matrix<Scalar, 6, 1>& tolerance,
                                                 const GaussNewtonOptions<Scalar>& options) {
  if constexpr (std::is_same<Scalar, double>::value && kAvx2) {
    if (avx2_usable()) return gauss_newton_avx2(model, x0, tolerance, options);
  }
  return gauss_newton(model, x0, tolerance, options);
}

}  // namespace kernels
}  // namespace resection::detail
