#pragma once
/// \file forward_distortion.hpp
/// The distortion of computer vision (OpenCV, COLMAP): applied *forward*, from the ideal
/// normalised point of a ray to the distorted one, before the focal lengths and the principal
/// point make pixels of it. The photogrammetric distortion of distortion.hpp is the opposite, a
/// correction added to the observed point; camera_models.hpp writes every camera model of
/// COLMAP and OpenCV as one ForwardDistortion.
///
/// Camera frame of computer vision: x right, y down, z forward; the normalised ideal point of
/// (Xc, Yc, Zc) is (a, b) = (Xc/Zc, Yc/Zc). Fisheye models first map it to the angle of the ray,
///   (a, b) ← (a, b)·θ/ρ,  ρ = √(a² + b²), θ = atan ρ  (equidistant: the radius becomes θ),
/// and COLMAP's FOV model (Devernay and Faugeras 2001, the field of view ω [rad]) maps it by
///   (a, b) ← (a, b)·atan(2ρ·tan(ω/2))/(ω·ρ),
/// then, with r² = a² + b² of that point,
///   R  = (1 + k1 r² + k2 r⁴ + k3 r⁶ + k4 r⁸) / (1 + d1 r² + d2 r⁴ + d3 r⁶)
///   a' = a·R + 2 p1 a b + p2 (r² + 2a²) + s1 r² + s2 r⁴
///   b' = b·R + p1 (r² + 2b²) + 2 p2 a b + s3 r² + s4 r⁴
/// OpenCV's rational model with its thin prism (cv::projectPoints: k1 k2 k3 in the numerator,
/// its k4 k5 k6 as d1 d2 d3 here, s1 … s4), COLMAP's fisheye polynomial (k1 … k4 of θ², θ⁴, θ⁶,
/// θ⁸) and each simpler model are this formula with some coefficients zero. Pixels then follow
/// as u = fx·a' + cx, v = fy·b' + cy (camera_models.hpp).

#include <Eigen/Core>
#include <cmath>
#include <limits>

namespace resection {

/// A forward distortion of normalised coordinates (see the file comment for the formula).
/// `enabled` false: none (the photogrammetric model, with distortion.hpp's correction).
template <typename Scalar = double>
struct ForwardDistortion {
  /// k1 k2 k3 k4: the numerator of R, coefficients of r², r⁴, r⁶, r⁸ [1].
  Eigen::Matrix<Scalar, 4, 1> radial = Eigen::Matrix<Scalar, 4, 1>::Zero();
  /// s1 s2 s3 s4: thin prism, a' += s1 r² + s2 r⁴, b' += s3 r² + s4 r⁴ [1].
  Eigen::Matrix<Scalar, 4, 1> prism = Eigen::Matrix<Scalar, 4, 1>::Zero();
  /// fy/fx, the ratio of the focal lengths in pixels [1] (the photogrammetric f is fx).
  Scalar aspect = Scalar(1);
  /// p1 p2: tangential (decentering) distortion [1].
  Eigen::Matrix<Scalar, 2, 1> tangential = Eigen::Matrix<Scalar, 2, 1>::Zero();
  /// d1 d2 d3: the denominator of R (OpenCV's k4 k5 k6), of r², r⁴, r⁶ [1].
  Eigen::Matrix<Scalar, 3, 1> rational = Eigen::Matrix<Scalar, 3, 1>::Zero();
  bool enabled = false;  ///< a camera model of computer vision (camera_models.hpp)
  bool fisheye = false;  ///< the equidistant angle θ = atan ρ replaces the radius first
  bool fov = false;      ///< the FOV mapping of ω replaces the radius first
  /// ω of the FOV model [rad], |ω| < π (0: no distortion, its limit).
  Scalar fov_omega = Scalar(0);
  /// The names its camera model gives fy/fx and the 14 coefficients, in the order of the
  /// parameter vector (orientation.hpp: kAspect …; "k" of SIMPLE_RADIAL, "k4" of FULL_OPENCV for
  /// d1, …; a null entry: one the model does not have); null: all of them, by the canonical
  /// names of this file (iop_names).
  const char* const* names = nullptr;

  /// Number of coefficients: k1 … k4, d1 … d3, p1 p2, s1 … s4, ω (that order everywhere).
  static constexpr int kNumCoefficients = 14;
  using CoefficientJacobian = Eigen::Matrix<Scalar, 2, kNumCoefficients>;

  /// All coefficients and the aspect finite, the aspect > 0, |ω| < π.
  bool valid() const {
    using std::abs;
    return radial.allFinite() && rational.allFinite() && tangential.allFinite() &&
           prism.allFinite() && aspect > Scalar(0) &&
           aspect < Scalar(std::numeric_limits<double>::infinity()) &&
           abs(fov_omega) < Scalar(3.141592653589793);
  }

  /// The distorted normalised point (a', b') of the ideal one (a, b); *J = ∂(a', b')/∂(a, b)
  /// and *Jc = ∂(a', b')/∂(k1 … k4, d1 … d3, p1, p2, s1 … s4, ω) when not null.
  Eigen::Matrix<Scalar, 2, 1> apply(const Eigen::Matrix<Scalar, 2, 1>& ab,
                                    Eigen::Matrix<Scalar, 2, 2>* J = nullptr,
                                    CoefficientJacobian* Jc = nullptr) const {
    Eigen::Matrix<Scalar, 2, 1> q = ab;
    Eigen::Matrix<Scalar, 2, 2> Jf = Eigen::Matrix<Scalar, 2, 2>::Identity();
    Eigen::Matrix<Scalar, 2, 1> dq_domega = Eigen::Matrix<Scalar, 2, 1>::Zero();
    const bool need_Jd = J != nullptr || (Jc != nullptr && fov);  // ∂(a', b')/∂q
    if (fisheye) q = to_angle(ab, J != nullptr ? &Jf : nullptr);
    if (fov) q = fov_map(ab, fov_omega, J != nullptr ? &Jf : nullptr, Jc ? &dq_domega : nullptr);
    const Scalar a = q(0), b = q(1);
    const Scalar r2 = a * a + b * b, r4 = r2 * r2;
    const Scalar num =
        Scalar(1) + r2 * (radial(0) + r2 * (radial(1) + r2 * (radial(2) + r2 * radial(3))));
    const Scalar den = Scalar(1) + r2 * (rational(0) + r2 * (rational(1) + r2 * rational(2)));
    const Scalar R = num / den;
    const Scalar p1 = tangential(0), p2 = tangential(1);
    Eigen::Matrix<Scalar, 2, 1> out(a * R + Scalar(2) * p1 * a * b + p2 * (r2 + Scalar(2) * a * a) +
                                        prism(0) * r2 + prism(1) * r4,
                                    b * R + p1 * (r2 + Scalar(2) * b * b) + Scalar(2) * p2 * a * b +
                                        prism(2) * r2 + prism(3) * r4);
    if (Jc != nullptr) coefficient_jacobian(a, b, r2, num, den, *Jc);
    if (!need_Jd) return out;
    // dR/d(r²) by the quotient rule; each term's derivative in a and b written out.
    const Scalar dnum =
        radial(0) +
        r2 * (Scalar(2) * radial(1) + r2 * (Scalar(3) * radial(2) + Scalar(4) * r2 * radial(3)));
    const Scalar dden = rational(0) + r2 * (Scalar(2) * rational(1) + Scalar(3) * r2 * rational(2));
    const Scalar dR = (dnum * den - num * dden) / (den * den);
    const Scalar sx = prism(0) + Scalar(2) * prism(1) * r2;  // d(s1 r² + s2 r⁴)/d(r²)
    const Scalar sy = prism(2) + Scalar(2) * prism(3) * r2;
    Eigen::Matrix<Scalar, 2, 2> Jd;
    Jd(0, 0) =
        R + Scalar(2) * a * a * dR + Scalar(2) * p1 * b + Scalar(6) * p2 * a + Scalar(2) * a * sx;
    Jd(0, 1) =
        Scalar(2) * a * b * dR + Scalar(2) * p1 * a + Scalar(2) * p2 * b + Scalar(2) * b * sx;
    Jd(1, 0) =
        Scalar(2) * a * b * dR + Scalar(2) * p1 * a + Scalar(2) * p2 * b + Scalar(2) * a * sy;
    Jd(1, 1) =
        R + Scalar(2) * b * b * dR + Scalar(6) * p1 * b + Scalar(2) * p2 * a + Scalar(2) * b * sy;
    if (Jc != nullptr) Jc->col(13) = Jd * dq_domega;
    if (J != nullptr) *J = Jd * Jf;
    return out;
  }

  /// Solves apply(ab) = distorted for the ideal normalised point ab (Newton from ab =
  /// distorted; at most max_iterations steps, stopping when a step is below 1e-14·(1 + |ab|)).
  /// False when it does not converge, when ab is not finite, or when the root lies beyond a
  /// fold of the model: where the symmetric part of J = ∂(a', b')/∂(a, b) is not positive
  /// definite (for a radial model its eigenvalues are R and d(rR)/dr: one of them ≤ 0 means a
  /// ray imaged inside out, or from the other side of the axis, which no lens does).
  bool remove(const Eigen::Matrix<Scalar, 2, 1>& distorted, Eigen::Matrix<Scalar, 2, 1>& ab,
              int max_iterations = 50) const {
    using std::abs;
    ab = distorted;
    Eigen::Matrix<Scalar, 2, 2> J;
    for (int k = 0; k < max_iterations; ++k) {
      const Eigen::Matrix<Scalar, 2, 1> e = apply(ab, &J) - distorted;
      const Scalar det = J(0, 0) * J(1, 1) - J(0, 1) * J(1, 0);
      if (!(abs(det) > Scalar(0))) return false;
      const Eigen::Matrix<Scalar, 2, 1> step((J(1, 1) * e(0) - J(0, 1) * e(1)) / det,
                                             (J(0, 0) * e(1) - J(1, 0) * e(0)) / det);
      ab -= step;
      if (abs(step(0)) + abs(step(1)) <= Scalar(1e-14) * (Scalar(1) + abs(ab(0)) + abs(ab(1)))) {
        apply(ab, &J);
        const Scalar s01 = (J(0, 1) + J(1, 0)) / Scalar(2);
        return ab.allFinite() && J(0, 0) > Scalar(0) && J(0, 0) * J(1, 1) - s01 * s01 > Scalar(0);
      }
    }
    return false;
  }

  /// Takes the kind of `o` (enabled, fisheye, fov, names), not its values.
  template <typename Other>
  void set_kind(const ForwardDistortion<Other>& o) {
    enabled = o.enabled;
    fisheye = o.fisheye;
    fov = o.fov;
    names = o.names;
  }

  /// The same distortion in another scalar type.
  template <typename Other>
  ForwardDistortion<Other> cast() const {
    ForwardDistortion<Other> o;
    o.set_kind(*this);
    o.radial = radial.template cast<Other>();
    o.rational = rational.template cast<Other>();
    o.tangential = tangential.template cast<Other>();
    o.prism = prism.template cast<Other>();
    o.aspect = Other(aspect);
    o.fov_omega = Other(fov_omega);
    return o;
  }

 private:
  /// ∂(a', b')/∂(coefficients) at the (angle-mapped) point (a, b): with R = num/den,
  ///   ∂/∂k_j = (a, b)·r^2j/den,  ∂/∂d_j = −(a, b)·R·r^2j/den,  ∂/∂p1 = (2ab, r² + 2b²),
  ///   ∂/∂p2 = (r² + 2a², 2ab),  ∂/∂s1 = (r², 0), ∂/∂s2 = (r⁴, 0), ∂/∂s3 = (0, r²), ∂/∂s4 = (0,
  ///   r⁴).
  static void coefficient_jacobian(const Scalar& a, const Scalar& b, const Scalar& r2,
                                   const Scalar& num, const Scalar& den, CoefficientJacobian& Jc) {
    const Scalar R = num / den;
    Scalar power = r2;  // r^2j
    for (int j = 0; j < 4; ++j) {
      Jc.col(j) << a * power / den, b * power / den;
      if (j < 3) Jc.col(4 + j) << -a * R * power / den, -b * R * power / den;
      power *= r2;
    }
    Jc.col(7) << Scalar(2) * a * b, r2 + Scalar(2) * b * b;
    Jc.col(8) << r2 + Scalar(2) * a * a, Scalar(2) * a * b;
    Jc.col(9) << r2, Scalar(0);
    Jc.col(10) << r2 * r2, Scalar(0);
    Jc.col(11) << Scalar(0), r2;
    Jc.col(12) << Scalar(0), r2 * r2;
    Jc.col(13).setZero();  // ω: by apply(), through the FOV mapping
  }

  /// G = atan(y)/y and H = G'(y)/y of y² = x, by their series in x below 1e-4 (G = 1 − x/3 +
  /// x²/5 − x³/7, H = −2/3 + 4x/5 − 6x²/7 + 8x³/9: truncation below 1e-16), which avoid the
  /// cancellation of the closed forms there (H = (1/(1 + x) − G)/x).
  static void atan_ratio(const Scalar& x, Scalar& G, Scalar& H) {
    using std::atan2;
    using std::sqrt;
    if (x < Scalar(1e-4)) {
      G = Scalar(1) - x * (Scalar(1) / Scalar(3) - x * (Scalar(1) / Scalar(5) - x / Scalar(7)));
      H = Scalar(-2) / Scalar(3) +
          x * (Scalar(4) / Scalar(5) - x * (Scalar(6) / Scalar(7) - x * Scalar(8) / Scalar(9)));
    } else {
      const Scalar y = sqrt(x);
      G = atan2(y, Scalar(1)) / y;
      H = (Scalar(1) / (Scalar(1) + x) - G) / x;
    }
  }

  /// (a, b)·θ/ρ with θ = atan ρ, and its Jacobian in *J: (θ/ρ)·I + h·(a, b)ᵀ(a, b), with θ/ρ and
  /// h = d(θ/ρ)/dρ / ρ by atan_ratio().
  static Eigen::Matrix<Scalar, 2, 1> to_angle(const Eigen::Matrix<Scalar, 2, 1>& ab,
                                              Eigen::Matrix<Scalar, 2, 2>* J) {
    Scalar g, h;
    atan_ratio(ab.squaredNorm(), g, h);
    if (J != nullptr) *J = g * Eigen::Matrix<Scalar, 2, 2>::Identity() + h * ab * ab.transpose();
    return g * ab;
  }

  /// The FOV mapping (a, b)·g, g = atan(2tρ)/(ωρ) = c·G(2tρ) with t = tan(ω/2), c = 2t/ω and
  /// G of atan_ratio(); *J = c·(G·I + 4t²·H·(a, b)ᵀ(a, b)), and *dq = (a, b)·∂g/∂ω with
  ///   ∂g/∂ω = c'·G + c·2tρ²·H·(1 + t²),  c' = ((1 + t²)ω − 2t)/ω²;
  /// for |ω| < 1e-3, c = 1 + ω²/12 + ω⁴/120 and c' = ω/6 + ω³/30 by their series (ω = 0: no
  /// distortion, the limit).
  static Eigen::Matrix<Scalar, 2, 1> fov_map(const Eigen::Matrix<Scalar, 2, 1>& ab,
                                             const Scalar& omega, Eigen::Matrix<Scalar, 2, 2>* J,
                                             Eigen::Matrix<Scalar, 2, 1>* dq) {
    using std::abs;
    using std::tan;
    const Scalar t = tan(omega / Scalar(2)), w2 = omega * omega;
    const bool small = abs(omega) < Scalar(1e-3);
    Scalar c, dc;  // c and c'
    if (small) {
      c = Scalar(1) + w2 * (Scalar(1) / Scalar(12) + w2 / Scalar(120));
      dc = omega * (Scalar(1) / Scalar(6) + w2 / Scalar(30));
    } else {
      c = Scalar(2) * t / omega;
      dc = ((Scalar(1) + t * t) * omega - Scalar(2) * t) / w2;
    }
    const Scalar x = ab.squaredNorm();  // ρ²
    Scalar G, H;
    atan_ratio(Scalar(4) * t * t * x, G, H);
    if (J != nullptr)
      *J = c * (G * Eigen::Matrix<Scalar, 2, 2>::Identity() +
                Scalar(4) * t * t * H * ab * ab.transpose());
    if (dq != nullptr) *dq = ab * (dc * G + c * Scalar(2) * t * x * H * (Scalar(1) + t * t));
    return c * G * ab;
  }
};

}  // namespace resection
