#pragma once
/// \file impl/p3p_inl.hpp
/// The definitions of p3p.hpp: the quartic of Grunert's formulation, solved by Ferrari's method,
/// and the poses from its roots.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>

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
template <std::size_t Na, std::size_t Nb>
std::array<double, Na + Nb - 1> poly_mul(const std::array<double, Na>& a,
                                         const std::array<double, Nb>& b) {
  std::array<double, Na + Nb - 1> out{};
  for (std::size_t i = 0; i < Na; ++i)
    for (std::size_t j = 0; j < Nb; ++j) out[i + j] += a[i] * b[j];
  return out;
}

/// Orthonormal frame (as columns) of a triangle: e1 along 0→1, e3 normal to its plane.
inline Eigen::Matrix3d triangle_frame(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                      const Eigen::Vector3d& p2) {
  const Eigen::Vector3d e1 = (p1 - p0).normalized();
  const Eigen::Vector3d e3 = e1.cross(p2 - p0).normalized();
  Eigen::Matrix3d F;
  F << e1, e3.cross(e1), e3;
  return F;
}

}  // namespace detail

/// Unit bearing in the image frame of photo coordinates (x, y) [mm]: ∝ (x − x0, y − y0, −f).
RESECTION_INLINE Eigen::Vector3d bearing(const InteriorOrientation<double>& io,
                                         const Eigen::Vector2d& xy) {
  return Eigen::Vector3d(xy(0) - io.x0, xy(1) - io.y0, -io.f).normalized();
}

/// P3P: the up to four exterior orientations that image the ground points P[k] [m] along the
/// unit bearings f[k] (image frame). Returns their count; each has every point in front.
RESECTION_INLINE int p3p(const std::array<Eigen::Vector3d, 3>& f,
                         const std::array<Eigen::Vector3d, 3>& P,
                         std::array<ExteriorOrientation<double>, 4>& out) {
  const double a2 = (P[1] - P[2]).squaredNorm(), b2 = (P[0] - P[2]).squaredNorm(),
               c2 = (P[0] - P[1]).squaredNorm();
  if (!(a2 > 0 && b2 > 0 && c2 > 0)) return 0;
  const double ca = f[1].dot(f[2]), cb = f[0].dot(f[2]), cg = f[0].dot(f[1]);
  // N(v), D(v), K(v) = b² − c²(1 + v² − 2v·cos β), ascending coefficients.
  const std::array<double, 3> N = {b2 + a2 - c2, -2.0 * (a2 - c2) * cb, -b2 + a2 - c2};
  const std::array<double, 2> D = {2.0 * b2 * cg, -2.0 * b2 * ca};
  const std::array<double, 3> K = {b2 - c2, 2.0 * c2 * cb, -c2};
  const auto NN = detail::poly_mul(N, N);
  const auto ND = detail::poly_mul(N, D);
  const auto KDD = detail::poly_mul(K, detail::poly_mul(D, D));
  double q[5];
  for (int i = 0; i < 5; ++i)
    q[i] = b2 * NN[std::size_t(i)] + KDD[std::size_t(i)] -
           (i < 4 ? 2.0 * b2 * cg * ND[std::size_t(i)] : 0.0);
  double roots[4];
  const int nr = detail::solve_quartic(q, roots);
  const Eigen::Matrix3d FP = detail::triangle_frame(P[0], P[1], P[2]);
  int count = 0;
  for (int i = 0; i < nr; ++i) {
    const double v = roots[i];
    if (!(v > 0)) continue;
    const double Dv = D[0] + D[1] * v;
    if (std::fabs(Dv) < 1e-14 * (std::fabs(D[0]) + std::fabs(D[1]) * std::fabs(v))) continue;
    const double u = (N[0] + (N[1] + N[2] * v) * v) / Dv;
    if (!(u > 0)) continue;
    const double den = 1.0 + v * v - 2.0 * v * cb;
    if (!(den > 0)) continue;
    const double s1 = std::sqrt(b2 / den), s2 = u * s1, s3 = v * s1;
    // The third distance equation holds by construction; reject numerical junk.
    const double e1 = s2 * s2 + s3 * s3 - 2.0 * s2 * s3 * ca - a2;
    if (!(std::fabs(e1) <= 1e-6 * a2)) continue;
    const Eigen::Vector3d Q0 = s1 * f[0], Q1 = s2 * f[1], Q2 = s3 * f[2];
    const Eigen::Matrix3d FQ = detail::triangle_frame(Q0, Q1, Q2);
    const Eigen::Matrix3d M = FQ * FP.transpose();  // Q − Q0 = M·(P − P0)
    ExteriorOrientation<double> eo;
    eo.position = P[0] - M.transpose() * Q0;
    angles_from_rotation(M, eo.omega, eo.phi, eo.kappa);
    if (!eo.to_vector().allFinite()) continue;
    bool duplicate = false;
    for (int k = 0; k < count; ++k)
      duplicate = duplicate || (out[std::size_t(k)].position - eo.position).norm() <=
                                   1e-9 * (1.0 + eo.position.norm());
    if (!duplicate) out[std::size_t(count++)] = eo;
  }
  return count;
}

}  // namespace resection
