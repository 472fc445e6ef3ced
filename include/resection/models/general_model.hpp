#pragma once
/// \file models/general_model.hpp
/// The general resection model (ModelKind::general), for gauss_newton(): lens distortion,
/// self-calibration, per-point weight matrices, weighted ground points, priors and fixed
/// parameters (the plain collinearity model is models/plain_model.hpp).
///
/// Full parameter vector θ (31): X0 − gX, Y0 − gY, Z0 − gZ [m], ω, φ, κ [rad], then the
/// interior orientation f x0 y0 [mm], K1 K2 K3, P1 P2, B1 B2, and a camera model's fy/fx and
/// forward distortion k1 … k4, d1 … d3, p1 p2, s1 … s4 [1], FOV's ω [rad] (IopIndex); g is the
/// centroid of the ground points. The adjusted vector x holds the free entries of θ in that order
/// (ParameterLayout); the others stay at their start.
///
/// Observations and their weights (σ0 = 1):
///   photo point i:   F_i(θ, G_i) − (x, y)_i, P_i = weight_i·Σ_i⁻¹, F_i = (x0, y0) + u with
///                    u + Δ(u) = −f·(Qx, Qy)/Qz (distortion.hpp);
///   ground point i:  G_i − G_i,observed, P_Gi = diag(1/σX², 1/σY², 1/σZ²) for the coordinates
///                    with σ > 0 (the others are fixed: not parameters);
///   prior j:         θ_j − prior_j (angles wrapped into (−π, π]), weight 1/σ_j².
/// Each weighted ground point is a 3-parameter block eliminated from the normal equations by
/// the Schur complement (Gauss–Markov with observed unknowns):
///   N_GG = J_Gᵀ P J_G + P_G,  N_Gx = J_Gᵀ P J_x,  b_G = J_Gᵀ P r + P_G (G − G_obs)
///   N_xx ← N_xx + J_xᵀ P J_x − N_Gxᵀ N_GG⁻¹ N_Gx,  b_x ← b_x + J_xᵀ P r − N_Gxᵀ N_GG⁻¹ b_G
/// and after the step dx of the reduced system dG = −N_GG⁻¹ (b_G + N_Gx dx). The cofactors of a
/// ground point are Q_GG = N_GG⁻¹ + K Q_xx Kᵀ and Q_Gx = −K Q_xx with K = N_GG⁻¹ N_Gx; the cost
/// stays linear in the number of points.

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "../collinearity.hpp"
#include "../detail/small_products.hpp"
#include "../distortion.hpp"
#include "../observations.hpp"
#include "../orientation.hpp"

namespace resection {

namespace detail {

/// Which entries of θ are adjusted, and where they are in x.
struct ParameterLayout {
  std::array<int, kNumTheta> position{};  ///< θ index → x index, or −1 (held)
  std::vector<int> theta;                 ///< x index → θ index
  int size() const { return int(theta.size()); }
};

template <typename Scalar>
ParameterLayout parameter_layout(const Problem<Scalar>& problem) {
  ParameterLayout l;
  for (int k = 0; k < kNumTheta; ++k) {
    const bool free =
        k < kNumEop ? !problem.fixed[std::size_t(k)] : problem.estimate[std::size_t(k - kNumEop)];
    l.position[std::size_t(k)] = free ? int(l.theta.size()) : -1;
    if (free) l.theta.push_back(k);
  }
  return l;
}

/// The general resection model for gauss_newton() (parameter count Eigen::Dynamic, at most
/// kNumTheta; the per-point matrices keep their entries inside them, no heap allocation).
template <typename ScalarT>
class GeneralModel {
 public:
  using Scalar = ScalarT;
  static constexpr int kNumParams = Eigen::Dynamic;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  /// ∂F/∂θ of one photo point (2×31).
  using Jacobian = Eigen::Matrix<Scalar, 2, kNumTheta>;
  /// ∂F/∂x, the columns of the adjusted parameters (2×u).
  using Row2 = Eigen::Matrix<Scalar, 2, Eigen::Dynamic, 0, 2, kNumTheta>;
  /// 3×u (a ground point's coupling to the adjusted parameters).
  using Row3 = Eigen::Matrix<Scalar, 3, Eigen::Dynamic, 0, 3, kNumTheta>;
  /// u×u and u (a reduced block of the normal equations).
  using Square = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, kNumTheta, kNumTheta>;
  using Column = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, kNumTheta, 1>;

  /// theta0: the start (position reduced to `centroid`); ground_tolerance [m]: step_local()
  /// reports convergence when every ground correction is within it.
  GeneralModel(const Problem<Scalar>& problem, const Vector3<Scalar>& centroid,
               const VectorTheta<Scalar>& theta0, Scalar ground_tolerance)
      : problem_(problem),
        points_(points_of(problem)),
        centroid_(centroid),
        layout_(parameter_layout(problem)),
        theta0_(theta0),
        ground_tolerance_(ground_tolerance) {
    for (int k = kAspect; k < kNumIop; ++k)
      coefficients_ = coefficients_ || problem.estimate[std::size_t(k)];
    local_.assign(points_.size(), -1);
    for (std::size_t i = 0; i < points_.size(); ++i) {
      if (ground_fixed(problem, points_, i)) continue;
      local_[i] = int(ground_.size());
      ground_.push_back(points_.ground[i] - centroid);
    }
    eliminated_.resize(ground_.size());
  }

  int num_params() const { return layout_.size(); }
  const ParameterLayout& layout() const { return layout_; }

  /// x of the start.
  Vector initial() const {
    Vector x(layout_.size());
    for (int j = 0; j < layout_.size(); ++j) x(j) = theta0_(layout_.theta[std::size_t(j)]);
    return x;
  }

  /// θ with the entries of x in their places.
  VectorTheta<Scalar> theta(const Vector& x) const {
    VectorTheta<Scalar> t = theta0_;
    for (int j = 0; j < layout_.size(); ++j) t(layout_.theta[std::size_t(j)]) = x(j);
    return t;
  }

  /// The current (reduced) ground point of point i: adjusted when weighted, else observed.
  Vector3<Scalar> ground(std::size_t i) const {
    return local_[i] < 0 ? Vector3<Scalar>(points_.ground[i] - centroid_)
                         : ground_[std::size_t(local_[i])];
  }
  /// Sets the current adjusted ground point of a weighted point i (reduced) [m].
  void set_ground(std::size_t i, const Vector3<Scalar>& G) {
    if (local_[i] >= 0) ground_[std::size_t(local_[i])] = G;
  }
  bool weighted_ground(std::size_t i) const { return local_[i] >= 0; }

  /// F_i = (x, y) [mm] of ground point G (reduced) under θ, with the kind of forward distortion
  /// of `base` (if any; the values are θ's); J = ∂F/∂θ (2×31) when not null, and Qz [m] in
  /// *depth. False when the projection or the distortion fails. With ∂u/∂p (distortion.hpp) and
  /// p the pin-hole point,
  ///   J = [∂u/∂p·∂p/∂(X0 … κ), ∂u/∂p·p/f, e_x, e_y, −∂u/∂p·∂Δ/∂(K1 … B2), 0];
  /// under a forward distortion u = f·(distortion of p/f), so ∂u/∂f = u/f, the K1 … B2 columns
  /// are 0 and the last 15 are ∂u/∂(fy/fx, k1 … s4, ω) (distort_forward(); left 0 without
  /// `coefficient_columns`, when none of them is adjusted).
  static bool project(const InteriorOrientation<Scalar>& base, const VectorTheta<Scalar>& t,
                      const Vector3<Scalar>& G, Vector2<Scalar>& F, Jacobian* J = nullptr,
                      Scalar* depth = nullptr, bool coefficient_columns = true) {
    const InteriorOrientation<Scalar> io = base.with_vector(t.template tail<kNumIop>());
    InteriorOrientation<Scalar> pinhole;
    pinhole.f = io.f;
    const Collinearity<Scalar> cam(
        ExteriorOrientation<Scalar>::from_vector(t.template head<kNumEop>()), pinhole);
    Matrix26<Scalar> Je;
    const Vector2<Scalar> p = cam.project(G, Je, depth);  // ideal, reduced [mm]
    Vector2<Scalar> u = p;
    Matrix2<Scalar> du_dp = Matrix2<Scalar>::Identity();
    Eigen::Matrix<Scalar, 2, kNumForwardIop> du_dc;
    const bool forward = io.forward_distortion.enabled;
    bool ok = p.allFinite();
    if (forward)
      ok = distort_forward(io, p, u, &du_dp,
                           J != nullptr && coefficient_columns ? &du_dc : nullptr) &&
           ok;
    else if (io.distorted())
      ok = distort(io, p, u, &du_dp) && ok;
    F << io.x0 + u(0), io.y0 + u(1);
    if (J == nullptr) return ok && F.allFinite();
    if (forward) {
      Eigen::Matrix<Scalar, 2, 6> Jd;
      multiply(du_dp, Je, Jd);
      J->template leftCols<6>() = Jd;
      J->col(kNumEop + kF) = u / io.f;
      J->template middleCols<7>(kNumEop + kK1).setZero();
      if (coefficient_columns)
        J->template rightCols<kNumForwardIop>() = du_dc;
      else
        J->template rightCols<kNumForwardIop>().setZero();
    } else {
      Eigen::Matrix<Scalar, 2, 14> pinhole_side, distorted_side;  // before and after ∂u/∂p
      pinhole_side << Je, p / io.f, -distortion_dk(u);
      multiply(du_dp, pinhole_side, distorted_side);
      J->template leftCols<7>() = distorted_side.template leftCols<7>();
      J->template middleCols<7>(kNumEop + kK1) = distorted_side.template rightCols<7>();
      J->template rightCols<kNumForwardIop>().setZero();
    }
    J->col(kNumEop + kPpx) << Scalar(1), Scalar(0);
    J->col(kNumEop + kPpy) << Scalar(0), Scalar(1);
    return ok && J->allFinite() && F.allFinite();
  }

  /// One point's linearisation at θ: the design blocks of the adjusted parameters and of its
  /// ground point, the residual and the weight.
  struct PointBlock {
    Row2 Jx;                                       ///< ∂F/∂x (2×u)
    Eigen::Matrix<Scalar, 2, 3> Jg;                ///< ∂F/∂G (2×3), fixed coordinates zeroed
    Vector2<Scalar> r = Vector2<Scalar>::Zero();   ///< F − observed [mm]
    Matrix2<Scalar> P = Matrix2<Scalar>::Zero();   ///< weight·Σ⁻¹
    Vector3<Scalar> pg = Vector3<Scalar>::Zero();  ///< diag of P_G (0: fixed coordinate)
    Vector3<Scalar> rg = Vector3<Scalar>::Zero();  ///< G − G_observed [m]
    Scalar depth = Scalar(0);                      ///< Qz [m]
    bool ok = false;
  };

  PointBlock block(const VectorTheta<Scalar>& t, std::size_t i) const {
    PointBlock b;
    Jacobian J;
    Vector2<Scalar> F;
    const Vector3<Scalar> G = ground(i);
    b.ok = project(problem_.interior, t, G, F, &J, &b.depth, coefficients_);
    b.r = F - points_.image[i];
    b.P = image_covariance(problem_, points_, i).inverse() * points_.weight(i);
    b.Jx.resize(2, layout_.size());
    for (int j = 0; j < layout_.size(); ++j) b.Jx.col(j) = J.col(layout_.theta[std::size_t(j)]);
    b.Jg = -J.template leftCols<3>();
    if (local_[i] >= 0) {
      const Vector3<Scalar> s = ground_sigma(problem_, points_, i);
      for (int c = 0; c < 3; ++c) {
        if (s(c) > Scalar(0)) {
          b.pg(c) = Scalar(1) / (s(c) * s(c));
          b.rg(c) = G(c) - (points_.ground(i, c) - centroid_(c));
        } else {
          b.Jg.col(c).setZero();
        }
      }
    }
    return b;
  }

  /// A weighted ground point eliminated by the Schur complement: N_GG⁻¹, N_Gx = J_Gᵀ·P·J_x,
  /// K = N_GG⁻¹·N_Gx and k = N_GG⁻¹·b_G, b_G = J_Gᵀ·P·r + P_G·(G − G_obs) (a fixed coordinate
  /// gets N_GG = 1 on its diagonal and no coupling: its correction is 0).
  struct Eliminated {
    Matrix3<Scalar> Ngg_inv = Matrix3<Scalar>::Identity();
    Row3 Ngx, K;
    Vector3<Scalar> k = Vector3<Scalar>::Zero();
  };

  static Eliminated eliminate(const PointBlock& b) {
    Eliminated e;
    Eigen::Matrix<Scalar, 3, 2> JgtP;
    multiply(b.Jg.transpose(), b.P, JgtP);
    Matrix3<Scalar> Ngg;
    multiply(JgtP, b.Jg, Ngg);
    for (int c = 0; c < 3; ++c) Ngg(c, c) += b.pg(c) > Scalar(0) ? b.pg(c) : Scalar(1);
    e.Ngg_inv = inverse3(Ngg);
    multiply(JgtP, b.Jx, e.Ngx);
    multiply(e.Ngg_inv, e.Ngx, e.K);
    Vector3<Scalar> bG;
    multiply(JgtP, b.r, bG);
    bG += b.pg.cwiseProduct(b.rg);
    multiply(e.Ngg_inv, bG, e.k);
    return e;
  }

  /// Adds point i's reduced normal equations (its ground point eliminated) to acc:
  /// N += J_xᵀ·P·J_x − N_Gxᵀ·K, g += J_xᵀ·P·r − N_Gxᵀ·k, vᵀPv += rᵀPr + (G − G_obs)ᵀP_G(G − G_obs).
  template <class Acc>
  void add_eliminated(const PointBlock& b, const Eliminated& e, Acc& acc) const {
    Eigen::Matrix<Scalar, Eigen::Dynamic, 2, 0, kNumTheta, 2> JtP;
    multiply(b.Jx.transpose(), b.P, JtP);
    Square N, NgxK;
    multiply(JtP, b.Jx, N);
    multiply(e.Ngx.transpose(), e.K, NgxK);
    N -= NgxK;
    Column g, Ngxk;
    multiply(JtP, b.r, g);
    multiply(e.Ngx.transpose(), e.k, Ngxk);
    g -= Ngxk;
    Vector2<Scalar> Pr;
    multiply(b.P, b.r, Pr);
    acc.add_normal(N, g, b.r.dot(Pr) + b.rg.dot(b.pg.cwiseProduct(b.rg)));
  }

  template <class Acc>
  Eigen::Index linearize(const Vector& x, Acc& acc) const {
    const VectorTheta<Scalar> t = theta(x);
    for (std::size_t i = 0; i < points_.size(); ++i) {
      const PointBlock b = block(t, i);
      if (!b.ok) return Eigen::Index(i);
      if (local_[i] < 0) {
        acc.add(b.Jx, b.r, b.P);
        continue;
      }
      Eliminated& e = eliminated_[std::size_t(local_[i])];
      e = eliminate(b);
      add_eliminated(b, e, acc);
    }
    Eigen::Matrix<Scalar, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kNumTheta> row(1, layout_.size());
    for (int j = 0; j < kNumEop; ++j) {
      if (!has_prior(problem_, j)) continue;
      row.setZero();
      row(layout_.position[std::size_t(j)]) = Scalar(1);
      const Eigen::Matrix<Scalar, 1, 1> e(prior_residual(t, j));
      const Eigen::Matrix<Scalar, 1, 1> w(Scalar(1) /
                                          (problem_.prior_sigma(j) * problem_.prior_sigma(j)));
      acc.add_diagonal(row, e, w);
    }
    return -1;
  }

  /// θ_j − prior_j [m or rad] (the prior's position reduced to the centroid; angles wrapped).
  Scalar prior_residual(const VectorTheta<Scalar>& t, int j) const {
    if (j < 3) return t(j) - (problem_.prior(j) - centroid_(j));
    return wrap_angle(t(j) - problem_.prior(j));
  }

  /// vᵀPv at x (photo points, ground pseudo-observations, priors); records the photo residuals
  /// (see record_residuals()) and the first point with Qz ≥ 0.
  Scalar vtpv(const Vector& x) const {
    const VectorTheta<Scalar> t = theta(x);
    std::vector<Vector2<Scalar>>* out = residuals_;
    if (out != nullptr) out->resize(points_.size());
    first_behind_ = -1;
    Scalar sum(0);
    Vector2<Scalar> F;
    for (std::size_t i = 0; i < points_.size(); ++i) {
      Scalar depth(0);
      const Vector3<Scalar> G = ground(i);
      if (!project(problem_.interior, t, G, F, nullptr, &depth))
        return std::numeric_limits<Scalar>::quiet_NaN();
      const Vector2<Scalar> v = F - points_.image[i];
      Vector2<Scalar> Wv;  // Σ⁻¹·v
      multiply(Matrix2<Scalar>(image_covariance(problem_, points_, i).inverse()), v, Wv);
      sum += points_.weight(i) * v.dot(Wv);
      if (local_[i] >= 0) {
        const Vector3<Scalar> s = ground_sigma(problem_, points_, i);
        for (int c = 0; c < 3; ++c)
          if (s(c) > Scalar(0)) {
            const Scalar e = G(c) - (points_.ground(i, c) - centroid_(c));
            sum += e * e / (s(c) * s(c));
          }
      }
      if (!(depth < Scalar(0)) && first_behind_ < 0) first_behind_ = std::ptrdiff_t(i);
      if (out != nullptr) (*out)[i] = v;
    }
    for (int j = 0; j < kNumEop; ++j)
      if (has_prior(problem_, j)) {
        const Scalar e = prior_residual(t, j);
        sum += e * e / (problem_.prior_sigma(j) * problem_.prior_sigma(j));
      }
    return sum;
  }

  /// Back-substitution after x ← x + dx: dG = −(k + K·dx) for every weighted ground point.
  bool step_local(const Vector& dx) const {
    bool small = true;
    using std::abs;
    for (std::size_t m = 0; m < ground_.size(); ++m) {
      Vector3<Scalar> Kdx;
      multiply(eliminated_[m].K, dx, Kdx);
      const Vector3<Scalar> dG = -(eliminated_[m].k + Kdx);
      ground_[m] += dG;
      small = small && dG.cwiseAbs().maxCoeff() <= ground_tolerance_;
    }
    return small;
  }

  /// N_GG⁻¹ and K of weighted point i from the last linearize() (for its cofactors).
  const Matrix3<Scalar>& Ngg_inv(std::size_t i) const {
    return eliminated_[std::size_t(local_[i])].Ngg_inv;
  }
  const Row3& K(std::size_t i) const { return eliminated_[std::size_t(local_[i])].K; }

  void record_residuals(std::vector<Vector2<Scalar>>* out) { residuals_ = out; }
  std::ptrdiff_t first_behind() const { return first_behind_; }
  std::ptrdiff_t first_non_finite(const Vector& x) const {
    const VectorTheta<Scalar> t = theta(x);
    for (std::size_t i = 0; i < points_.size(); ++i)
      if (!block(t, i).ok) return std::ptrdiff_t(i);
    return -1;
  }

 private:
  const Problem<Scalar>& problem_;
  PointArrays<Scalar> points_;  // points_of(problem_)
  Vector3<Scalar> centroid_;
  ParameterLayout layout_;
  VectorTheta<Scalar> theta0_;
  Scalar ground_tolerance_;
  bool coefficients_ = false;  // a forward distortion's fy/fx or coefficient adjusted
  std::vector<int> local_;     // point → index of its ground block, or −1 (fixed)
  mutable std::vector<Vector3<Scalar>> ground_;  // adjusted ground points (reduced)
  mutable std::vector<Eliminated> eliminated_;   // of the last linearize(), per ground block
  std::vector<Vector2<Scalar>>* residuals_ = nullptr;
  mutable std::ptrdiff_t first_behind_ = -1;
};

/// Per point, what quality control needs at the estimate: the reduced design block
/// B = J_x − J_G·K (the effect of the adjusted parameters once the ground point is eliminated),
/// the ground term J_G·N_GG⁻¹·J_Gᵀ of A·Q·Aᵀ, Σ (weight applied) and P:
///   Qvv_i = Σ_i − B·Q_xx·Bᵀ − J_G·N_GG⁻¹·J_Gᵀ.
template <typename Scalar>
struct PointDesign {
  typename GeneralModel<Scalar>::Row2 B;
  Matrix2<Scalar> ground_term = Matrix2<Scalar>::Zero();
  Matrix2<Scalar> Sigma = Matrix2<Scalar>::Identity();
  Matrix2<Scalar> P = Matrix2<Scalar>::Identity();
};

template <typename Scalar>
PointDesign<Scalar> point_design(const GeneralModel<Scalar>& model, const VectorTheta<Scalar>& t,
                                 std::size_t i) {
  const auto b = model.block(t, i);
  PointDesign<Scalar> d;
  d.P = b.P;
  d.Sigma = b.P.inverse();
  d.B = b.Jx;
  if (model.weighted_ground(i)) {
    const auto e = GeneralModel<Scalar>::eliminate(b);
    typename GeneralModel<Scalar>::Row2 JgK;
    multiply(b.Jg, e.K, JgK);
    d.B -= JgK;
    Eigen::Matrix<Scalar, 2, 3> JgN;
    multiply(b.Jg, e.Ngg_inv, JgN);
    multiply(JgN, b.Jg.transpose(), d.ground_term);
  }
  return d;
}

}  // namespace detail
}  // namespace resection
