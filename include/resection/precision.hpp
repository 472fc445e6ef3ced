#pragma once
/// \file precision.hpp
/// The precision of a least-squares estimate from its normal matrix and its residuals.
///
/// With P = σ0²·Σll⁻¹ (σ0 = 1 a priori), n observations and u parameters:
///   redundancy     r = n − u
///   variance factor σ̂0² = vᵀPv / r                   (undefined, NaN, when r = 0)
///   a-posteriori covariance Σxx = σ̂0²·N⁻¹,  a-priori covariance Σxx⁰ = σ0²·N⁻¹
///   std devs √diag(Σ), correlations ρij = Qij/√(Qii·Qjj) with Q = N⁻¹ (the same for both).
/// Gemael, Ajustamento de Observações (1994), ch. 6; Ghilani & Wolf, Adjustment Computations.

#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "detail/not_computed.hpp"

namespace resection {

/// Variance factor, covariances, standard deviations and correlations of an estimate.
/// Every field is NaN until computed; σ̂0² and the a-posteriori quantities stay NaN when the
/// redundancy is 0. NumParams = Eigen::Dynamic with MaxParams fixed: matrices of up to MaxParams
/// rows kept inside the object (no heap allocation).
template <typename Scalar, int NumParams, int MaxParams = NumParams>
struct Precision {
  using Matrix = Eigen::Matrix<Scalar, NumParams, NumParams, 0, MaxParams, MaxParams>;
  using Vector = Eigen::Matrix<Scalar, NumParams, 1, 0, MaxParams, 1>;

  int redundancy = 0;                                                ///< r = n − u
  Scalar vtpv = std::numeric_limits<Scalar>::quiet_NaN();            ///< vᵀPv
  Scalar sigma0_squared = std::numeric_limits<Scalar>::quiet_NaN();  ///< σ̂0² = vᵀPv / r
  /// a posteriori σ̂0²·N⁻¹ (parameter units², e.g. m², m·rad, rad²)
  Matrix covariance = detail::not_computed<Matrix>();
  Matrix covariance_apriori = detail::not_computed<Matrix>();  ///< a priori σ0²·N⁻¹, σ0 = 1
  Matrix correlation = detail::not_computed<Matrix>();  ///< ρij = Qij/√(Qii·Qjj), Q = N⁻¹
  Vector std_dev = detail::not_computed<Vector>();      ///< √diag(σ̂0²·N⁻¹)
  Vector std_dev_apriori = detail::not_computed<Vector>();  ///< √diag(σ0²·N⁻¹)

  /// The same precision from another storage (e.g. the fixed-size one into a dynamic one).
  template <int OtherParams, int OtherMax>
  Precision& operator=(const Precision<Scalar, OtherParams, OtherMax>& other) {
    redundancy = other.redundancy;
    vtpv = other.vtpv;
    sigma0_squared = other.sigma0_squared;
    covariance = other.covariance;
    covariance_apriori = other.covariance_apriori;
    correlation = other.correlation;
    std_dev = other.std_dev;
    std_dev_apriori = other.std_dev_apriori;
    return *this;
  }
};

/// Fills every field of p from Q = N⁻¹, vᵀPv, the redundancy r = n − u and the a-priori σ0 (1).
template <typename Scalar, int NumParams>
void compute_precision(Precision<Scalar, NumParams>& p,
                       const Eigen::Matrix<Scalar, NumParams, NumParams>& Q, const Scalar& vtpv,
                       int redundancy, const Scalar& sigma0_apriori = Scalar(1)) {
  using std::sqrt;
  const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
  p.redundancy = redundancy;
  p.vtpv = vtpv;
  p.sigma0_squared = redundancy > 0 ? vtpv / Scalar(redundancy) : nan;
  p.covariance_apriori = sigma0_apriori * sigma0_apriori * Q;
  p.covariance = p.sigma0_squared * Q;
  p.std_dev_apriori = p.covariance_apriori.diagonal().cwiseSqrt();
  p.std_dev = p.covariance.diagonal().cwiseSqrt();
  const auto q_inv = Q.diagonal().cwiseSqrt().cwiseInverse().eval();  // 1/√Qii
  p.correlation = q_inv.asDiagonal() * Q * q_inv.asDiagonal();
}

/// The precision from Q = N⁻¹, vᵀPv, the redundancy r = n − u and the a-priori σ0 (1).
template <typename Scalar, int NumParams>
Precision<Scalar, NumParams> compute_precision(const Eigen::Matrix<Scalar, NumParams, NumParams>& Q,
                                               const Scalar& vtpv, int redundancy,
                                               const Scalar& sigma0_apriori = Scalar(1)) {
  Precision<Scalar, NumParams> p;
  compute_precision(p, Q, vtpv, redundancy, sigma0_apriori);
  return p;
}

}  // namespace resection
