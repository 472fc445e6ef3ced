#pragma once
/// \file statistics.hpp
/// The distributions the quality control needs, written out with no dependency beyond <cmath>:
/// the standard normal, χ² and Student t distributions (CDFs and quantiles), Pope's τ
/// critical value and Baarda's non-centrality δ0.
///
/// - Φ(x) = ½·erfc(−x/√2); its quantile by Halley's iteration on Φ(x) − p from the rational
///   approximation of Abramowitz & Stegun 26.2.23.
/// - χ²(ν) CDF = P(ν/2, x/2), the regularised lower incomplete gamma function, by its series for
///   x < a + 1 and by the Lentz continued fraction of Q otherwise (Abramowitz & Stegun 6.5.29,
///   6.5.31); its quantile by Newton's iteration safeguarded by bisection, from the
///   Wilson–Hilferty approximation.
/// - Student t(ν) CDF from the regularised incomplete beta function I_x(a, b) (continued fraction,
///   A&S 26.5.8); its quantile by bisection and Newton.
/// - Pope (1976): τ_crit(r, α) = t·√r / √(r − 1 + t²) with t = t_{r−1}(1 − α/2).
/// - Baarda (1968): δ0 = z(1 − α0/2) + z(β), so δ0(0.001, 0.80) = 3.2905 + 0.8416 = 4.1321.
/// All in double precision; arguments outside the domain give NaN.

#include <cmath>
#include <limits>

namespace resection::stats {

/// Standard normal CDF Φ(x).
inline double normal_cdf(double x) {
  return 0.5 * std::erfc(-x / std::sqrt(2.0));
}

/// Standard normal quantile: x with Φ(x) = p, 0 < p < 1.
inline double normal_quantile(double p) {
  if (!(p > 0.0 && p < 1.0)) return std::numeric_limits<double>::quiet_NaN();
  // Work in the tail nearer p for accuracy: Φ(x) = p or 1 − Φ(−x) = p.
  const bool upper = p > 0.5;
  const double q = upper ? 1.0 - p : p;  // q ≤ 0.5, target Φ(x) = q with x ≤ 0
  // Start: Abramowitz & Stegun 26.2.23 (|error| < 4.5e-4), then Halley to full precision.
  const double t0 = std::sqrt(-2.0 * std::log(q));
  double x = -(t0 - (2.515517 + 0.802853 * t0 + 0.010328 * t0 * t0) /
                        (1.0 + 1.432788 * t0 + 0.189269 * t0 * t0 + 0.001308 * t0 * t0 * t0));
  const double inv_sqrt_2pi = 0.3989422804014327;
  for (int i = 0; i < 50; ++i) {
    const double f = normal_cdf(x) - q;
    const double d = inv_sqrt_2pi * std::exp(-0.5 * x * x);  // φ(x)
    if (d <= 0) break;
    const double t = f / d;
    const double step = t / (1.0 + 0.5 * x * t);  // Halley: φ'/φ = −x
    x -= step;
    if (std::fabs(step) <= 1e-15 * (1.0 + std::fabs(x))) break;
  }
  return upper ? -x : x;
}

namespace detail {

/// Regularised lower incomplete gamma P(a, x), a > 0, x ≥ 0.
inline double gamma_p(double a, double x) {
  if (!(a > 0.0) || !(x >= 0.0)) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return 0.0;
  const double log_prefix = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {  // series: P = e^(−x) x^a / Γ(a+1) · Σ x^n / ((a+1)…(a+n))
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 10000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::fabs(term) < std::fabs(sum) * 1e-16) break;
    }
    return sum * std::exp(log_prefix);
  }
  // Continued fraction for Q = 1 − P (modified Lentz).
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 10000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::fabs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1.0) < 1e-16) break;
  }
  return 1.0 - std::exp(log_prefix) * h;
}

/// Continued fraction of the incomplete beta function (A&S 26.5.8, modified Lentz).
inline double beta_cf(double a, double b, double x) {
  const double tiny = 1e-300;
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0, d = 1.0 - qab * x / qap;
  if (std::fabs(d) < tiny) d = tiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m < 10000; ++m) {
    const int m2 = 2 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1.0) < 1e-16) break;
  }
  return h;
}

/// Regularised incomplete beta function I_x(a, b), a, b > 0, 0 ≤ x ≤ 1.
inline double beta_inc(double a, double b, double x) {
  if (!(a > 0.0) || !(b > 0.0) || !(x >= 0.0 && x <= 1.0))
    return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0 || x == 1.0) return x;
  const double log_front =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  if (x < (a + 1.0) / (a + b + 2.0)) return std::exp(log_front) * beta_cf(a, b, x) / a;
  return 1.0 - std::exp(log_front) * beta_cf(b, a, 1.0 - x) / b;
}

}  // namespace detail

/// χ² CDF with ν > 0 degrees of freedom.
inline double chi2_cdf(double x, double dof) {
  if (x <= 0.0) return x == 0.0 || x < 0.0 ? 0.0 : std::numeric_limits<double>::quiet_NaN();
  return detail::gamma_p(0.5 * dof, 0.5 * x);
}

/// χ² quantile: x with chi2_cdf(x, ν) = p, 0 < p < 1, ν > 0.
inline double chi2_quantile(double p, double dof) {
  if (!(p > 0.0 && p < 1.0) || !(dof > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  // Wilson–Hilferty start, clamped to a bracket [lo, hi] that we then keep.
  const double z = normal_quantile(p), k = 2.0 / (9.0 * dof);
  double x = dof * std::pow(std::fmax(1.0 - k + z * std::sqrt(k), 1e-3), 3.0);
  double lo = 0.0, hi = std::fmax(2.0 * x, dof + 50.0 * std::sqrt(2.0 * dof) + 100.0);
  while (chi2_cdf(hi, dof) < p) hi *= 2.0;
  const double a = 0.5 * dof;
  for (int i = 0; i < 200; ++i) {
    const double f = chi2_cdf(x, dof) - p;
    if (f > 0)
      hi = x;
    else
      lo = x;
    // pdf = x^(a−1) e^(−x/2) / (2^a Γ(a))
    const double pdf =
        std::exp((a - 1.0) * std::log(x) - 0.5 * x - a * std::log(2.0) - std::lgamma(a));
    double next = pdf > 0 ? x - f / pdf : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::fabs(next - x) <= 1e-14 * x) return next;
    x = next;
  }
  return x;
}

/// Student t CDF with ν > 0 degrees of freedom.
inline double student_t_cdf(double t, double dof) {
  const double tail = 0.5 * detail::beta_inc(0.5 * dof, 0.5, dof / (dof + t * t));
  return t >= 0 ? 1.0 - tail : tail;
}

/// Student t quantile: t with student_t_cdf(t, ν) = p.
inline double student_t_quantile(double p, double dof) {
  if (!(p > 0.0 && p < 1.0) || !(dof > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  if (p == 0.5) return 0.0;
  if (p < 0.5) return -student_t_quantile(1.0 - p, dof);
  double lo = 0.0, hi = 1.0;
  while (student_t_cdf(hi, dof) < p) hi *= 2.0;
  for (int i = 0; i < 300 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (student_t_cdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

/// Pope's τ critical value for redundancy r ≥ 2 at the two-sided level α.
inline double tau_critical(int redundancy, double alpha) {
  if (redundancy < 2) return std::numeric_limits<double>::quiet_NaN();
  const double r = redundancy;
  const double t = student_t_quantile(1.0 - 0.5 * alpha, r - 1.0);
  return t * std::sqrt(r) / std::sqrt(r - 1.0 + t * t);
}

/// Baarda's non-centrality δ0 = z(1 − α0/2) + z(β) of the w-test (two-sided level α0, power β).
inline double baarda_delta0(double alpha0, double beta) {
  return normal_quantile(1.0 - 0.5 * alpha0) + normal_quantile(beta);
}

}  // namespace resection::stats
