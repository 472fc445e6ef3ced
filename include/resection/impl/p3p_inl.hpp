#pragma once
/// \file impl/p3p_inl.hpp
/// The definitions of p3p.hpp: the quartic of Grunert's formulation, solved by Ferrari's method,
/// and the poses from its roots.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <type_traits>

#include "../p3p.hpp"

namespace resection {

namespace detail {

/// The largest real root of x³ + a·x² + b·x + c.
inline double cubic_largest_real_root(double a, double b, double c) {
  const double P = b - a * a / 3.0;
  const double Q = 2.0 * a * a * a / 27.0 - a * b / 3.0 + c;
  const double disc = 0.25 * Q * Q + P * P * P / 27.0;
  double t;
  if (disc > 0) {
    const double sq = std::sqrt(disc);
    t = std::cbrt(-0.5 * Q + sq) + std::cbrt(-0.5 * Q - sq);
  } else {
    const double r = std::sqrt(-P / 3.0);
    const double arg = r > 0 ? (-0.5 * Q) / (r * r * r) : 0.0;
    const double theta = std::acos(std::fmax(-1.0, std::fmin(1.0, arg)));
    t = 2.0 * r * std::cos(theta / 3.0);
  }
  double x = t - a / 3.0;
  for (int i = 0; i < 3; ++i) {  // Newton polish
    const double f = ((x + a) * x + b) * x + c;
    const double d = (3.0 * x + 2.0 * a) * x + b;
    if (d == 0) break;
    x -= f / d;
  }
  return x;
}

/// Real roots of c[4]·x⁴ + c[3]·x³ + c[2]·x² + c[1]·x + c[0] (c[4] ≠ 0) into roots; returns the
/// count (0–4; a double root may appear twice).
RESECTION_INLINE int solve_quartic(const double c[5], double roots[4]) {
  if (!(std::fabs(c[4]) > 0)) return 0;
  const double A = c[3] / c[4], B = c[2] / c[4], C = c[1] / c[4], D = c[0] / c[4];
  const double A2 = A * A;
  const double p = B - 3.0 * A2 / 8.0;
  const double q = C - A * B / 2.0 + A2 * A / 8.0;
  const double r = D - A * C / 4.0 + A2 * B / 16.0 - 3.0 * A2 * A2 / 256.0;
  double y[4];
  int n = 0;
  const double scale = 1.0 + std::fabs(p) + std::sqrt(std::fabs(r));
  auto quadratic = [&](double b1, double c1) {  // y² + b1·y + c1 = 0
    double disc = b1 * b1 - 4.0 * c1;
    if (disc < 0 && disc > -1e-12 * (b1 * b1 + std::fabs(c1) + 1e-300)) disc = 0;
    if (disc < 0) return;
    const double sq = std::sqrt(disc);
    y[n++] = 0.5 * (-b1 + sq);
    y[n++] = 0.5 * (-b1 - sq);
  };
  if (std::fabs(q) < 1e-14 * scale * scale * scale) {  // biquadratic: z = y²
    double disc = p * p - 4.0 * r;
    if (disc < 0 && disc > -1e-12 * (p * p + std::fabs(r))) disc = 0;
    if (disc >= 0) {
      const double sq = std::sqrt(disc);
      for (const double z : {0.5 * (-p + sq), 0.5 * (-p - sq)}) {
        if (z >= 0) {
          y[n++] = std::sqrt(z);
          y[n++] = -std::sqrt(z);
        }
      }
    }
  } else {
    const double m = cubic_largest_real_root(p, 0.25 * p * p - r, -0.125 * q * q);
    if (!(m > 0)) return 0;
    const double s = std::sqrt(2.0 * m);
    quadratic(-s, 0.5 * p + m + q / (2.0 * s));
    quadratic(s, 0.5 * p + m - q / (2.0 * s));
  }
  for (int i = 0; i < n; ++i) {
    double x = y[i] - A / 4.0;
    for (int k = 0; k < 4; ++k) {  // Newton polish on the original quartic
      const double f = (((c[4] * x + c[3]) * x + c[2]) * x + c[1]) * x + c[0];
      const double d = ((4.0 * c[4] * x + 3.0 * c[3]) * x + 2.0 * c[2]) * x + c[1];
      if (d == 0) break;
      const double step = f / d;
      x -= step;
      if (std::fabs(step) <= 1e-15 * (1.0 + std::fabs(x))) break;
    }
    roots[i] = x;
  }
  return n;
}

/// Product of polynomials with ascending coefficients.
template <typename Scalar, std::size_t Na, std::size_t Nb>
std::array<Scalar, Na + Nb - 1> poly_mul(const std::array<Scalar, Na>& a,
                                         const std::array<Scalar, Nb>& b) {
  std::array<Scalar, Na + Nb - 1> out{};
  for (std::size_t i = 0; i < Na; ++i)
    for (std::size_t j = 0; j < Nb; ++j) out[i + j] += a[i] * b[j];
  return out;
}

/// Orthonormal frame (as columns) of a triangle: e1 along 0→1, e3 normal to its plane.
template <typename Scalar>
Matrix3<Scalar> triangle_frame(const Vector3<Scalar>& p0, const Vector3<Scalar>& p1,
                               const Vector3<Scalar>& p2) {
  const Vector3<Scalar> e1 = (p1 - p0).normalized();
  const Vector3<Scalar> e3 = e1.cross(p2 - p0).normalized();
  Matrix3<Scalar> F;
  F << e1, e3.cross(e1), e3;
  return F;
}

}  // namespace detail

template <typename Scalar>
Vector3<Scalar> bearing(const InteriorOrientation<Scalar>& io, const Vector2<Scalar>& xy) {
  return Vector3<Scalar>(xy(0) - io.x0, xy(1) - io.y0, -io.f).normalized();
}

namespace detail {

/// The quartic of Grunert's formulation in v (ascending coefficients) for the squared sides
/// a2, b2, c2 of the ground triangle and the cosines ca, cb, cg of the angles between the
/// bearings; and the polynomials N, D of u = N(v)/D(v).
template <typename Scalar>
void grunert_quartic(Scalar a2, Scalar b2, Scalar c2, Scalar ca, Scalar cb, Scalar cg, double q[5],
                     std::array<Scalar, 3>& N, std::array<Scalar, 2>& D) {
  // N(v), D(v), K(v) = b² − c²(1 + v² − 2v·cos β), ascending coefficients.
  N = {b2 + a2 - c2, Scalar(-2) * (a2 - c2) * cb, -b2 + a2 - c2};
  D = {Scalar(2) * b2 * cg, Scalar(-2) * b2 * ca};
  const std::array<Scalar, 3> K = {b2 - c2, Scalar(2) * c2 * cb, -c2};
  const auto NN = poly_mul(N, N);
  const auto ND = poly_mul(N, D);
  const auto KDD = poly_mul(K, poly_mul(D, D));
  for (int i = 0; i < 5; ++i)
    q[i] = double(b2 * NN[std::size_t(i)] + KDD[std::size_t(i)] -
                  (i < 4 ? Scalar(2) * b2 * cg * ND[std::size_t(i)] : Scalar(0)));
}

}  // namespace detail

template <typename Scalar>
int p3p(const std::array<Vector3<Scalar>, 3>& f, const std::array<Vector3<Scalar>, 3>& P,
        std::array<ExteriorOrientation<Scalar>, 4>& out) {
  static_assert(std::is_floating_point<Scalar>::value, "P3P solves its quartic in double");
  using std::abs;
  using std::sqrt;
  const Scalar a2 = (P[1] - P[2]).squaredNorm(), b2 = (P[0] - P[2]).squaredNorm(),
               c2 = (P[0] - P[1]).squaredNorm();
  if (!(a2 > 0 && b2 > 0 && c2 > 0)) return 0;
  const Scalar ca = f[1].dot(f[2]), cb = f[0].dot(f[2]), cg = f[0].dot(f[1]);
  double q[5];
  std::array<Scalar, 3> N;
  std::array<Scalar, 2> D;
  detail::grunert_quartic(a2, b2, c2, ca, cb, cg, q, N, D);
  double roots[4];
  const int nr = detail::solve_quartic(q, roots);
  const Matrix3<Scalar> FP = detail::triangle_frame(P[0], P[1], P[2]);
  int count = 0;
  for (int i = 0; i < nr; ++i) {
    const Scalar v = Scalar(roots[i]);
    if (!(v > 0)) continue;
    const Scalar Dv = D[0] + D[1] * v;
    if (abs(Dv) < Scalar(1e-14) * (abs(D[0]) + abs(D[1]) * abs(v))) continue;
    const Scalar u = (N[0] + (N[1] + N[2] * v) * v) / Dv;
    if (!(u > 0)) continue;
    const Scalar den = Scalar(1) + v * v - Scalar(2) * v * cb;
    if (!(den > 0)) continue;
    const Scalar s1 = sqrt(b2 / den), s2 = u * s1, s3 = v * s1;
    // The third distance equation holds by construction; reject numerical junk.
    const Scalar e1 = s2 * s2 + s3 * s3 - Scalar(2) * s2 * s3 * ca - a2;
    if (!(abs(e1) <= Scalar(1e-6) * a2)) continue;
    const Vector3<Scalar> Q0 = s1 * f[0], Q1 = s2 * f[1], Q2 = s3 * f[2];
    const Matrix3<Scalar> FQ = detail::triangle_frame(Q0, Q1, Q2);
    const Matrix3<Scalar> M = FQ * FP.transpose();  // Q − Q0 = M·(P − P0)
    ExteriorOrientation<Scalar> eo;
    eo.position = P[0] - M.transpose() * Q0;
    angles_from_rotation(M, eo.omega, eo.phi, eo.kappa);
    if (!eo.to_vector().allFinite()) continue;
    bool duplicate = false;
    for (int k = 0; k < count; ++k)
      duplicate = duplicate || (out[std::size_t(k)].position - eo.position).norm() <=
                                   Scalar(1e-9) * (Scalar(1) + eo.position.norm());
    if (!duplicate) out[std::size_t(count++)] = eo;
  }
  return count;
}

}  // namespace resection
