#pragma once
/// \file p3p.hpp
/// The minimal solver: the exterior orientation from three control points (P3P), after
/// Grunert (1841) in the formulation reviewed by Haralick, Lee, Ottenberg & Nölle, "Review and
/// analysis of solutions of the three point perspective pose estimation problem", IJCV 13 (1994).
///
/// With unit bearings f_k of the three photo points in the image frame (f ∝ (x − x0, y − y0, −f),
/// the sign of f of this library: a point in front has Qz < 0), the distances s_k from the
/// projection centre satisfy s_j² + s_k² − 2·s_j·s_k·cos θ_jk = |P_j − P_k|². With u = s2/s1, v =
/// s3/s1, eliminating s1 gives u = N(v)/D(v), N = b²(1 − v²) + (a² − c²)(1 + v² − 2v·cos β), D =
/// 2b²(cos γ − v·cos α), and a quartic in v, b²N² − 2b²·cos γ·N·D + (b² − c²(1 + v² − 2v·cos β))·D²
/// = 0, whose coefficients are formed here by polynomial products (no transcribed formulas). Each
/// real root v > 0 with u > 0 gives s1 = b/√(1 + v² − 2v·cos β), the three points in the image
/// frame Q_k = s_k·f_k, and the rotation and centre from the two triangles (Q_k = M·(P_k − C)). The
/// quartic is solved by Ferrari's method (resolvent cubic by Cardano/Viète), each root polished by
/// Newton's iteration.

#include <Eigen/Core>
#include <array>

#include "collinearity.hpp"
#include "config.hpp"
#include "orientation.hpp"
#include "rotation.hpp"

namespace resection {

namespace detail {
/// Real roots of c[4]·x⁴ + c[3]·x³ + c[2]·x² + c[1]·x + c[0] (c[4] ≠ 0) into roots; returns the
/// count (0–4; a double root may appear twice).
RESECTION_INLINE int solve_quartic(const double c[5], double roots[4]);
}  // namespace detail

/// Unit bearing in the image frame of photo coordinates (x, y) [mm]: ∝ (x − x0, y − y0, −f).
template <typename Scalar>
Vector3<Scalar> bearing(const InteriorOrientation<Scalar>& io, const Vector2<Scalar>& xy);

/// P3P: the up to four exterior orientations that image the ground points P[k] [m] along the
/// unit bearings f[k] (image frame). Returns their count; each has every point in front.
/// Scalar: float or double (the quartic is solved in double).
template <typename Scalar>
int p3p(const std::array<Vector3<Scalar>, 3>& f, const std::array<Vector3<Scalar>, 3>& P,
        std::array<ExteriorOrientation<Scalar>, 4>& out);

#ifdef RESECTION_PRECOMPILED
extern template Vector3<double> bearing<double>(const InteriorOrientation<double>&,
                                                const Vector2<double>&);
extern template int p3p<double>(const std::array<Vector3<double>, 3>&,
                                const std::array<Vector3<double>, 3>&,
                                std::array<ExteriorOrientation<double>, 4>&);
#endif

}  // namespace resection

#ifndef RESECTION_PRECOMPILED
#include "impl/p3p_inl.hpp"
#endif
