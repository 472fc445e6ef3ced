#pragma once
/// \file detail/kernels/image_frame_sums.hpp
/// Kernel: the normal equations of the plain collinearity model (models/plain_model.hpp) from
/// sums taken in the image frame, two points at a time. normal_equations_reference() is the
/// same N, g and vᵀPv as the textbook writes them, Σ JᵀPJ with J the collinearity Jacobian of
/// each point (collinearity.hpp); tests/test_kernels.cpp checks that the two agree.
///
/// The factorisation. With Q = M·d (d = X − X0) and G = ∂(x, y)/∂Q = s·[1 0 −u; 0 1 −w]
/// (s = −f/Qz, u = Qx/Qz, w = Qy/Qz), the collinearity Jacobian factors as J = H·B,
///
///   H = [G, −G·[Q]×] (2×6, per point),   B = diag(−M, T) (6×6, once per linearisation),
///
/// because ∂Q/∂X0 = −M and ∂Q/∂θ = (∂M/∂θ)·Mᵀ·Q = s_θ × Q = −[Q]×·s_θ for θ = ω, φ, κ, where
/// s_θ = vee((∂M/∂θ)·Mᵀ) and T = [s_ω s_φ s_κ]. With M = R(κ)R(φ)R(ω) and R'(θ)R(θ)ᵀ = [−e]× for
/// each elementary rotation about its axis e: s_ω = −(first column of M), s_φ = −(sκ, cκ, 0),
/// s_κ = −e_z. So N = Bᵀ·(Σ HᵀPH)·B and g = Bᵀ·Σ HᵀPr: per point only H (two of its twelve
/// entries are 0) and the upper triangle of HᵀPH, the rotation to the parameters once.
///
/// Per point, with residual r = (x0 − f·u − x, y0 − f·w − y) [mm] and weights (wx, wy)
/// [mm⁻²], H = s·Ĥ with
///
///   Ĥ = | 1  0  −u  −u·Qy          u·Qx + Qz   −Qy |
///       | 0  1  −w  −(w·Qy + Qz)   w·Qx         Qx |
///
/// (s·(u·Qx + Qz) = s·u·Qx − f, since f = −s·Qz), and with ax = s²·wx, ay = s²·wy
///
///   HᵀPH = ax·ĥ0ᵀĥ0 + ay·ĥ1ᵀĥ1,   HᵀPr = s·(wx·rx·ĥ0 + wy·ry·ĥ1),   vᵀPv = wx·rx² + wy·ry².
///
/// accumulate() is written once for a lane type T: the scalar (one point), Lanes (two points,
/// lanes.hpp) or the four of the AVX2 copy (src/resection/kernels_avx2.cpp).

#include <Eigen/Core>
#include <cstddef>
#include <type_traits>

#include "../../collinearity.hpp"
#include "avx2.hpp"
#include "lanes.hpp"
#include "point_pass.hpp"
#include "switches.hpp"

namespace resection::detail::kernels {

/// The upper triangle of Σ HᵀPH (row by row: (0,0) (1,1), then (0,c) and (1,c) for c = 2…5,
/// then (r,c) for 2 ≤ r ≤ c ≤ 5), Σ HᵀPr and vᵀPv, per lane.
template <typename T>
struct ImageFrameSums {
  T n00, n11;
  T n0[4], n1[4];  // (0, c), (1, c), c = 2…5
  T n22, n23, n24, n25, n33, n34, n35, n44, n45, n55;
  T g[6];
  T e;  // vᵀPv

  /// All sums set to `zero`.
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

/// What accumulate() uses for every point of one linearisation, as lane values (each scalar in
/// every lane once, not broadcast again at each point): the rotation M (object → image,
/// row-major), −f and the principal point x0, y0 [mm].
template <typename T>
struct FrameConstants {
  T m[9];
  T minus_f, x0, y0;
  T one;  // 1 (the reciprocal of Qz)
  /// Uninitialised (the AVX2 copy sets the lanes itself).
  FrameConstants() = default;
  template <typename Scalar>
  FrameConstants(const Eigen::Matrix<Scalar, 3, 3>& M, const Scalar& f, const Scalar& px,
                 const Scalar& py)
      : m{lanes_of(M(0, 0)), lanes_of(M(0, 1)), lanes_of(M(0, 2)),
          lanes_of(M(1, 0)), lanes_of(M(1, 1)), lanes_of(M(1, 2)),
          lanes_of(M(2, 0)), lanes_of(M(2, 1)), lanes_of(M(2, 2))},
        minus_f(lanes_of(Scalar(-f))),
        x0(lanes_of(px)),
        y0(lanes_of(py)),
        one(lanes_of(Scalar(1))) {}

 private:
  template <typename Scalar>
  static T lanes_of(const Scalar& v) {
    if constexpr (std::is_same<T, Scalar>::value)
      return v;
    else
      return T{v, v};
  }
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

/// The blocks of NH = Σ HᵀPH = [A B; Bᵀ C] (A, C symmetric, both triangles), gH = Σ HᵀPr and
/// vᵀPv of a pass: written whole by finish_sums(), so left uninitialised.
template <typename Scalar>
struct PointSums {
  Eigen::Matrix<Scalar, 3, 3> A, B, C;
  Scalar gH[6];
  Scalar vtpv;
};

/// The lane sums of `pairs` (lane_sum: two lanes; a scalar: itself) plus those of `single`
/// (the last point of an odd count) into out.
template <typename Scalar, typename T, class LaneSum>
void finish_sums(const ImageFrameSums<T>& pairs, const ImageFrameSums<Scalar>& single,
                 LaneSum lane_sum, PointSums<Scalar>& out) {
  auto sum = [&](const T& a, const Scalar& b) { return lane_sum(a) + b; };
  auto& A = out.A;
  auto& B = out.B;
  auto& C = out.C;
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
  for (int k = 0; k < 6; ++k) out.gH[k] = sum(pairs.g[k], single.g[k]);
  out.vtpv = sum(pairs.e, single.e);
}

/// N = Bᵀ·NH·B and g = Bᵀ·gH with B = diag(−M, T), NH = [A B; Bᵀ C] (A(0,1) = 0), written out
/// with the structure of T = [−M·e_x, −(sκ, cκ, 0), −e_z] (see the file comment):
///   N11 = Mᵀ·A·M,   N12 = −Mᵀ·B·T,   N22 = Tᵀ·C·T,   g = (−Mᵀ·gH[0:3], Tᵀ·gH[3:6]).
/// N (6×6) gets both triangles.
template <typename Scalar>
void to_parameters(const Eigen::Matrix<Scalar, 3, 3>& M, const Scalar& sk, const Scalar& ck,
                   const PointSums<Scalar>& S, Eigen::Matrix<Scalar, 6, 6>& N,
                   Eigen::Matrix<Scalar, 6, 1>& g) {
  const auto& A = S.A;
  const auto& B = S.B;
  const auto& C = S.C;
  const Scalar* gH = S.gH;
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

/// Adds point p of a pass to S (one point: T = Scalar).
template <typename Scalar>
void accumulate_one(const PointPass<Scalar>& pass, const PassPoint<Scalar>& p,
                    ImageFrameSums<Scalar>& S) {
  const Eigen::Matrix<Scalar, 3, 1> d = p.ground - pass.g0 - pass.c;
  accumulate(FrameConstants<Scalar>(pass.M, pass.f, pass.x0, pass.y0), d(0), d(1), d(2), p.image(0),
             p.image(1), pass.wx * p.weight, pass.wy * p.weight, S);
}

/// Σ HᵀPH, Σ HᵀPr and vᵀPv of the points of a pass, one point at a time.
template <typename Scalar>
void image_frame_sums_one_by_one(const PointPass<Scalar>& pass, PointSums<Scalar>& out) {
  ImageFrameSums<Scalar> single(Scalar(0));
  for (std::size_t i = 0; i < pass.n; i += pass.step) accumulate_one(pass, pass.point(i), single);
  const ImageFrameSums<Scalar> none(Scalar(0));
  finish_sums(
      single, none, [](const Scalar& x) { return x; }, out);
}

#if RESECTION_HAVE_LANES
/// image_frame_sums() in double two points at a time (Lanes), the last one of an odd count
/// alone.
inline void image_frame_sums_lanes(const PointPass<double>& pass, PointSums<double>& out) {
  ImageFrameSums<double> single(0.0);
  ImageFrameSums<Lanes> pairs(splat(0.0));
  const std::size_t n = pass.n, step = pass.step;
  std::size_t i = 0;
  if (step < n) {  // at least two points
    const FrameConstants<Lanes> k(pass.M, pass.f, pass.x0, pass.y0);
    const Lanes gX = splat(pass.g0(0)), gY = splat(pass.g0(1)), gZ = splat(pass.g0(2));
    const Lanes cX = splat(pass.c(0)), cY = splat(pass.c(1)), cZ = splat(pass.c(2));
    const Lanes w0 = splat(pass.wx), w1 = splat(pass.wy);
    for (; i + step < n; i += 2 * step) {
      const PassPoint<double> p = pass.point(i);
      const PassPoint<double> q = pass.point(i + step);
      const Lanes weight{p.weight, q.weight};
      const Lanes dX = (Lanes{p.ground(0), q.ground(0)} - gX) - cX;
      const Lanes dY = (Lanes{p.ground(1), q.ground(1)} - gY) - cY;
      const Lanes dZ = (Lanes{p.ground(2), q.ground(2)} - gZ) - cZ;
      accumulate(k, dX, dY, dZ, Lanes{p.image(0), q.image(0)}, Lanes{p.image(1), q.image(1)},
                 Lanes(w0 * weight), Lanes(w1 * weight), pairs);
    }
  }
  if (i < n) accumulate_one(pass, pass.point(i), single);
  finish_sums(
      pairs, single, [](const Lanes& x) { return lane_sum(x); }, out);
}
#endif

/// Σ HᵀPH, Σ HᵀPr and vᵀPv of the points of a pass: in double two points at a time
/// (image_frame_sums_lanes(), unless switched off), other scalars one point at a time.
template <typename Scalar>
void image_frame_sums(const PointPass<Scalar>& pass, PointSums<Scalar>& out) {
#if RESECTION_HAVE_LANES
  if constexpr (std::is_same<Scalar, double>::value) {
    if (!kSwitchable || switches().lanes) {
      image_frame_sums_lanes(pass, out);
      return;
    }
  }
#endif
  image_frame_sums_one_by_one(pass, out);
}

/// The reference of normal_equations(): Σ JᵀPJ, Σ JᵀPr and Σ rᵀPr over the points of the pass,
/// J = ∂(x, y)/∂(X0, Y0, Z0, ω, φ, κ) the collinearity Jacobian of each point
/// (collinearity.hpp, from the pass's angles), r = F − (x, y) its residual and
/// P = weight·diag(wx, wy).
template <typename Scalar>
void normal_equations_reference(const PointPass<Scalar>& pass, Eigen::Matrix<Scalar, 6, 6>& N,
                                Eigen::Matrix<Scalar, 6, 1>& g, Scalar& vtpv) {
  const Collinearity<Scalar> camera = pass_camera(pass);
  N.setZero();
  g.setZero();
  vtpv = Scalar(0);
  Eigen::Matrix<Scalar, 2, 6> J;
  for (std::size_t i = 0; i < pass.n; i += pass.step) {
    const PassPoint<Scalar> p = pass.point(i);
    const Eigen::Matrix<Scalar, 2, 1> r = camera.project(p.ground - pass.g0, J) - p.image;
    const Eigen::Matrix<Scalar, 2, 1> w(pass.wx * p.weight, pass.wy * p.weight);
    N.noalias() += J.transpose() * w.asDiagonal() * J;
    g.noalias() += J.transpose() * w.asDiagonal() * r;
    vtpv += w(0) * r(0) * r(0) + w(1) * r(1) * r(1);
  }
}

/// The normal equations of a pass: N = AᵀPA (6×6, both triangles), g = AᵀPr and vᵀPv, by the
/// kernel (image-frame sums; for double in the AVX2 copy where avx2_usable()) or, with the
/// kernel switched off, by the reference. sk, ck: sin κ and cos κ of M.
template <typename Scalar>
void normal_equations(const PointPass<Scalar>& pass, const Scalar& sk, const Scalar& ck,
                      Eigen::Matrix<Scalar, 6, 6>& N, Eigen::Matrix<Scalar, 6, 1>& g,
                      Scalar& vtpv) {
  if constexpr (kSwitchable) {
    if (!switches().image_frame_sums) {
      normal_equations_reference(pass, N, g, vtpv);
      return;
    }
  }
  PointSums<Scalar> S;
  if constexpr (std::is_same<Scalar, double>::value && kAvx2) {
    if (avx2_usable())
      image_frame_sums_avx2(pass, S);
    else
      image_frame_sums(pass, S);
  } else {
    image_frame_sums(pass, S);
  }
  to_parameters(pass.M, sk, ck, S, N, g);
  vtpv = S.vtpv;
}

}  // namespace resection::detail::kernels
