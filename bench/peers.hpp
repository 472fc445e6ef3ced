#pragma once
// The peers a user would pick instead of resection, each fed the same problem (the ground points
// reduced to their centroid, as resection does internally), the same approximation and the same
// weights (σx = σy in every benchmark scene, so the unweighted OpenCV solve has the same
// minimum), and converted back to X0 Y0 Z0 ω φ κ. Built only when CMake finds them.
//
// OpenCV's camera frame: x right, y down, z forward. With M (object → image, this library's) the
// OpenCV rotation is R_cv = diag(1, −1, −1)·M, tvec = −R_cv·(C − g); the photo point (x, y) of
// the library's image frame is the OpenCV pixel (x, −y) with fx = fy = f, cx = x0, cy = −y0.

#include <Eigen/Core>
#include <memory>
#include <resection/collinearity.hpp>
#include <resection/observations.hpp>
#include <resection/p3p.hpp>
#include <resection/rotation.hpp>
#include <vector>

#include "reference.hpp"

#ifdef RESECTION_BENCH_OPENCV
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#endif
#ifdef RESECTION_BENCH_CERES
#include <ceres/ceres.h>
#include <ceres/tiny_solver.h>
#endif

namespace bench {

// One problem in the peers' terms, prepared before the timing.
struct PeerProblem {
  Eigen::Vector3d g = Eigen::Vector3d::Zero();  // centroid [m]
  std::vector<Eigen::Vector3d> ground;          // X − g [m]
  std::vector<Eigen::Vector2d> image;           // x, y [mm]
  double f = 0, x0 = 0, y0 = 0;
  double sx = 1, sy = 1;  // σ [mm]
#ifdef RESECTION_BENCH_OPENCV
  std::vector<cv::Point3d> cv_object;
  std::vector<cv::Point2d> cv_image;
#endif
};

inline PeerProblem prepare(const resection::Problem<double>& problem) {
  PeerProblem p;
  const resection::PointArrays<double> pts = resection::detail::points_of(problem);
  for (std::size_t i = 0; i < pts.size(); ++i) p.g += pts.ground[i];
  p.g /= double(pts.size());
  p.f = problem.interior.f;
  p.x0 = problem.interior.x0;
  p.y0 = problem.interior.y0;
  p.sx = problem.image_sigma(0);
  p.sy = problem.image_sigma(1);
  p.ground.reserve(pts.size());
  p.image.reserve(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3d ground = pts.ground[i];
    const Eigen::Vector2d image = pts.image[i];
    p.ground.push_back(ground - p.g);
    p.image.push_back(image);
#ifdef RESECTION_BENCH_OPENCV
    p.cv_object.emplace_back(ground.x() - p.g.x(), ground.y() - p.g.y(), ground.z() - p.g.z());
    p.cv_image.emplace_back(image.x(), -image.y());
#endif
  }
  return p;
}

inline Pose pose_from_M(const Eigen::Matrix3d& M, const Eigen::Vector3d& centre) {
  Pose out;
  out.centre = centre;
  resection::angles_from_rotation(M, out.angles(0), out.angles(1), out.angles(2));
  out.ok = out.centre.allFinite() && out.angles.allFinite();
  return out;
}

#ifdef RESECTION_BENCH_OPENCV
// cv::solvePnP, SOLVEPNP_ITERATIVE (Levenberg–Marquardt); from the approximation when given.
inline Pose solve_opencv(const PeerProblem& p,
                         const resection::ExteriorOrientation<double>* start) {
  const cv::Matx33d K(p.f, 0, p.x0, 0, p.f, -p.y0, 0, 0, 1);
  cv::Mat rvec, tvec;
  if (start != nullptr) {
    const Eigen::Matrix3d M = resection::rotation_matrix(start->omega, start->phi, start->kappa);
    const Eigen::Matrix3d R = Eigen::Vector3d(1, -1, -1).asDiagonal() * M;
    const Eigen::Vector3d t = -R * (start->position - p.g);
    cv::Matx33d Rcv;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) Rcv(i, j) = R(i, j);
    cv::Rodrigues(Rcv, rvec);
    tvec = (cv::Mat_<double>(3, 1) << t(0), t(1), t(2));
  }
  if (!cv::solvePnP(p.cv_object, p.cv_image, K, cv::noArray(), rvec, tvec, start != nullptr,
                    cv::SOLVEPNP_ITERATIVE))
    return {};
  cv::Matx33d Rcv;
  cv::Rodrigues(rvec, Rcv);
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = Rcv(i, j);
  const Eigen::Vector3d t(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  return pose_from_M(Eigen::Vector3d(1, -1, -1).asDiagonal() * R, -R.transpose() * t + p.g);
}
#endif

#ifdef RESECTION_BENCH_CERES
// The library's projection at the parameters x = (X0 − g, Y0 − g, Z0 − g [m], ω φ κ [rad]).
inline resection::Collinearity<double> camera_at(const PeerProblem& p, const double* x) {
  resection::InteriorOrientation<double> io;
  io.f = p.f;
  io.x0 = p.x0;
  io.y0 = p.y0;
  return resection::Collinearity<double>(
      resection::ExteriorOrientation<double>::from_vector(
          (resection::Vector6<double>() << x[0], x[1], x[2], x[3], x[4], x[5]).finished()),
      io);
}

// One point's weighted collinearity residuals ((x, y) − observed)/σ with the library's analytic
// Jacobian; parameters X0 − g, Y0 − g, Z0 − g [m], ω φ κ [rad].
class CollinearityCost final : public ceres::SizedCostFunction<2, 6> {
 public:
  CollinearityCost(const PeerProblem& p, std::size_t i) : p_(p), i_(i) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    resection::Matrix26<double> J;
    const Eigen::Vector2d F = camera_at(p_, parameters[0]).project(p_.ground[i_], J);
    residuals[0] = (F(0) - p_.image[i_](0)) / p_.sx;
    residuals[1] = (F(1) - p_.image[i_](1)) / p_.sy;
    if (jacobians != nullptr && jacobians[0] != nullptr)
      for (int j = 0; j < 6; ++j) {  // row-major 2×6
        jacobians[0][j] = J(0, j) / p_.sx;
        jacobians[0][6 + j] = J(1, j) / p_.sy;
      }
    return true;
  }

 private:
  const PeerProblem& p_;
  std::size_t i_;
};

// ceres::Solve, one residual block per point, DENSE_NORMAL_CHOLESKY, tight tolerances so that
// it reaches the minimum.
inline Pose solve_ceres(const PeerProblem& p, const resection::ExteriorOrientation<double>& start) {
  double x[6];
  resection::Vector6<double> s = start.to_vector();
  s.head<3>() -= p.g;
  for (int j = 0; j < 6; ++j) x[j] = s(j);
  ceres::Problem problem;
  for (std::size_t i = 0; i < p.ground.size(); ++i)
    problem.AddResidualBlock(new CollinearityCost(p, i), nullptr, x);
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  o.max_num_iterations = 50;
  o.function_tolerance = 1e-15;
  o.gradient_tolerance = 1e-15;
  o.parameter_tolerance = 1e-12;
  o.logging_type = ceres::SILENT;
  o.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(o, &problem, &summary);
  if (!summary.IsSolutionUsable()) return {};
  return pose_from_M(resection::rotation_matrix(x[3], x[4], x[5]),
                     Eigen::Vector3d(x[0], x[1], x[2]) + p.g);
}

// ceres::TinySolver: all 2n weighted residuals in one functor (the rotation computed once per
// evaluation), the library's analytic Jacobian.
struct TinyFunctor {
  using Scalar = double;
  enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = 6 };
  const PeerProblem& p;
  int NumResiduals() const { return 2 * int(p.ground.size()); }
  bool operator()(const double* x, double* residuals, double* jacobian) const {
    const resection::Collinearity<double> cam = camera_at(p, x);
    const Eigen::Index m = NumResiduals();
    resection::Matrix26<double> J;
    for (std::size_t i = 0; i < p.ground.size(); ++i) {
      const Eigen::Vector2d F = cam.project(p.ground[i], J);
      residuals[2 * i] = (F(0) - p.image[i](0)) / p.sx;
      residuals[2 * i + 1] = (F(1) - p.image[i](1)) / p.sy;
      if (jacobian != nullptr)
        for (int j = 0; j < 6; ++j) {  // column-major m×6
          jacobian[j * m + Eigen::Index(2 * i)] = J(0, j) / p.sx;
          jacobian[j * m + Eigen::Index(2 * i + 1)] = J(1, j) / p.sy;
        }
    }
    return true;
  }
};

inline Pose solve_tiny(const PeerProblem& p, const resection::ExteriorOrientation<double>& start) {
  TinyFunctor fn{p};
  ceres::TinySolver<TinyFunctor> solver;
  solver.options.max_num_iterations = 50;
  solver.options.gradient_tolerance = 1e-15;
  solver.options.parameter_tolerance = 1e-12;
  solver.options.function_tolerance = 1e-15;
  Eigen::Matrix<double, 6, 1> x = start.to_vector();
  x.head<3>() -= p.g;
  solver.Solve(fn, &x);
  return pose_from_M(resection::rotation_matrix(x(3), x(4), x(5)), x.head<3>() + p.g);
}
#endif

}  // namespace bench
