// The camera models of computer vision (camera_models.hpp, forward_distortion.hpp): each model
// against a projection written here from COLMAP's and OpenCV's definitions (not through
// ForwardDistortion), the analytic Jacobians against central differences in every regime, the
// inversion by Newton, the pixel conventions, and resections in pixels against a synthetic
// truth and against the optimality condition of the independent projection.

#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <resection/camera_models.hpp>
#include <resection/collinearity.hpp>
#include <resection/detail/adjustment.hpp>
#include <resection/io.hpp>
#include <resection/models/general_model.hpp>
#include <resection/solve.hpp>
#include <sstream>
#include <string>
#include <vector>

using resection::CameraModel;
using resection::PixelGrid;

namespace {

/// COLMAP's and OpenCV's projection of a normalised point (a, b), written out per model from
/// their definitions (COLMAP src/colmap/sensor/models.h: ImgFromCam and Distortion; OpenCV
/// calib3d cv::projectPoints), independently of ForwardDistortion. Pixels of the model's own
/// convention.
Eigen::Vector2d reference_pixel(const std::string& model, const std::vector<double>& p, double a,
                                double b) {
  auto fisheye = [](double& u, double& v) {  // u, v ← θ·(u, v)/r
    const double r = std::sqrt(u * u + v * v);
    if (r > 1e-300) {
      const double theta = std::atan(r);
      u *= theta / r;
      v *= theta / r;
    }
  };
  if (model == "SIMPLE_PINHOLE") return {p[0] * a + p[1], p[0] * b + p[2]};
  if (model == "PINHOLE") return {p[0] * a + p[2], p[1] * b + p[3]};
  if (model == "SIMPLE_RADIAL" || model == "RADIAL") {
    const double r2 = a * a + b * b;
    const double k2 = model == "RADIAL" ? p[4] : 0.0;
    const double radial = p[3] * r2 + k2 * r2 * r2;
    return {p[0] * (a + a * radial) + p[1], p[0] * (b + b * radial) + p[2]};
  }
  if (model == "SIMPLE_RADIAL_FISHEYE" || model == "RADIAL_FISHEYE") {
    double u = a, v = b;
    fisheye(u, v);
    const double t2 = u * u + v * v;
    const double k2 = model == "RADIAL_FISHEYE" ? p[4] : 0.0;
    const double radial = p[3] * t2 + k2 * t2 * t2;
    return {p[0] * (u + u * radial) + p[1], p[0] * (v + v * radial) + p[2]};
  }
  if (model == "OPENCV_FISHEYE") {  // θd = θ(1 + k1θ² + k2θ⁴ + k3θ⁶ + k4θ⁸), x' = (θd/r)·x
    const double r = std::sqrt(a * a + b * b), th = std::atan(r), t2 = th * th;
    const double thd =
        th * (1 + p[4] * t2 + p[5] * t2 * t2 + p[6] * t2 * t2 * t2 + p[7] * t2 * t2 * t2 * t2);
    const double s = r > 1e-300 ? thd / r : 1.0;
    return {p[0] * a * s + p[2], p[1] * b * s + p[3]};
  }
  if (model == "FOV") {  // x = u·atan(2r·tan(ω/2))/(ω·r), COLMAP's FOVCameraModel
    const double r = std::sqrt(a * a + b * b), w = p[4];
    const double s =
        r > 1e-300 ? std::atan(2 * r * std::tan(w / 2)) / (w * r) : 2 * std::tan(w / 2) / w;
    return {p[0] * a * s + p[2], p[1] * b * s + p[3]};
  }
  if (model == "THIN_PRISM_FISHEYE") {
    double u = a, v = b;
    fisheye(u, v);
    const double r2 = u * u + v * v, r4 = r2 * r2;
    const double radial = p[4] * r2 + p[5] * r4 + p[8] * r4 * r2 + p[9] * r4 * r4;
    const double du = u * radial + 2 * p[6] * u * v + p[7] * (r2 + 2 * u * u) + p[10] * r2;
    const double dv = v * radial + 2 * p[7] * u * v + p[6] * (r2 + 2 * v * v) + p[11] * r2;
    return {p[0] * (u + du) + p[2], p[1] * (v + dv) + p[3]};
  }
  // OPENCV, FULL_OPENCV (COLMAP) and OPENCV_DISTCOEFFS (cv::projectPoints): the coefficient
  // vector of OpenCV, k1 k2 p1 p2 k3 k4 k5 k6 s1 s2 s3 s4, zeros where the model has none.
  double c[12] = {0};
  for (std::size_t k = 4; k < p.size(); ++k) c[k - 4] = p[k];
  const double r2 = a * a + b * b, r4 = r2 * r2, r6 = r4 * r2;
  const double ratio =
      (1 + c[0] * r2 + c[1] * r4 + c[4] * r6) / (1 + c[5] * r2 + c[6] * r4 + c[7] * r6);
  const double x = a * ratio + 2 * c[2] * a * b + c[3] * (r2 + 2 * a * a) + c[8] * r2 + c[9] * r4;
  const double y = b * ratio + c[2] * (r2 + 2 * b * b) + 2 * c[3] * a * b + c[10] * r2 + c[11] * r4;
  return {p[0] * x + p[2], p[1] * y + p[3]};
}

/// A camera of every model: a 4000 × 3000 image, fx ≈ 2800 px (a half diagonal of 42°), strong
/// distortion.
struct TestCamera {
  std::string name;
  std::vector<double> params;
};

std::vector<TestCamera> test_cameras() {
  return {
      {"SIMPLE_PINHOLE", {2800, 2001.5, 1499.25}},
      {"PINHOLE", {2800, 2815, 2001.5, 1499.25}},
      {"SIMPLE_RADIAL", {2800, 2001.5, 1499.25, -0.12}},
      {"RADIAL", {2800, 2001.5, 1499.25, -0.12, 0.03}},
      {"OPENCV", {2800, 2815, 2001.5, 1499.25, -0.21, 0.08, 6e-4, -4e-4}},
      {"OPENCV_FISHEYE", {1300, 1310, 2001.5, 1499.25, 0.05, -0.02, 0.004, -0.001}},
      {"FULL_OPENCV",
       {2800, 2815, 2001.5, 1499.25, -0.21, 0.08, 6e-4, -4e-4, -0.01, 0.02, -0.005, 0.001}},
      {"SIMPLE_RADIAL_FISHEYE", {1300, 2001.5, 1499.25, 0.04}},
      {"RADIAL_FISHEYE", {1300, 2001.5, 1499.25, 0.04, -0.01}},
      {"THIN_PRISM_FISHEYE",
       {1300, 1310, 2001.5, 1499.25, 0.05, -0.02, 6e-4, -4e-4, 0.004, -0.001, 3e-4, -2e-4}},
      {"FOV", {2000, 2010, 2001.5, 1499.25, 0.9}},
      {"OPENCV_DISTCOEFFS", {2800, 2815, 2001.0, 1498.75, -0.21, 0.08, 6e-4, -4e-4}},
      {"OPENCV_DISTCOEFFS", {2800, 2815, 2001.0, 1498.75, -0.21, 0.08, 6e-4, -4e-4, 0.01}},
      {"OPENCV_DISTCOEFFS",
       {2800, 2815, 2001.0, 1498.75, -0.21, 0.08, 6e-4, -4e-4, -0.01, 0.02, -0.005, 0.001}},
      {"OPENCV_DISTCOEFFS",
       {2800, 2815, 2001.0, 1498.75, -0.21, 0.08, 6e-4, -4e-4, -0.01, 0.02, -0.005, 0.001, 1e-3,
        -2e-4, -8e-4, 3e-4}},
  };
}

CameraModel make(const TestCamera& t) {
  CameraModel cam;
  const std::string error = resection::make_camera_model(t.name, t.params, cam);
  INFO(error);
  REQUIRE(error.empty());
  return cam;
}

const PixelGrid kGrid{4000, 3000, 0.004};

/// Normalised points that reach the image corners and the centre of this camera: the corners'
/// rays of the pin-hole with the same focal lengths, shrunk towards the axis (0.9) so that
/// strong distortion keeps them on the image, and a point within 1e-3 of the axis (the
/// fisheye's series branch).
std::vector<Eigen::Vector2d> field(const CameraModel& cam) {
  std::vector<Eigen::Vector2d> out = {{1e-3, -5e-4}, {0.02, 0.01}};
  for (double u : {0.0, 4000.0})
    for (double v : {0.0, 3000.0})
      out.emplace_back(0.9 * (u - cam.cx()) / cam.fx(), 0.9 * (v - cam.cy()) / cam.fy());
  return out;
}

/// A pose and the ground point whose camera-frame point is Zc·(a, b, 1): the library's image
/// frame is (x, −y, −z) of the camera frame of computer vision.
resection::ExteriorOrientation<double> pose() {
  return resection::ExteriorOrientation<double>::from_degrees(512300.0, 7402100.0, 830.0, 4.0, -7.0,
                                                              128.0);
}
/// The same attitude near the origin, where the ground points this file builds from rays keep
/// all their digits (at UTM-sized coordinates they carry 1e-9 m of rounding: 2e-8 px).
resection::ExteriorOrientation<double> local_pose() {
  return resection::ExteriorOrientation<double>::from_degrees(12.5, -8.0, 31.0, 4.0, -7.0, 128.0);
}
Eigen::Vector3d ground_of(const resection::ExteriorOrientation<double>& eo, double a, double b,
                          double Zc) {
  const Eigen::Matrix3d M = resection::rotation_matrix(eo.omega, eo.phi, eo.kappa);
  const Eigen::Vector3d Q(a * Zc, -b * Zc, -Zc);
  return eo.position + M.transpose() * Q;
}

}  // namespace

TEST_CASE("camera models: each against its definition, at the corners and both ways",
          "[camera_models]") {
  const auto eo = local_pose();
  for (const auto& t : test_cameras()) {
    const CameraModel cam = make(t);
    INFO(t.name << " with " << t.params.size() << " parameters");
    const auto io = cam.interior(kGrid);
    const resection::Collinearity<double> projection(eo, io);
    for (const auto& ab : field(cam)) {
      const Eigen::Vector3d G = ground_of(eo, ab(0), ab(1), 55.0);
      const Eigen::Vector2d expected = reference_pixel(t.name, t.params, ab(0), ab(1));
      // The library: photo coordinates [mm] → grid pixel → the model's convention.
      const double o = resection::grid_offset(cam.info->convention);
      const Eigen::Vector2d got = kGrid.pixel(projection(G)) - Eigen::Vector2d(o, o);
      CHECK((got - expected).norm() < 1e-8);
      CHECK((cam.pixel(Eigen::Vector3d(ab(0), ab(1), 1.0) * 3.0) - expected).norm() < 1e-8);
      // Back: the observed pixel to the ideal photo point (x0, y0) + f·(a, −b).
      const Eigen::Vector2d ideal = resection::undistort(io, cam.photo(kGrid, expected));
      CHECK((ideal - io.f * Eigen::Vector2d(ab(0), -ab(1))).norm() < 1e-9 * io.f);
    }
  }
}

TEST_CASE("camera models: the Jacobian of the forward distortion against central differences",
          "[camera_models]") {
  for (const auto& t : test_cameras()) {
    const auto d = make(t).distortion();
    INFO(t.name);
    // Near the axis (the fisheye's series), at the series' limit ρ² = 1e-4 from both sides,
    // and out to the corners.
    for (const Eigen::Vector2d& ab : {Eigen::Vector2d(3e-4, -2e-4), Eigen::Vector2d(0.00999, 0.0),
                                      Eigen::Vector2d(0.0, 0.01001), Eigen::Vector2d(0.3, -0.2),
                                      Eigen::Vector2d(-0.65, 0.52), Eigen::Vector2d(1.1, 0.9)}) {
      Eigen::Matrix2d J;
      d.apply(ab, &J);
      for (int c = 0; c < 2; ++c) {
        const double h = 1e-6;
        Eigen::Vector2d e = Eigen::Vector2d::Zero();
        e(c) = h;
        const Eigen::Vector2d num = (d.apply(ab + e) - d.apply(ab - e)) / (2 * h);
        CHECK((J.col(c) - num).norm() < 1e-8 * (1 + num.norm()));
      }
      // remove() inverts apply() where the model does not fold over.
      if (ab.norm() < 1) {
        Eigen::Vector2d back;
        REQUIRE(d.remove(d.apply(ab), back));
        CHECK((back - ab).norm() < 1e-12);
      }
    }
  }
}

TEST_CASE("camera models: ∂F/∂θ of the general model under a forward distortion",
          "[camera_models]") {
  const auto eo = pose();
  for (const auto& t : test_cameras()) {
    const CameraModel cam = make(t);
    INFO(t.name);
    const auto io = cam.interior(kGrid);
    resection::VectorTheta<double> theta;
    theta << eo.to_vector(), io.to_vector();
    const Eigen::Vector3d g(512000, 7402000, 800);  // reduced, as the adjustment does
    theta.head<3>() -= g;
    using Model = resection::detail::GeneralModel<double>;
    for (const auto& ab : field(cam)) {
      const Eigen::Vector3d G = ground_of(eo, ab(0), ab(1), 40.0) - g;
      Eigen::Vector2d F;
      Model::Jacobian J;
      REQUIRE(Model::project(io, theta, G, F, &J));
      for (int k = 0; k < resection::kNumTheta; ++k) {
        // the pose, f, x0, y0, then fy/fx and the model's coefficients (of its whole formula,
        // also those it holds at 0); no photogrammetric K1 … B2 under a camera model
        if (k >= resection::kNumEop + resection::kK1 &&
            k < resection::kNumEop + resection::kAspect) {
          CHECK(J.col(k).isZero(0));
          continue;
        }
        const double h = k < 3 ? 1e-4 : k < 6 ? 1e-7 : k < 9 ? 1e-5 : 1e-7;
        auto tp = theta, tm = theta;
        tp(k) += h, tm(k) -= h;
        Eigen::Vector2d Fp, Fm;
        REQUIRE(Model::project(io, tp, G, Fp));
        REQUIRE(Model::project(io, tm, G, Fm));
        const Eigen::Vector2d num = (Fp - Fm) / (2 * h);
        INFO(resection::theta_name(k, io));
        CHECK((J.col(k) - num).norm() <= 1e-6 * (1 + num.norm()));
      }
    }
  }
}

TEST_CASE("camera models: COLMAP's and OpenCV's pixel centres", "[camera_models]") {
  // The same lens as COLMAP's OPENCV and as OpenCV's camera matrix: OpenCV's (cx, cy) are
  // COLMAP's minus ½ px, and so are its pixels of the same ray.
  CameraModel colmap, opencv;
  REQUIRE(resection::make_camera_model("OPENCV", {2800, 2815, 2001.5, 1499.5, -0.2, 0.05, 1e-3, 0},
                                       colmap)
              .empty());
  REQUIRE(resection::make_camera_model("OPENCV_DISTCOEFFS",
                                       {2800, 2815, 2001.0, 1499.0, -0.2, 0.05, 1e-3, 0}, opencv)
              .empty());
  CHECK(colmap.info->convention == resection::PixelConvention::colmap);
  CHECK(opencv.info->convention == resection::PixelConvention::opencv);
  const auto a = colmap.interior(kGrid), b = opencv.interior(kGrid);
  CHECK(a.f == b.f);
  CHECK(a.x0 == Approx(b.x0).margin(1e-15));
  CHECK(a.y0 == Approx(b.y0).margin(1e-15));
  const Eigen::Vector3d Xc(0.4, -0.3, 1.0);
  CHECK((colmap.pixel(Xc) - opencv.pixel(Xc) - Eigen::Vector2d(0.5, 0.5)).norm() < 1e-9);
  // with_interior() inverts interior(): the parameters come back.
  for (const auto* m : {&colmap, &opencv}) {
    const auto back = m->with_interior(m->interior(kGrid), kGrid);
    for (std::size_t k = 0; k < m->params.size(); ++k)
      CHECK(back.params[k] == Approx(m->params[k]).epsilon(1e-14).margin(1e-12));
  }
  // The principal point of a centred COLMAP camera, (W/2, H/2), is the image centre: (0, 0) mm.
  const CameraModel centred = make({"SIMPLE_PINHOLE", {2800, 2000, 1500}});
  CHECK(centred.interior(kGrid).x0 == 0.0);
  CHECK(centred.interior(kGrid).y0 == 0.0);
}

TEST_CASE("camera models: the names and counts a file may give", "[camera_models]") {
  CameraModel cam;
  CHECK_THAT(resection::make_camera_model("OPENCV", {1, 2, 3}, cam),
             Catch::Contains("takes 8 parameters (fx fy cx cy k1 k2 p1 p2), not 3"));
  CHECK_THAT(resection::make_camera_model("OPENCV_DISTCOEFFS", {1, 1, 0, 0, 0, 0, 0, 0, 0, 0}, cam),
             Catch::Contains("takes 8, 9, 12 or 16 parameters"));
  CHECK_THAT(resection::make_camera_model("opencv", {1, 1, 0, 0, 0, 0, 0, 0}, cam),
             Catch::Contains("unknown camera model `opencv` (known: SIMPLE_PINHOLE"));
  CHECK_THAT(resection::make_camera_model("FOV", {1, 1, 0, 0, 3.5}, cam),
             Catch::Contains("the field of view omega of FOV must lie within (-pi, pi) [rad]"));
  CHECK_THAT(resection::make_camera_model("PINHOLE", {1000, -1000, 0, 0}, cam),
             Catch::Contains("focal length of PINHOLE must be > 0"));
  for (const auto& m : resection::kCameraModels)
    if (m.colmap_id >= 0) CHECK(resection::find_colmap_model(m.colmap_id) == &m);
  CHECK(std::string(resection::find_colmap_model(7)->name) == "FOV");
  CHECK(resection::find_colmap_model(11) == nullptr);
}

namespace {

/// A resection problem of camera `cam` in pixels: n points 30–80 m in front of `eo`, spread over
/// the image, observed with Gaussian noise of `noise_px` (σ = max(noise, 0.01) px).
resection::Problem<double> pixel_problem(const CameraModel& cam,
                                         const resection::ExteriorOrientation<double>& eo, int n,
                                         double noise_px, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::normal_distribution<double> N(0.0, 1.0);
  resection::Problem<double> pb;
  pb.interior = cam.interior(kGrid);
  const double sigma = std::max(noise_px, 0.01) * kGrid.pixel_size;
  pb.image_sigma << sigma, sigma;
  pb.sigma_given = true;
  for (int i = 0; i < n; ++i) {
    const double a = 0.85 * (4000 * U(rng) - cam.cx()) / cam.fx();
    const double b = 0.85 * (3000 * U(rng) - cam.cy()) / cam.fy();
    resection::ControlPoint<double> p;
    p.id = "P" + std::to_string(i + 1);
    p.ground = ground_of(eo, a, b, 30 + 50 * U(rng));
    const Eigen::Vector2d uv = reference_pixel(cam.info->name, cam.params, a, b) +
                               noise_px * Eigen::Vector2d(N(rng), N(rng));
    p.image = cam.photo(kGrid, uv);
    pb.points.push_back(p);
  }
  return pb;
}

}  // namespace

TEST_CASE("camera models: a resection in pixels reaches the truth", "[camera_models]") {
  const auto eo = pose();
  resection::Options<double> options;
  options.allow_upward_view = true;
  for (const auto& t : test_cameras()) {
    const CameraModel cam = make(t);
    INFO(t.name);
    // Noise-free: the truth, from the closed-form start (undistorted by Newton).
    const auto exact = pixel_problem(cam, eo, 25, 0.0, 7);
    const auto r = resection::solve(exact, options);
    INFO(r.message);
    REQUIRE(r.usable());
    CHECK((r.estimate.position - eo.position).norm() < 1e-7);
    CHECK(std::abs(resection::wrap_angle(r.estimate.kappa - eo.kappa)) < 1e-10);
    CHECK(r.model == resection::ModelKind::general);
    // 0.5 px of noise: the truth within 4.5 standard deviations of every parameter.
    const auto noisy = pixel_problem(cam, eo, 60, 0.5, 11);
    const auto q = resection::solve(noisy, options);
    REQUIRE(q.usable());
    const resection::Vector6<double> err = q.estimate.to_vector() - eo.to_vector();
    for (int j = 0; j < 6; ++j)
      CHECK(std::abs(j < 3 ? err(j) : resection::wrap_angle(err(j))) <
            4.5 * q.precision.std_dev(j));
    CHECK(q.precision.sigma0_squared > 0.5);
    CHECK(q.precision.sigma0_squared < 1.6);
  }
}

TEST_CASE(
    "camera models: the adjusted pose is the least-squares optimum of the model's own "
    "pixels",
    "[camera_models]") {
  // The gradient of Σ|v|² in pixels, with v from the independent projection of this file and
  // central differences of it, vanishes at the adjusted pose: no other definition of the
  // residuals has slipped in (a converted or approximated model would leave one).
  const auto eo = pose();
  resection::Options<double> options;
  options.allow_upward_view = true;
  options.position_tolerance = 1e-9;
  options.angle_tolerance = 1e-12;
  for (const auto& t : test_cameras()) {
    const CameraModel cam = make(t);
    INFO(t.name);
    const auto pb = pixel_problem(cam, eo, 40, 0.8, 3);
    const auto r = resection::solve(pb, options);
    REQUIRE(r.usable());
    const double o = resection::grid_offset(cam.info->convention);
    auto cost = [&](const resection::Vector6<double>& x) {
      const auto e = resection::ExteriorOrientation<double>::from_vector(x);
      const Eigen::Matrix3d M = resection::rotation_matrix(e.omega, e.phi, e.kappa);
      double sum = 0;
      for (const auto& p : pb.points) {
        const Eigen::Vector3d Q = M * (p.ground - e.position);  // Xc = (Qx, −Qy, −Qz)
        const Eigen::Vector2d uv = reference_pixel(t.name, t.params, -Q(0) / Q(2), Q(1) / Q(2));
        const Eigen::Vector2d obs = kGrid.pixel(p.image) - Eigen::Vector2d(o, o);
        sum += (uv - obs).squaredNorm();
      }
      return sum;
    };
    const resection::Vector6<double> x = r.estimate.to_vector();
    const double c0 = cost(x);
    for (int j = 0; j < 6; ++j) {
      const double h = j < 3 ? 1e-4 : 1e-7;  // m, rad
      resection::Vector6<double> xp = x, xm = x;
      xp(j) += h, xm(j) -= h;
      const double slope = (cost(xp) - cost(xm)) / (2 * h);
      const double curvature = (cost(xp) - 2 * c0 + cost(xm)) / (h * h);
      // The step to the minimum along this axis, −slope/curvature, is below 1e-9 of the scene
      // (m) or 1e-9 rad.
      CHECK(std::abs(slope / curvature) < 1e-9 * (j < 3 ? 50.0 : 1.0));
    }
  }
}

TEST_CASE("camera models: one image in COLMAP's and in OpenCV's pixels gives one pose",
          "[camera_models]") {
  // The same lens and the same measurements, once as COLMAP's OPENCV and once as OpenCV's
  // camera matrix: (cx, cy) and every row ½ px less in OpenCV's convention.
  const auto eo = pose();
  CameraModel colmap, opencv;
  REQUIRE(resection::make_camera_model(
              "OPENCV", {2800, 2815, 2001.5, 1499.5, -0.21, 0.08, 6e-4, -4e-4}, colmap)
              .empty());
  REQUIRE(resection::make_camera_model(
              "OPENCV_DISTCOEFFS", {2800, 2815, 2001.0, 1499.0, -0.21, 0.08, 6e-4, -4e-4}, opencv)
              .empty());
  const auto a = pixel_problem(colmap, eo, 30, 0.7, 5);
  auto b = a;
  b.interior = opencv.interior(kGrid);
  for (auto& p : b.points) {
    const Eigen::Vector2d uv_colmap = kGrid.pixel(p.image);  // COLMAP's pixel = the grid's
    p.image = opencv.photo(kGrid, uv_colmap - Eigen::Vector2d(0.5, 0.5));
  }
  resection::Options<double> options;
  options.allow_upward_view = true;
  const auto ra = resection::solve(a, options), rb = resection::solve(b, options);
  REQUIRE(ra.usable());
  REQUIRE(rb.usable());
  CHECK((ra.estimate.to_vector() - rb.estimate.to_vector()).norm() < 1e-8);
  CHECK(ra.precision.vtpv == Approx(rb.precision.vtpv).epsilon(1e-9));
  // A consistent mistake cancels (OpenCV's matrix and pixels both read as COLMAP's move the
  // principal point with the points), but OpenCV's pixels with COLMAP's matrix shift the image
  // by ½ px against the principal point, which the pose absorbs as a turn of about 0.5/2800 rad
  // (a systematic error that no residual shows).
  auto c = a;
  for (auto& p : c.points)
    p.image = colmap.photo(kGrid, kGrid.pixel(p.image) - Eigen::Vector2d(0.5, 0.5));
  const auto rc = resection::solve(c, options);
  REQUIRE(rc.usable());
  const resection::Vector6<double> d = rc.estimate.to_vector() - ra.estimate.to_vector();
  CHECK(d.tail<3>().norm() > 0.5 * 0.5 / 2815);
}

TEST_CASE("camera models: estimate f x0 y0 adjusts fx (fy/fx held), cx and cy", "[camera_models]") {
  // A scene 30-80 m deep seen by an OPENCV camera, noise 0.3 px; the start of fx, cx, cy off by
  // 1 %, 12 px and -9 px: the adjustment returns the truth within 4.5 sigma.
  const auto eo = pose();
  const CameraModel truth =
      make({"OPENCV", {2800, 2815, 2001.5, 1499.5, -0.21, 0.08, 6e-4, -4e-4}});
  auto pb = pixel_problem(truth, eo, 200, 0.3, 21);
  CameraModel start = truth;
  start.params[0] *= 1.01, start.params[1] *= 1.01, start.params[2] += 12, start.params[3] -= 9;
  pb.interior = start.interior(kGrid);
  pb.estimate[resection::kF] = pb.estimate[resection::kPpx] = pb.estimate[resection::kPpy] = true;
  resection::Options<double> options;
  options.allow_upward_view = true;
  const auto r = resection::solve(pb, eo, options);
  INFO(r.message);
  REQUIRE(r.usable());
  const auto io = truth.interior(kGrid);
  CHECK(std::abs(r.interior.f - io.f) < 4.5 * r.iop_std_dev(resection::kF));
  CHECK(std::abs(r.interior.x0 - io.x0) < 4.5 * r.iop_std_dev(resection::kPpx));
  CHECK(std::abs(r.interior.y0 - io.y0) < 4.5 * r.iop_std_dev(resection::kPpy));
  const auto adjusted = truth.with_interior(r.interior, kGrid);
  CHECK(adjusted.params[1] / adjusted.params[0] == Approx(2815.0 / 2800.0).epsilon(1e-12));
  CHECK(std::abs(adjusted.params[2] - 2001.5) < 1.0);  // cx [px]
}

namespace {

/// `estimate` with every parameter of `cam` (its own names, as a file gives them), in flags.
std::array<bool, resection::kNumIop> estimate_all(const CameraModel& cam) {
  std::array<bool, resection::kNumIop> flags{};
  auto names = resection::parameter_names(*cam.info);
  names.resize(cam.params.size());  // OpenCV's distCoeffs: those given
  const std::string error = cam.estimate(names, flags);
  INFO(error);
  REQUIRE(error.empty());
  return flags;
}

/// `cam` with every parameter moved off: the focal lengths by 1 %, the principal point by
/// (9, −7) px, each coefficient to 0.8 of itself.
CameraModel perturbed(const CameraModel& cam) {
  CameraModel start = cam;
  for (std::size_t j = 0; j < cam.params.size(); ++j) {
    const int k = cam.slot(j);
    start.params[j] = k == resection::kF || k == resection::kAspect ? cam.params[j] * 1.01
                      : k == resection::kPpx                        ? cam.params[j] + 9
                      : k == resection::kPpy                        ? cam.params[j] - 7
                                                                    : cam.params[j] * 0.8;
  }
  return start;
}

}  // namespace

TEST_CASE("camera models: self-calibration of every parameter of every model reaches the truth",
          "[camera_models]") {
  // Noise-free pixels of the test's own projection (reference_pixel), 300 points 30-80 m deep;
  // every parameter of the model estimated from a start off by perturbed() (but OpenCV's k4 k5 k6,
  // see below): the model's parameters come back to the truth. The coefficients correlate
  // beyond the default refusal (0.999) by nature: the limit is lifted here, where the data are
  // exact.
  const auto eo = pose();
  resection::Options<double> options;
  options.allow_upward_view = true;
  options.max_iop_correlation = 1.0;
  for (const auto& t : test_cameras()) {
    const CameraModel truth = make(t);
    INFO(t.name << " with " << t.params.size() << " parameters");
    auto pb = pixel_problem(truth, eo, 300, 0.0, 5);
    pb.interior = perturbed(truth).interior(kGrid);
    pb.estimate = estimate_all(truth);
    // OpenCV's rational model has r² r⁴ r⁶ above and below the fraction: one photo cannot
    // separate them (its normal matrix is singular, and the solver says which two), so its
    // denominator k4 k5 k6 is held at the truth
    if (pb.estimate[resection::kFd1]) {
      const auto refused = resection::solve(pb, eo, options);
      CHECK(refused.status == resection::Status::undetermined_parameters);
      CHECK_THAT(refused.message, Catch::Contains("cannot be separated by this geometry"));
      for (int k = resection::kFd1; k <= resection::kFd3; ++k) pb.estimate[std::size_t(k)] = false;
      pb.interior.forward_distortion.rational = truth.distortion().rational;
    }
    const auto r = resection::solve(pb, eo, options);
    INFO(r.message);
    REQUIRE(r.usable());
    const CameraModel back = truth.with_interior(r.interior, kGrid);
    for (std::size_t j = 0; j < truth.params.size(); ++j) {
      INFO("parameter " << resection::parameter_names(*truth.info)[j]);
      CHECK(back.params[j] == Approx(truth.params[j]).epsilon(1e-7).margin(1e-9));
    }
    CHECK((r.estimate.position - eo.position).norm() < 1e-5);
    // every parameter of the model has a standard deviation, and nothing else is adjusted
    const auto sd = truth.std_devs(r.parameter_index, r.parameters.covariance, r.interior, kGrid);
    std::size_t adjusted = 0;
    for (std::size_t j = 0; j < sd.size(); ++j) {
      CHECK(std::isfinite(sd[j]) == pb.estimate[std::size_t(truth.slot(j))]);
      adjusted += pb.estimate[std::size_t(truth.slot(j))] ? 1 : 0;
    }
    CHECK(r.parameter_index.size() == 6 + adjusted);
  }
}

TEST_CASE("camera models: a noisy self-calibration holds the truth within its precision",
          "[camera_models]") {
  // OPENCV, 0.3 px of noise, 150 points: every parameter within 4.5 of its reported σ of the
  // truth; and over 100 noisy images, the spread of the estimates of fy (f·(fy/fx)/PS, whose
  // σ std_devs() propagates from two parameters) and of k1 is the σ predicted.
  const auto eo = pose();
  const CameraModel truth =
      make({"OPENCV", {2800, 2815, 2001.5, 1499.5, -0.21, 0.08, 6e-4, -4e-4}});
  resection::Options<double> options;
  options.allow_upward_view = true;
  const int runs = 100;
  std::vector<double> fy, k1;
  double predicted_fy = 0, predicted_k1 = 0;
  for (int run = 0; run < runs; ++run) {
    auto pb = pixel_problem(truth, eo, 150, 0.3, 100 + unsigned(run));
    pb.interior = perturbed(truth).interior(kGrid);
    pb.estimate = estimate_all(truth);
    const auto r = resection::solve(pb, eo, options);
    INFO(r.message);
    REQUIRE(r.usable());
    const CameraModel m = truth.with_interior(r.interior, kGrid);
    const auto sd = truth.std_devs(r.parameter_index, r.parameters.covariance, r.interior, kGrid);
    if (run == 0) {
      for (std::size_t j = 0; j < truth.params.size(); ++j)
        CHECK(std::abs(m.params[j] - truth.params[j]) < 4.5 * sd[j]);
      // std_devs() against a second method: G·C·Gᵀ with G = ∂(model's parameters)/∂x by
      // central differences of with_interior()
      const std::size_t u = r.parameter_index.size(), np = truth.params.size();
      Eigen::MatrixXd G(np, u);
      const auto v = r.interior.to_vector();
      for (std::size_t a = 0; a < u; ++a) {
        const int k = r.parameter_index[a] - resection::kNumEop;
        if (k < 0) {
          G.col(Eigen::Index(a)).setZero();
          continue;
        }
        const double h = 1e-6 * std::max(std::abs(v(k)), 1e-3);
        auto vp = v, vm = v;
        vp(k) += h, vm(k) -= h;
        const auto mp = truth.with_interior(r.interior.with_vector(vp), kGrid);
        const auto mm = truth.with_interior(r.interior.with_vector(vm), kGrid);
        for (std::size_t j = 0; j < np; ++j)
          G(Eigen::Index(j), Eigen::Index(a)) = (mp.params[j] - mm.params[j]) / (2 * h);
      }
      const Eigen::MatrixXd C = G * r.parameters.covariance * G.transpose();
      for (std::size_t j = 0; j < np; ++j)
        CHECK(sd[j] == Approx(std::sqrt(C(Eigen::Index(j), Eigen::Index(j)))).epsilon(1e-6));
    }
    fy.push_back(m.params[1]);
    k1.push_back(m.params[4]);
    // the a-priori σ (σ0 = 1) is the one a spread over runs estimates: σ̂ / σ̂0
    const double s0 = std::sqrt(r.precision.sigma0_squared);
    predicted_fy += sd[1] / s0 / runs;
    predicted_k1 += sd[4] / s0 / runs;
  }
  const auto spread = [](const std::vector<double>& v) {
    double mean = 0, ss = 0;
    for (const double x : v) mean += x / double(v.size());
    for (const double x : v) ss += (x - mean) * (x - mean);
    return std::sqrt(ss / double(v.size() - 1));
  };
  // 100 runs: the sample σ is within ±20 % of the true one with a probability of 99.5 %
  CHECK(spread(fy) / predicted_fy == Approx(1.0).margin(0.2));
  CHECK(spread(k1) / predicted_k1 == Approx(1.0).margin(0.2));
}

TEST_CASE("camera models: the names `estimate` takes beside a model", "[camera_models]") {
  const auto flags_of = [](const char* model, const std::vector<double>& params,
                           const std::vector<std::string>& names, std::string* error) {
    CameraModel cam;
    REQUIRE(resection::make_camera_model(model, params, cam).empty());
    std::array<bool, resection::kNumIop> flags{};
    *error = cam.estimate(names, flags);
    return flags;
  };
  std::string error;
  // FULL_OPENCV's k4 is OpenCV's first coefficient of the denominator, d1
  auto f = flags_of("FULL_OPENCV", {2800, 2815, 2000, 1500, -0.2, 0.05, 0, 0, 0.01, 0.1, 0, 0},
                    {"k3", "k4", "x0", "cy"}, &error);
  CHECK(error.empty());
  CHECK(f[resection::kFk3]);
  CHECK(f[resection::kFd1]);
  CHECK(!f[resection::kFk4]);
  CHECK(f[resection::kPpx]);
  CHECK(f[resection::kPpy]);
  // COLMAP's fisheye k4 is the coefficient of θ⁸; SIMPLE_RADIAL's k is k1
  f = flags_of("OPENCV_FISHEYE", {1300, 1310, 2000, 1500, 0.05, -0.02, 0.004, -0.001}, {"k4"},
               &error);
  CHECK(f[resection::kFk4]);
  f = flags_of("SIMPLE_RADIAL", {2800, 2000, 1500, -0.1}, {"f", "k"}, &error);
  CHECK(error.empty());
  CHECK(f[resection::kF]);
  CHECK(f[resection::kFk1]);
  // fx fy: f and fy/fx; fy alone refused; a name of another model refused with the known ones
  f = flags_of("PINHOLE", {2800, 2815, 2000, 1500}, {"fx", "fy"}, &error);
  CHECK(error.empty());
  CHECK(f[resection::kF]);
  CHECK(f[resection::kAspect]);
  flags_of("PINHOLE", {2800, 2815, 2000, 1500}, {"fy"}, &error);
  CHECK_THAT(error, Catch::Contains("fy alone: PINHOLE adjusts fx and fy together"));
  flags_of("SIMPLE_RADIAL", {2800, 2000, 1500, -0.1}, {"k1"}, &error);
  CHECK_THAT(error, Catch::Contains("`k1` is not a parameter of SIMPLE_RADIAL (known: f cx cy k"));
  // the names a model gives the coefficients also name them in reports
  const CameraModel full =
      make({"FULL_OPENCV", {2800, 2815, 2000, 1500, -0.2, 0.05, 0, 0, 0.01, 0.1, 0, 0}});
  const auto io = full.interior(kGrid);
  CHECK(std::string(io.name(resection::kFd1)) == "k4");
  CHECK(std::string(io.name(resection::kAspect)) == "fy/fx");
  CHECK(io.has(resection::kFd3));
  CHECK(!io.has(resection::kFk4));  // FULL_OPENCV has no θ⁸ term
  CHECK(!io.has(resection::kK1));   // nor the photogrammetric distortion
  CHECK(!resection::InteriorOrientation<double>().has(resection::kFk1));
}

TEST_CASE("camera models: a self-calibration's model read from a file", "[camera_models]") {
  // `estimate` before `camera` in the file: names resolved against the model once it is known.
  std::string file =
      "estimate fx fy cx cy k1\nimage 4000 3000 0.004\n"
      "camera OPENCV 2800 2815 2001.5 1499.5 -0.21 0.08 6e-4 -4e-4\nsigma 0.3\n";
  for (int i = 0; i < 8; ++i)
    file += "P" + std::to_string(i) + " " + std::to_string(500 + 400 * i) + " " +
            std::to_string(400 + 300 * i) + " " + std::to_string(10 * i) + " " +
            std::to_string(7 * (i % 3)) + " " + std::to_string(i % 2) + "\n";
  std::istringstream in(file);
  const auto r = resection::read_observations(in, "<test>");
  INFO(r.error.message);
  REQUIRE(r.ok());
  const auto& e = r.data.problem.estimate;
  CHECK(e[resection::kF]);
  CHECK(e[resection::kAspect]);
  CHECK(e[resection::kPpx]);
  CHECK(e[resection::kPpy]);
  CHECK(e[resection::kFk1]);
  CHECK(!e[resection::kFk2]);
  CHECK(!e[resection::kK1]);
}

TEST_CASE("camera models: a self-calibration's start is only a start", "[camera_models]") {
  // Points the start model cannot invert (its k1 = -0.6 folds over inside the image) are read
  // when the file estimates the model, and the adjustment reaches the truth; without
  // `estimate` the same file is refused, naming the point.
  const auto eo = local_pose();
  const CameraModel truth =
      make({"OPENCV", {2800, 2815, 2001.5, 1499.5, -0.12, 0.05, 4e-4, -3e-4}});
  const auto pb = pixel_problem(truth, eo, 150, 0.0, 9);
  std::string rows;
  for (const auto& p : pb.points) {
    const Eigen::Vector2d uv = kGrid.pixel(p.image);  // COLMAP's pixels are the grid's
    rows += p.id + " " + std::to_string(uv(0)) + " " + std::to_string(uv(1)) + " " +
            std::to_string(p.ground(0)) + " " + std::to_string(p.ground(1)) + " " +
            std::to_string(p.ground(2)) + "\n";
  }
  const std::string head =
      "image 4000 3000 0.004\ncamera OPENCV 2800 2800 2000 1500 -0.6 0 0 0\nsigma 0.01\n"
      "approx 12.5 -8 31 4 -7 128\nallow upward_view\n";
  std::istringstream given(head + rows);
  const auto refused = resection::read_observations(given, "<test>");
  REQUIRE(!refused.ok());
  CHECK_THAT(refused.error.message,
             Catch::Contains("lies where the camera model cannot be inverted"));
  std::istringstream start(head + "estimate fx fy cx cy k1 k2 p1 p2\n" + rows);
  const auto read = resection::read_observations(start, "<test>");
  INFO(read.error.message);
  REQUIRE(read.ok());
  const auto r = resection::solve(read.data.problem, *read.data.approximation);
  INFO(r.message);
  REQUIRE(r.usable());
  const auto back = read.data.camera->with_interior(r.interior, *read.data.pixels);
  for (std::size_t j = 0; j < truth.params.size(); ++j)  // rows rounded to 1e-6 px
    CHECK(back.params[j] == Approx(truth.params[j]).epsilon(1e-5).margin(1e-6));
  CHECK(r.notes.empty());
}

TEST_CASE("camera models: why a self-calibration is refused", "[camera_models]") {
  const auto eo = pose();
  resection::Options<double> options;
  options.allow_upward_view = true;
  SECTION("a rational model's k1 and k4 from a start without distortion") {
    // at R = 1 the columns of k_j and d_j are opposite, whatever the geometry
    CameraModel truth, start;
    REQUIRE(resection::make_camera_model(
                "FULL_OPENCV", {2800, 2815, 2000, 1500, -0.12, 0, 0, 0, 0, 0.1, 0, 0}, truth)
                .empty());
    REQUIRE(resection::make_camera_model("FULL_OPENCV",
                                         {2800, 2815, 2000, 1500, 0, 0, 0, 0, 0, 0, 0, 0}, start)
                .empty());
    auto pb = pixel_problem(truth, eo, 200, 0.0, 3);
    pb.interior = start.interior(kGrid);
    pb.estimate[resection::kFk1] = pb.estimate[resection::kFd1] = true;
    const auto r = resection::solve(pb, eo, options);
    CHECK(r.status == resection::Status::undetermined_parameters);
    CHECK_THAT(r.message, Catch::Contains("k1 and k4") &&
                              Catch::Contains("numerator's and the denominator's coefficient") &&
                              !Catch::Contains("oblique view"));
  }
  SECTION("a start far off: the truth, or diverged, never a geometry verdict") {
    const CameraModel truth = make({"OPENCV", {2850, 2862, 2003, 1497, -0.12, 0.05, 4e-4, -3e-4}});
    auto pb = pixel_problem(truth, eo, 120, 0.3, 4);
    CameraModel start = truth;
    start.params = {1000, 1000, 2000, 1500, 0, 0, 0, 0};
    pb.interior = start.interior(kGrid);
    std::array<bool, resection::kNumIop> flags{};
    REQUIRE(start.estimate({"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2"}, flags).empty());
    pb.estimate = flags;
    const auto r = resection::solve(pb, options);  // the closed-form start, from fx = 1000
    INFO(r.message);
    // here the closed-form start and the adjustment find the truth; where they do not
    // (tests/cli/camera_far_start.txt) the status is diverged
    if (r.usable()) {
      const auto m = truth.with_interior(r.interior, kGrid);
      const auto sd = truth.std_devs(r.parameter_index, r.parameters.covariance, r.interior, kGrid);
      for (std::size_t j = 0; j < truth.params.size(); ++j)
        CHECK(std::abs(m.params[j] - truth.params[j]) < 4.5 * sd[j]);
    } else {
      CHECK(r.status == resection::Status::diverged);
    }
  }
}

TEST_CASE("camera models: a note where the adjusted model folds among the points",
          "[camera_models]") {
  // detail::note_points_beyond_fold() on an adjusted OPENCV whose k2 = -0.9 folds the field
  // at ρ ≈ 0.63: the points beyond are counted, the first named.
  const auto eo = pose();
  CameraModel truth, folded;
  REQUIRE(resection::make_camera_model("OPENCV", {2800, 2815, 2001.5, 1499.5, 0, 0, 0, 0}, truth)
              .empty());
  REQUIRE(
      resection::make_camera_model("OPENCV", {2800, 2815, 2001.5, 1499.5, 0, -0.9, 0, 0}, folded)
          .empty());
  const auto pb = pixel_problem(truth, eo, 50, 0.0, 12);
  resection::Report<double> report;
  report.interior = folded.interior(kGrid);
  std::size_t beyond = 0;
  for (const auto& p : pb.points)
    beyond += resection::undistort(report.interior, p.image).allFinite() ? 0 : 1;
  REQUIRE(beyond > 0);
  REQUIRE(beyond < pb.points.size());
  resection::detail::note_points_beyond_fold(pb, report);
  REQUIRE(report.notes.size() == 1);
  CHECK_THAT(report.notes[0], Catch::Contains("cannot be inverted at " + std::to_string(beyond) +
                                              " of the 50 points"));
  resection::Report<double> fine;
  fine.interior = truth.interior(kGrid);
  resection::detail::note_points_beyond_fold(pb, fine);
  CHECK(fine.notes.empty());
}

TEST_CASE("camera models: FOV at small and large fields of view", "[camera_models]") {
  // Across the series branch of c = 2·tan(ω/2)/ω (|ω| < 1e-3) and at ω = 0 (no distortion):
  // the mapping against atan(2ρ·tan(ω/2))/(ω·ρ) written out, ∂/∂ω against central differences.
  for (const double w : {0.0, 5e-4, 0.999e-3, 1.001e-3, 0.3, 0.9, 2.5}) {
    INFO("omega " << w);
    resection::ForwardDistortion<double> d;
    d.enabled = d.fov = true;
    d.fov_omega = w;
    for (const Eigen::Vector2d& ab :
         {Eigen::Vector2d(1e-4, -2e-4), Eigen::Vector2d(0.3, 0.2), Eigen::Vector2d(-0.9, 0.7)}) {
      const double r = ab.norm();
      const double s = w == 0 ? 1.0 : std::atan(2 * r * std::tan(w / 2)) / (w * r);
      resection::ForwardDistortion<double>::CoefficientJacobian Jc;
      const Eigen::Vector2d out = d.apply(ab, nullptr, &Jc);
      CHECK((out - s * ab).norm() < 1e-15);
      const double h = 1e-6;
      auto dp = d, dm = d;
      dp.fov_omega += h, dm.fov_omega -= h;
      const Eigen::Vector2d num = (dp.apply(ab) - dm.apply(ab)) / (2 * h);
      CHECK((Jc.col(13) - num).norm() <= 1e-8 * (1 + num.norm()));
      Eigen::Vector2d back;
      REQUIRE(d.remove(out, back));
      CHECK((back - ab).norm() < 1e-12);
    }
  }
}
