// A user of resection::geodesy: the local frame of one point given by latitude, longitude and
// ellipsoidal height is centred on it.
#include <cstdio>
#include <resection/geodesy.hpp>

int main() {
  const auto made = resection::geodesy::LocalFrame::make({"EPSG:4979", ""}, {{-23.0, -45.5, 800}});
  if (!made.frame) return std::printf("%s\n", made.error.message.c_str()), 1;
  const Eigen::Vector3d at = made.frame->to_local({-23.0, -45.5, 800});
  std::printf("geodesy %s\n", at.norm() < 1e-6 ? "ok" : "wrong");
  return at.norm() < 1e-6 ? 0 : 1;
}
