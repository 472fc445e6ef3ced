// The translation unit clang-tidy checks (.clang-tidy, run by .ci/run): it includes every
// library header and instantiates the public templates for double (and the basic ones for
// float), so that the checks see the code users compile. It is an ordinary program (it solves
// the seven-point exercise every way the library offers), and clang-tidy compiles it: it cannot
// rot.

#include <cstdio>
#include <resection/camera_models.hpp>
#include <resection/colmap.hpp>
#include <resection/geodesy.hpp>
#include <resection/io.hpp>
#include <resection/refraction.hpp>
#include <resection/resection.hpp>

namespace {

template <typename Scalar>
void basics() {
  const auto eo = resection::ExteriorOrientation<Scalar>::from_degrees(
      Scalar(2400), Scalar(4200), Scalar(2800), Scalar(0), Scalar(0), Scalar(30));
  resection::InteriorOrientation<Scalar> io;
  io.f = Scalar(153.01);
  const resection::Vector3<Scalar> X(Scalar(3027.941), Scalar(4629.186), Scalar(920.184));
  const auto xy = resection::project(eo, io, X);
  const auto J = resection::collinearity_jacobian(eo, io, X);
  resection::Vector2<Scalar> u;
  resection::distort(io, xy, u);
  (void)resection::undistort(io, u);
  (void)J;
}

}  // namespace

int main(int argc, char** argv) {
  basics<float>();
  basics<double>();
  const char* path = argc > 1 ? argv[1] : RESECTION_DATA_DIR "/exercise.txt";
  const resection::ReadResult read = resection::read_observation_file(path);
  if (!read.ok()) {
    std::fprintf(stderr, "%s\n", read.error.what().c_str());
    return 2;
  }
  const auto& pb = read.data.problem;
  if (!read.data.approximation) return 2;
  const auto& approx = *read.data.approximation;
  const auto r = resection::solve(pb, approx);
  const auto r0 = resection::solve(pb);
  const auto q = resection::assess(pb, r);
  const auto snoop = resection::data_snooping(pb, approx);
  const auto robust = resection::robust_adjustment(pb, approx);
  auto spoilt = r;
  const bool poor = resection::reject_spoilt_fit(pb, resection::Options<double>(),
                                                 resection::QualityOptions<double>(), spoilt);
  const auto compact = resection::solve_compact(pb, approx);
  const auto batch = resection::solve_batch(
      std::vector<resection::Problem<double>>{pb, pb},
      std::vector<resection::ExteriorOrientation<double>>{approx, approx}, {}, 2);
  resection::SimulationOptions<double> so;
  so.runs = 100;
  const auto sim = resection::simulate(pb, r.estimate, so);
  const auto cf = resection::closed_form_start(pb);
  const auto cvpose = resection::to_opencv(r.estimate);
  const auto back = resection::from_opencv_pose(cvpose);
  const auto qcov = resection::quaternion_covariance(r.estimate, r.precision.covariance);
  const auto cvcov = resection::opencv_covariance(r.estimate, r.precision.covariance);
  const auto hpr = resection::heading_pitch_roll(r.estimate);
  const auto hcov = resection::heading_pitch_roll_covariance(r.estimate, r.precision.covariance);
  double om = 0, ph = 0, ka = 0;
  resection::angles_from_heading_pitch_roll(hpr, om, ph, ka);
  const auto hpr_f = resection::heading_pitch_roll(resection::ExteriorOrientation<float>{});
  const bool conventions = (back.position - r.estimate.position).norm() < 1e-6 &&
                           qcov.allFinite() && cvcov.allFinite() && hcov.allFinite() &&
                           std::abs(ka - r.estimate.kappa) < 1e-9 && hpr_f.heading == 0.0f &&
                           resection::quaternion_of(r.estimate).w() > 0;
  resection::CameraModel cv;
  const bool camera =
      resection::make_camera_model("OPENCV", {4000, 4000, 2000, 1500, -0.1, 0, 0, 0}, cv).empty() &&
      cv.interior(resection::PixelGrid{4000, 3000, 0.006}).f > 0 && cv.opencv().ok;
  const auto colmap_model = resection::read_colmap(RESECTION_DATA_DIR "/colmap_model");
  const bool colmap = colmap_model.ok() &&
                      resection::colmap_images(colmap_model.model).images.size() == 5 &&
                      resection::from_colmap_pose(resection::to_colmap(r.estimate))
                          .position.isApprox(r.estimate.position) &&
                      resection::colmap_covariance(r.estimate, r.precision.covariance).allFinite();
  auto file = resection::read_observation_file(RESECTION_DATA_DIR "/aerial_utm.txt");
  auto local = resection::geodesy::to_local_frame(file.data, "aerial_utm.txt");
  const bool geodesy = file.ok() && local.ok() && local.frame &&
                       local.frame->to_crs(Eigen::Vector3d::Zero()).allFinite() &&
                       std::isfinite(local.frame->convergence(Eigen::Vector3d::Zero()));
  resection::RefractionHeights heights;
  heights.camera = 3000;
  heights.points = {900, 900, 900};
  resection::Problem<double> three = pb;
  three.points.resize(3);
  const bool refraction =
      resection::corrected_for_refraction(three, r.estimate, heights).points.size() == 3;
  const bool ok = geodesy && refraction && r.usable() && !poor && r0.usable() && q.computed &&
                  snoop.report.usable() && robust.report.usable() && compact.usable() &&
                  batch[1].usable() && sim.ok() && cf.ok && camera && colmap && conventions;
  std::printf("%s: X0 = %.4f m\n", ok ? "ok" : "FAILED", r.estimate.position.x());
  return ok ? 0 : 1;
}
