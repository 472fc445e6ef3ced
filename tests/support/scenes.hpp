#pragma once
// Seeded synthetic scenes: a known exterior orientation, ground points, their exact projections
// and, optionally, Gaussian noise on the photo coordinates.

#include <random>
#include <resection/collinearity.hpp>
#include <resection/observations.hpp>
#include <resection/rotation.hpp>
#include <string>

namespace testdata {

struct Scene {
  resection::Problem<double> problem;
  resection::ExteriorOrientation<double> truth;
  resection::ExteriorOrientation<double> approximation;
  /// The options a solve of this scene needs: a close-range scene's Z is not the height, so a
  /// camera below its points looking up is allowed there (Options::allow_upward_view).
  resection::Options<double> options;
};

// A near-vertical aerial image: the camera `height` metres above a terrain of ±`relief` metres,
// tilted by a few degrees, n points spread over the footprint; the solution is placed away from
// the origin (at `origin`) so that zeros cannot pass by accident. σ = noise_mm (0: noise-free,
// with the weights of σ = 0.01 mm).
inline Scene near_vertical(int n, unsigned seed, double noise_mm,
                           const Eigen::Vector3d& origin = Eigen::Vector3d(3000, 5000, 400),
                           double height = 1500, double relief = 60) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::normal_distribution<double> G(0.0, 1.0);
  Scene s;
  s.problem.interior.f = 152.0;
  s.problem.interior.x0 = 0.012;
  s.problem.interior.y0 = -0.021;
  const double sigma = noise_mm > 0 ? noise_mm : 0.01;
  s.problem.image_sigma << sigma, sigma;
  s.problem.sigma_given = true;
  s.truth.position = origin + Eigen::Vector3d(37.0 * U(rng), 41.0 * U(rng), height);
  s.truth.omega = resection::deg_to_rad(2.0 * U(rng));
  s.truth.phi = resection::deg_to_rad(2.0 * U(rng));
  s.truth.kappa = resection::deg_to_rad(180.0 * U(rng));
  const resection::Collinearity<double> cam(s.truth, s.problem.interior);
  const double half = 0.45 * height;  // footprint half-width for a 23 cm format at f ≈ 152 mm
  for (int i = 0; i < n; ++i) {
    resection::ControlPoint<double> p;
    p.id = "P" + std::to_string(i + 1);
    p.ground = origin + Eigen::Vector3d(s.truth.position.x() - origin.x() + half * U(rng),
                                        s.truth.position.y() - origin.y() + half * U(rng),
                                        relief * U(rng));
    p.image = cam(p.ground);
    if (noise_mm > 0) p.image += noise_mm * Eigen::Vector2d(G(rng), G(rng));
    s.problem.points.push_back(p);
  }
  s.approximation = s.truth;
  s.approximation.position += Eigen::Vector3d(25, -30, 40);
  s.approximation.omega += resection::deg_to_rad(1.0);
  s.approximation.phi -= resection::deg_to_rad(1.0);
  s.approximation.kappa += resection::deg_to_rad(2.0);
  return s;
}

// A random scene: 0 near-vertical aerial, 1 oblique (tilt up to 80°), 2 close range (non-planar,
// any viewing direction); κ uniform; n points; noise σ = noise_mm (0: noise-free), weights of
// σ = 0.005 mm.
inline Scene random_scene(int kind, int n, std::mt19937& rng, double noise_mm = 0.005) {
  std::uniform_real_distribution<double> U(-1, 1);
  std::normal_distribution<double> G;
  Scene s;
  s.options.allow_upward_view = kind == 2;
  auto& pb = s.problem;
  pb.interior = {kind == 2 ? 35.0 : 150.0, 0.01, -0.02};
  pb.image_sigma << 0.005, 0.005;
  pb.sigma_given = true;
  auto& eo = s.truth;
  if (kind == 0) {
    eo.omega = resection::deg_to_rad(3 * U(rng));
    eo.phi = resection::deg_to_rad(3 * U(rng));
  } else if (kind == 1) {
    eo.omega = resection::deg_to_rad(80 * U(rng));
    eo.phi = resection::deg_to_rad(30 * U(rng));
  } else {
    eo.omega = resection::deg_to_rad(180 * U(rng));
    eo.phi = resection::deg_to_rad(85 * U(rng));
  }
  eo.kappa = resection::deg_to_rad(180 * U(rng));
  eo.position << 1000 + 500 * U(rng), 2000 + 500 * U(rng), kind == 2 ? 10 * U(rng) : 1500.0;
  const Eigen::Matrix3d M = resection::rotation_matrix(eo.omega, eo.phi, eo.kappa);
  while (int(pb.points.size()) < n) {
    resection::ControlPoint<double> c;
    c.id = std::to_string(pb.points.size() + 1);
    const double depth = kind == 2 ? 5 + 10 * (U(rng) + 1) : 1500.0;
    const Eigen::Vector3d ray =
        M.transpose() * Eigen::Vector3d(0.5 * U(rng), 0.5 * U(rng), -1).normalized();
    if (kind == 2) {
      c.ground = eo.position + depth * ray;
    } else {  // terrain Z = ±60 m
      if (ray.z() > -1e-3) continue;
      const double scale = (60 * U(rng) - eo.position.z()) / ray.z();
      if (scale > 20000) continue;
      c.ground = eo.position + scale * ray;
    }
    c.image =
        resection::project(eo, pb.interior, c.ground) + noise_mm * Eigen::Vector2d(G(rng), G(rng));
    pb.points.push_back(c);
  }
  return s;
}

}  // namespace testdata
