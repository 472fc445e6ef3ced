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
/// accumulate() is written once for a lane type T: the Scalar (one point) or Lanes<Scalar>, an
/// Eigen 2-array holding two points (one SSE2/NEON packet for double), so that the compiler
/// needs no auto-vectorisation of the reduction.

#include <Eigen/Core>
#include <type_traits>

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

}  // namespace detail
}  // namespace resection
