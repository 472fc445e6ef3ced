#pragma once
/// \file image_frame_sums.hpp
/// The per-point work of ResectionModel::linearize() (solve.hpp): the sums Σ HᵀPH, Σ HᵀPr and
/// vᵀPv in the image frame, two points at a time.
///
/// For one point with Q = M·d (image frame [m], d = X − X0), s = −f/Qz, u = Qx/Qz, w = Qy/Qz,
/// residual r = (x0 − f·u − x, y0 − f·w − y) [mm] and weights (wx, wy) [mm⁻²], the 2×6 matrix
/// H = ∂(x, y)/∂(Q-frame position, Q-frame rotation) of solve.hpp is H = s·Ĥ with
///
///   Ĥ = | 1  0  −u  −u·Qy          u·Qx + Qz   −Qy |
///       | 0  1  −w  −(w·Qy + Qz)   w·Qx         Qx |
///
/// (s·(u·Qx + Qz) = s·u·Qx − f, since f = −s·Qz), so that, with ax = s²·wx, ay = s²·wy,
///
///   HᵀPH = ax·ĥ0ᵀĥ0 + ay·ĥ1ᵀĥ1,   HᵀPr = s·(wx·rx·ĥ0 + wy·ry·ĥ1),   vᵀPv = wx·rx² + wy·ry².
///
/// accumulate() is written once for a lane type T: the Scalar (one point), Lanes<Scalar>, an
/// Eigen 2-array holding two points (one SSE2/NEON packet for double), or Double4, four points
/// in one AVX register (point_sums_avx2(), see dispatch.hpp), so that the compiler needs no
/// auto-vectorisation of the reduction. point_sums() is the pass over the points.

#include <Eigen/Core>
#include <cstddef>
#include <type_traits>

#include "dispatch.hpp"

#if RESECTION_X86_DISPATCH
#include <immintrin.h>
#endif

namespace resection {
namespace detail {

/// Two points' values side by side.
template <typename Scalar>
using Lanes = Eigen::Array<Scalar, 2, 1>;

/// The upper triangle of Σ HᵀPH (row by row: (0,0) (1,1), then (0,c) and (1,c) for c = 2…5,
/// then (r,c) for 2 ≤ r ≤ c ≤ 5), Σ HᵀPr and vᵀPv, per lane.
template <typename T>
struct ImageFrameSums {
  T n00, n11;
  T n0[4], n1[4];  // (0, c), (1, c), c = 2…5
  T n22, n23, n24, n25, n33, n34, n35, n44, n45, n55;
  T g[6];
  T e;  // vᵀPv

  /// All sums set to `zero` (a Scalar 0, or a zero Lanes).
  explicit ImageFrameSums(const T& zero)
      : n00(zero),
        n11(zero),
        n0{zero, zero, zero, zero},
        n1{zero, zero, zero, zero},
        n22(zero),
        n23(zero),
        n24(zero),
        n25(zero),
        n33(zero),
        n34(zero),
        n35(zero),
        n44(zero),
        n45(zero),
        n55(zero),
        g{zero, zero, zero, zero, zero, zero},
        e(zero) {}
};

/// T(v): a Scalar, or both lanes of a Lanes set to v.
template <typename T, typename Scalar>
T splat(const Scalar& v) {
  if constexpr (std::is_same<T, Scalar>::value)
    return v;
  else
    return T::Constant(v);
}

/// What accumulate() uses for every point of one linearisation, as lane values (for Lanes: each
/// scalar in both lanes once, not broadcast again at each pair): the rotation M (object → image,
/// row-major), −f and the principal point x0, y0 [mm].
template <typename T>
struct FrameConstants {
  T m[9];
  T minus_f, x0, y0;
  T one;  // 1 (the reciprocal of Qz)
  /// Uninitialised (point_sums_avx2() sets the lanes itself).
  FrameConstants() = default;
  template <typename Scalar>
  FrameConstants(const Eigen::Matrix<Scalar, 3, 3>& M, const Scalar& f, const Scalar& px,
                 const Scalar& py)
      : m{splat<T>(M(0, 0)), splat<T>(M(0, 1)), splat<T>(M(0, 2)),
          splat<T>(M(1, 0)), splat<T>(M(1, 1)), splat<T>(M(1, 2)),
          splat<T>(M(2, 0)), splat<T>(M(2, 1)), splat<T>(M(2, 2))},
        minus_f(splat<T>(Scalar(-f))),
        x0(splat<T>(px)),
        y0(splat<T>(py)),
        one(splat<T>(Scalar(1))) {}
};

/// Adds the point(s) with d = (dX, dY, dZ) = X − X0 [m], observed photo coordinates (ox, oy)
/// [mm] and weights (wx, wy) [mm⁻²] to S, for the rotation and interior orientation of k.
template <typename T>
EIGEN_ALWAYS_INLINE void accumulate(const FrameConstants<T>& k, const T& dX, const T& dY,
                                    const T& dZ, const T& ox, const T& oy, const T& wx, const T& wy,
                                    ImageFrameSums<T>& S) {
  const T Qx = k.m[0] * dX + k.m[1] * dY + k.m[2] * dZ;
  const T Qy = k.m[3] * dX + k.m[4] * dY + k.m[5] * dZ;
  const T Qz = k.m[6] * dX + k.m[7] * dY + k.m[8] * dZ;
  const T iqz = k.one / Qz;
  const T s = k.minus_f * iqz;  // −f/Qz
  const T u = Qx * iqz;
  const T w = Qy * iqz;
  const T rx = k.x0 + k.minus_f * u - ox;
  const T ry = k.y0 + k.minus_f * w - oy;
  const T s2 = s * s;
  const T ax = s2 * wx, ay = s2 * wy;
  const T cx = s * wx * rx, cy = s * wy * ry;  // HᵀPr = cx·ĥ0 + cy·ĥ1
  S.e += wx * rx * rx + wy * ry * ry;
  S.n00 += ax;
  S.n11 += ay;
  S.g[0] += cx;
  S.g[1] += cy;
  // ĥ0 = (1, 0, −u, −p03, h04, −Qy), ĥ1 = (0, 1, −w, −p13, h14, Qx), the signs taken out of
  // the products (exactly: negation is exact and rounding symmetric). The sums row by row
  // (r = 2…5: ax·ĥ0r, ay·ĥ1r, then the row's upper triangle), so that few values are live at
  // once: SSE2 has 16 registers for the 27 sums and the point's terms.
  const T p03 = u * Qy, h04 = u * Qx + Qz;
  const T p13 = w * Qy + Qz, h14 = w * Qx;
  {
    const T a2 = ax * u, b2 = ay * w;  // −ax·ĥ02, −ay·ĥ12
    S.n0[0] -= a2;
    S.n1[0] -= b2;
    S.n22 += a2 * u + b2 * w;
    S.n23 += a2 * p03 + b2 * p13;
    S.n24 -= a2 * h04 + b2 * h14;
    S.n25 += a2 * Qy - b2 * Qx;
    S.g[2] -= cx * u + cy * w;
  }
  {
    const T a3 = ax * p03, b3 = ay * p13;  // −ax·ĥ03, −ay·ĥ13
    S.n0[1] -= a3;
    S.n1[1] -= b3;
    S.n33 += a3 * p03 + b3 * p13;
    S.n34 -= a3 * h04 + b3 * h14;
    S.n35 += a3 * Qy - b3 * Qx;
    S.g[3] -= cx * p03 + cy * p13;
  }
  {
    const T a4 = ax * h04, b4 = ay * h14;
    S.n0[2] += a4;
    S.n1[2] += b4;
    S.n44 += a4 * h04 + b4 * h14;
    S.n45 += b4 * Qx - a4 * Qy;
    S.g[4] += cx * h04 + cy * h14;
  }
  const T a5 = ax * Qy, b5 = ay * Qx;  // −ax·ĥ05, ay·ĥ15
  S.n0[3] -= a5;
  S.n1[3] += b5;
  S.n55 += a5 * Qy + b5 * Qx;
  S.g[5] += cy * Qx - cx * Qy;
}

/// The sum of both lanes of a Lanes, or a Scalar itself.
template <typename Scalar>
Scalar lane_sum(const Lanes<Scalar>& x) {
  return x(0) + x(1);
}
template <typename Scalar>
Scalar lane_sum(const Scalar& x) {
  return x;
}

/// The blocks of NH = [A B; Bᵀ C] (A, C symmetric, both triangles), gH (6) and vᵀPv from the
/// sums of the pairs and of the last point of an odd count.
template <typename Scalar, typename T>
void finish_sums(const ImageFrameSums<T>& pairs, const ImageFrameSums<Scalar>& single,
                 Eigen::Matrix<Scalar, 3, 3>& A, Eigen::Matrix<Scalar, 3, 3>& B,
                 Eigen::Matrix<Scalar, 3, 3>& C, Scalar gH[6], Scalar& vtpv) {
  auto sum = [](const T& a, const Scalar& b) { return lane_sum<Scalar>(a) + b; };
  A(0, 0) = sum(pairs.n00, single.n00);
  A(1, 1) = sum(pairs.n11, single.n11);
  A(0, 1) = A(1, 0) = Scalar(0);
  A(0, 2) = A(2, 0) = sum(pairs.n0[0], single.n0[0]);
  A(1, 2) = A(2, 1) = sum(pairs.n1[0], single.n1[0]);
  A(2, 2) = sum(pairs.n22, single.n22);
  for (int c = 0; c < 3; ++c) {
    B(0, c) = sum(pairs.n0[c + 1], single.n0[c + 1]);
    B(1, c) = sum(pairs.n1[c + 1], single.n1[c + 1]);
  }
  B(2, 0) = sum(pairs.n23, single.n23);
  B(2, 1) = sum(pairs.n24, single.n24);
  B(2, 2) = sum(pairs.n25, single.n25);
  C(0, 0) = sum(pairs.n33, single.n33);
  C(0, 1) = C(1, 0) = sum(pairs.n34, single.n34);
  C(0, 2) = C(2, 0) = sum(pairs.n35, single.n35);
  C(1, 1) = sum(pairs.n44, single.n44);
  C(1, 2) = C(2, 1) = sum(pairs.n45, single.n45);
  C(2, 2) = sum(pairs.n55, single.n55);
  for (int k = 0; k < 6; ++k) gH[k] = sum(pairs.g[k], single.g[k]);
  vtpv = sum(pairs.e, single.e);
}

/// N = Bᵀ·NH·B and g = Bᵀ·gH with B = diag(−M, T), NH = [A B; Bᵀ C] (A(0,1) = 0), written out
/// with the structure of T = [−M·e_x, −(sκ, cκ, 0), −e_z] (solve.hpp, ResectionModel::linearize):
///   N11 = Mᵀ·A·M,   N12 = −Mᵀ·B·T,   N22 = Tᵀ·C·T,   g = (−Mᵀ·gH[0:3], Tᵀ·gH[3:6]).
/// N (6×6) gets both triangles.
template <typename Scalar>
void to_parameters(const Eigen::Matrix<Scalar, 3, 3>& M, const Scalar& sk, const Scalar& ck,
                   const Eigen::Matrix<Scalar, 3, 3>& A, const Eigen::Matrix<Scalar, 3, 3>& B,
                   const Eigen::Matrix<Scalar, 3, 3>& C, const Scalar gH[6],
                   Eigen::Matrix<Scalar, 6, 6>& N, Eigen::Matrix<Scalar, 6, 1>& g) {
  Scalar AM[3][3], BT[3][3], CT[3][3];
  for (int j = 0; j < 3; ++j) {
    AM[0][j] = A(0, 0) * M(0, j) + A(0, 2) * M(2, j);  // A(0, 1) = 0
    AM[1][j] = A(1, 1) * M(1, j) + A(1, 2) * M(2, j);
    AM[2][j] = A(0, 2) * M(0, j) + A(1, 2) * M(1, j) + A(2, 2) * M(2, j);
  }
  for (int i = 0; i < 3; ++i) {  // X·T for X = B, C
    BT[i][0] = -(B(i, 0) * M(0, 0) + B(i, 1) * M(1, 0) + B(i, 2) * M(2, 0));
    BT[i][1] = -(B(i, 0) * sk + B(i, 1) * ck);
    BT[i][2] = -B(i, 2);
    CT[i][0] = -(C(i, 0) * M(0, 0) + C(i, 1) * M(1, 0) + C(i, 2) * M(2, 0));
    CT[i][1] = -(C(i, 0) * sk + C(i, 1) * ck);
    CT[i][2] = -C(i, 2);
  }
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i <= j; ++i)
      N(i, j) = N(j, i) = M(0, i) * AM[0][j] + M(1, i) * AM[1][j] + M(2, i) * AM[2][j];
    for (int i = 0; i < 3; ++i)
      N(i, j + 3) = N(j + 3, i) = -(M(0, i) * BT[0][j] + M(1, i) * BT[1][j] + M(2, i) * BT[2][j]);
    // row 0 of Tᵀ·CT: −(M·e_x)·CT(:, j)
    N(3, j + 3) = N(j + 3, 3) = -(M(0, 0) * CT[0][j] + M(1, 0) * CT[1][j] + M(2, 0) * CT[2][j]);
    g(j) = -(M(0, j) * gH[0] + M(1, j) * gH[1] + M(2, j) * gH[2]);
  }
  N(4, 4) = -(sk * CT[0][1] + ck * CT[1][1]);
  N(4, 5) = N(5, 4) = -(sk * CT[0][2] + ck * CT[1][2]);
  N(5, 5) = -CT[2][2];
  g(3) = -(M(0, 0) * gH[3] + M(1, 0) * gH[4] + M(2, 0) * gH[5]);
  g(4) = -(sk * gH[3] + ck * gH[4]);
  g(5) = -gH[5];
}

/// One pass over the points for linearize(): the points i = 0, step, 2·step, … < n of
/// `points` (each with .ground [m], .image [mm] and .weight), d = (X − g0) − c [m] (X − g0
/// first: exact for UTM-sized X near g0), the rotation M, −f and x0, y0 [mm] of
/// FrameConstants, and the weights (wx, wy) = (1/σx², 1/σy²) [mm⁻²].
template <typename Scalar, typename Point>
struct PointPass {
  const Point* points = nullptr;
  std::size_t n = 0;
  std::size_t step = 1;
  Eigen::Matrix<Scalar, 3, 3> M = Eigen::Matrix<Scalar, 3, 3>::Identity();
  Scalar f = Scalar(0), x0 = Scalar(0), y0 = Scalar(0);
  Eigen::Matrix<Scalar, 3, 1> g0 = Eigen::Matrix<Scalar, 3, 1>::Zero(),
                              c = Eigen::Matrix<Scalar, 3, 1>::Zero();
  Scalar wx = Scalar(0), wy = Scalar(0);
};

/// The blocks of Σ HᵀPH = [A B; Bᵀ C], Σ HᵀPr (gH) and vᵀPv of a PointPass (finish_sums());
/// written whole by point_sums(), so left uninitialised.
template <typename Scalar>
struct PointSums {
  Eigen::Matrix<Scalar, 3, 3> A, B, C;
  Scalar gH[6];
  Scalar vtpv;
};

/// point_sums() on any CPU: two points at a time (Lanes: one SSE2/NEON packet for double), the
/// last one of an odd count alone.
template <typename Scalar, typename Point>
void point_sums_portable(const PointPass<Scalar, Point>& pass, PointSums<Scalar>& out) {
  using L = Lanes<Scalar>;
  ImageFrameSums<L> pairs(L::Zero());
  ImageFrameSums<Scalar> single(Scalar(0));
  const Point* points = pass.points;
  const std::size_t n = pass.n, step = pass.step;
  std::size_t i = 0;
  if (step < n) {  // at least two points
    const FrameConstants<L> k(pass.M, pass.f, pass.x0, pass.y0);
    const L gX = splat<L>(pass.g0(0)), gY = splat<L>(pass.g0(1)), gZ = splat<L>(pass.g0(2));
    const L cX = splat<L>(pass.c(0)), cY = splat<L>(pass.c(1)), cZ = splat<L>(pass.c(2));
    const L w0 = splat<L>(pass.wx), w1 = splat<L>(pass.wy);
    for (; i + step < n; i += 2 * step) {
      const auto& p = points[i];
      const auto& q = points[i + step];
      const L weight(p.weight, q.weight);
      const L dX = (L(p.ground(0), q.ground(0)) - gX) - cX;
      const L dY = (L(p.ground(1), q.ground(1)) - gY) - cY;
      const L dZ = (L(p.ground(2), q.ground(2)) - gZ) - cZ;
      accumulate(k, dX, dY, dZ, L(p.image(0), q.image(0)), L(p.image(1), q.image(1)),
                 L(w0 * weight), L(w1 * weight), pairs);
    }
  }
  if (i < n) {
    const auto& p = points[i];
    const Eigen::Matrix<Scalar, 3, 1> d = p.ground - pass.g0 - pass.c;
    accumulate(FrameConstants<Scalar>(pass.M, pass.f, pass.x0, pass.y0), d(0), d(1), d(2),
               p.image(0), p.image(1), pass.wx * p.weight, pass.wy * p.weight, single);
  }
  finish_sums(pairs, single, out.A, out.B, out.C, out.gH, out.vtpv);
}

#if RESECTION_X86_DISPATCH
/// Four doubles (one AVX register; point_sums_avx2()).
typedef double Double4 __attribute__((vector_size(32)));

/// point_sums() for double with AVX2 and FMA (compiled for them whatever the build's flags;
/// call only where has_avx2_fma()): four points at a time, the last 1–3 with as many copies
/// of the last point at weight 0 (every term of a point has a factor wx or wy, so the copies
/// add exact zeros). The same sums as point_sums_portable() up to rounding (another order of
/// the additions, and a·b + c contracted to one rounding where the compiler contracts).
template <typename Point>
__attribute__((target("avx2,fma"))) void point_sums_avx2(const PointPass<double, Point>& pass,
                                                         PointSums<double>& out) {
  using V = Double4;
  // Every value below built in this function (a Double4 returned or passed by value by code
  // compiled without AVX would change the ABI).
  const V zero = {0.0, 0.0, 0.0, 0.0};
  ImageFrameSums<V> S(zero);
  const Point* points = pass.points;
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
    const Point &p0 = points[i], &p1 = points[i + step], &p2 = points[i + 2 * step],
                &p3 = points[i + 3 * step];
    add(p0, p1, p2, p3, V{p0.weight, p1.weight, p2.weight, p3.weight});
  }
  if (i < n) {  // 1–3 points left: j1, j2 = the next ones, or copies of the last at weight 0
    const std::size_t j1 = i + step < n ? i + step : i;
    const std::size_t j2 = i + 2 * step < n ? i + 2 * step : j1;
    const Point &p0 = points[i], &p1 = points[j1], &p2 = points[j2];
    add(p0, p1, p2, p2, V{p0.weight, j1 != i ? p1.weight : 0.0, j2 != j1 ? p2.weight : 0.0, 0.0});
  }
  // The lane sums (x0 + x1) + (x2 + x3), four sums at a time: hadd gives (a0 + a1, b0 + b1,
  // a2 + a3, b2 + b3), and the two halves of two of them are added.
  ImageFrameSums<double> R(0.0);
  double* const dst[28] = {&R.n00,   &R.n11,   &R.n22,   &R.n23,   &R.n0[0], &R.n0[1], &R.n0[2],
                           &R.n0[3], &R.n1[0], &R.n1[1], &R.n1[2], &R.n1[3], &R.n24,   &R.n25,
                           &R.n33,   &R.n34,   &R.n35,   &R.n44,   &R.n45,   &R.n55,   &R.g[0],
                           &R.g[1],  &R.g[2],  &R.g[3],  &R.g[4],  &R.g[5],  &R.e,     nullptr};
  const V* const src[28] = {&S.n00,   &S.n11,   &S.n22,   &S.n23,   &S.n0[0], &S.n0[1], &S.n0[2],
                            &S.n0[3], &S.n1[0], &S.n1[1], &S.n1[2], &S.n1[3], &S.n24,   &S.n25,
                            &S.n33,   &S.n34,   &S.n35,   &S.n44,   &S.n45,   &S.n55,   &S.g[0],
                            &S.g[1],  &S.g[2],  &S.g[3],  &S.g[4],  &S.g[5],  &S.e,     &zero};
  for (int q = 0; q < 28; q += 4) {
    const __m256d t0 = _mm256_hadd_pd(__m256d(*src[q]), __m256d(*src[q + 1]));
    const __m256d t1 = _mm256_hadd_pd(__m256d(*src[q + 2]), __m256d(*src[q + 3]));
    alignas(32) double sums[4];
    _mm256_store_pd(sums, _mm256_add_pd(_mm256_permute2f128_pd(t0, t1, 0x20),
                                        _mm256_permute2f128_pd(t0, t1, 0x31)));
    for (int j = 0; j < 4; ++j)
      if (dst[q + j] != nullptr) *dst[q + j] = sums[j];
  }
  const ImageFrameSums<double> none(0.0);
  finish_sums(R, none, out.A, out.B, out.C, out.gH, out.vtpv);
}

#endif

/// Σ HᵀPH, Σ HᵀPr and vᵀPv of the points of `pass` (the per-point work of linearize()):
/// point_sums_avx2() for double on a CPU with AVX2 and FMA (RESECTION_X86_DISPATCH), else
/// point_sums_portable().
template <typename Scalar, typename Point>
void point_sums(const PointPass<Scalar, Point>& pass, PointSums<Scalar>& out) {
#if RESECTION_X86_DISPATCH
  if constexpr (std::is_same<Scalar, double>::value) {
    if (has_avx2_fma()) {
      point_sums_avx2(pass, out);
      return;
    }
  }
#endif
  point_sums_portable(pass, out);
}

}  // namespace detail
}  // namespace resection
