// Kernel (detail/kernels/avx2.hpp): the adjustment of the plain collinearity model in double
// compiled a second time, for AVX2 and FMA, with the image-frame sums four points at a time —
// in the precompiled library only, and taken at run time where the CPU runs AVX2 and FMA.
// The rest of this file is compiled with the build's own flags: only the functions marked
// target("avx2,fma") hold AVX2 code, and `flatten` inlines into gauss_newton_avx2() everything
// it calls (the model's passes, the factorisation, the solve and the inverse), so that no
// out-of-line function shared with the portable code is compiled for AVX2.

#include <resection/detail/kernels/avx2.hpp>
#include <resection/detail/kernels/image_frame_sums.hpp>
#include <resection/models/plain_model.hpp>

#if RESECTION_AVX2_KERNELS
#include <immintrin.h>

namespace resection::detail::kernels {

namespace {

/// Four doubles (one AVX register).
typedef double Double4 __attribute__((vector_size(32)));

/// Whether this CPU (and its operating system) runs AVX2 and FMA code; asked once.
bool has_avx2_fma() {
  static const bool yes = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return yes;
}

/// The lane sums (x0 + x1) + (x2 + x3) of S into R, four sums at a time: hadd gives
/// (a0 + a1, b0 + b1, a2 + a3, b2 + b3), and the two halves of two of them are added.
__attribute__((target("avx2,fma"))) void lane_sums(const ImageFrameSums<Double4>& S,
                                                   const Double4& zero, ImageFrameSums<double>& R) {
  double* const dst[28] = {&R.n00,   &R.n11,   &R.n22,   &R.n23,   &R.n0[0], &R.n0[1], &R.n0[2],
                           &R.n0[3], &R.n1[0], &R.n1[1], &R.n1[2], &R.n1[3], &R.n24,   &R.n25,
                           &R.n33,   &R.n34,   &R.n35,   &R.n44,   &R.n45,   &R.n55,   &R.g[0],
                           &R.g[1],  &R.g[2],  &R.g[3],  &R.g[4],  &R.g[5],  &R.e,     nullptr};
  const Double4* const src[28] = {&S.n00,   &S.n11,   &S.n22,   &S.n23,   &S.n0[0], &S.n0[1],
                                  &S.n0[2], &S.n0[3], &S.n1[0], &S.n1[1], &S.n1[2], &S.n1[3],
                                  &S.n24,   &S.n25,   &S.n33,   &S.n34,   &S.n35,   &S.n44,
                                  &S.n45,   &S.n55,   &S.g[0],  &S.g[1],  &S.g[2],  &S.g[3],
                                  &S.g[4],  &S.g[5],  &S.e,     &zero};
  for (int q = 0; q < 28; q += 4) {
    const __m256d t0 = _mm256_hadd_pd(__m256d(*src[q]), __m256d(*src[q + 1]));
    const __m256d t1 = _mm256_hadd_pd(__m256d(*src[q + 2]), __m256d(*src[q + 3]));
    alignas(32) double sums[4];
    _mm256_store_pd(sums, _mm256_add_pd(_mm256_permute2f128_pd(t0, t1, 0x20),
                                        _mm256_permute2f128_pd(t0, t1, 0x31)));
    for (int j = 0; j < 4; ++j)
      if (dst[q + j] != nullptr) *dst[q + j] = sums[j];
  }
}

}  // namespace

bool avx2_usable() {
  return switches().avx2 && has_avx2_fma();
}

// image_frame_sums() four points at a time, the last 1–3 with as many copies of the last point
// at weight 0 (every term of a point has a factor wx or wy, so the copies add exact zeros).
// Every Double4 value is built in this function (one returned or passed by value by code
// compiled without AVX would change the ABI).
__attribute__((target("avx2,fma"))) void image_frame_sums_avx2(const PointPass<double>& pass,
                                                               PointSums<double>& out) {
  using V = Double4;
  using Point = PassPoint<double>;
  const V zero = {0.0, 0.0, 0.0, 0.0};
  ImageFrameSums<V> S(zero);
  const std::size_t n = pass.n, step = pass.step;
  FrameConstants<V> k;
  for (int j = 0; j < 9; ++j) {
    const double m = pass.M(j / 3, j % 3);
    k.m[j] = V{m, m, m, m};
  }
  const double mf = -pass.f;
  k.minus_f = V{mf, mf, mf, mf};
  k.x0 = V{pass.x0, pass.x0, pass.x0, pass.x0};
  k.y0 = V{pass.y0, pass.y0, pass.y0, pass.y0};
  k.one = V{1.0, 1.0, 1.0, 1.0};
  const V gX = V{pass.g0(0), pass.g0(0), pass.g0(0), pass.g0(0)};
  const V gY = V{pass.g0(1), pass.g0(1), pass.g0(1), pass.g0(1)};
  const V gZ = V{pass.g0(2), pass.g0(2), pass.g0(2), pass.g0(2)};
  const V cX = V{pass.c(0), pass.c(0), pass.c(0), pass.c(0)};
  const V cY = V{pass.c(1), pass.c(1), pass.c(1), pass.c(1)};
  const V cZ = V{pass.c(2), pass.c(2), pass.c(2), pass.c(2)};
  const V w0 = V{pass.wx, pass.wx, pass.wx, pass.wx};
  const V w1 = V{pass.wy, pass.wy, pass.wy, pass.wy};
  auto add = [&](const Point& p0, const Point& p1, const Point& p2, const Point& p3,
                 const V& weight) __attribute__((always_inline)) {
    const V dX = (V{p0.ground(0), p1.ground(0), p2.ground(0), p3.ground(0)} - gX) - cX;
    const V dY = (V{p0.ground(1), p1.ground(1), p2.ground(1), p3.ground(1)} - gY) - cY;
    const V dZ = (V{p0.ground(2), p1.ground(2), p2.ground(2), p3.ground(2)} - gZ) - cZ;
    accumulate(k, dX, dY, dZ, V{p0.image(0), p1.image(0), p2.image(0), p3.image(0)},
               V{p0.image(1), p1.image(1), p2.image(1), p3.image(1)}, w0 * weight, w1 * weight, S);
  };
  std::size_t i = 0;
  for (; i + 3 * step < n; i += 4 * step) {
    const Point p0 = pass.point(i), p1 = pass.point(i + step), p2 = pass.point(i + 2 * step),
                p3 = pass.point(i + 3 * step);
    add(p0, p1, p2, p3, V{p0.weight, p1.weight, p2.weight, p3.weight});
  }
  if (i < n) {  // 1–3 points left: j1, j2 = the next ones, or copies of the last at weight 0
    const std::size_t j1 = i + step < n ? i + step : i;
    const std::size_t j2 = i + 2 * step < n ? i + 2 * step : j1;
    const Point p0 = pass.point(i), p1 = pass.point(j1), p2 = pass.point(j2);
    add(p0, p1, p2, p2, V{p0.weight, j1 != i ? p1.weight : 0.0, j2 != j1 ? p2.weight : 0.0, 0.0});
  }
  ImageFrameSums<double> R(0.0);
  lane_sums(S, zero, R);
  const ImageFrameSums<double> none(0.0);
  finish_sums(
      R, none, [](const double& x) { return x; }, out);
}

__attribute__((target("avx2,fma"), flatten)) GaussNewtonSummary<double, 6> gauss_newton_avx2(
    const PlainModel<double>& model, const Eigen::Matrix<double, 6, 1>& x0,
    const Eigen::Matrix<double, 6, 1>& tolerance, const GaussNewtonOptions<double>& options) {
  return gauss_newton(model, x0, tolerance, options);
}

}  // namespace resection::detail::kernels

#endif
