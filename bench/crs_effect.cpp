// crs-effect: how far the answer that takes UTM coordinates as Cartesian lands from the
// rigorous one (`crs`, the adjustment in the local frame), for a photo simulated in the
// geocentric frame (tests/support/geocentric_photo.hpp): the table of docs/geodesy.md.
//
//   crs-effect            the table (Markdown)
//   crs-effect --write D  also writes the simulated files of the 1:30 000 photo into D

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <string>

#include "support/geocentric_photo.hpp"

namespace {

using resection::test::ControlForm;

struct Case {
  const char* name;
  double height, side,
      f;  ///< flying height over the terrain [m], extent of the control [m], f [mm]
};

/// The centre and its a-priori σ along east, north, up of the file resected; false (with the
/// message on stderr) when it cannot be.
bool resect(const std::string& text, Eigen::Vector3d& centre, Eigen::Vector3d& sd) {
  const auto r = resection::test::resect_file_text(text);
  if (!r.ok) return std::fprintf(stderr, "%s\n", r.message.c_str()), false;
  centre = r.centre, sd = r.sd_enu;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const char* dir = argc == 3 && std::strcmp(argv[1], "--write") == 0 ? argv[2] : nullptr;
  // 500 km from the equator in zone 23S, half a degree west of its central meridian
  const double lat = -23.0, lon = -45.5, terrain = 800;
  const Case cases[] = {
      {"aerial 1:30 000 (f = 153 mm, 4590 m over the ground, 6 km)", 4590, 6000, 153.0},
      {"UAV (f = 8.8 mm, 100 m over the ground, 150 m)", 100, 150, 8.8}};
  std::printf(
      "| photo | naive: distance from the truth | ΔE ΔN Δh [m] | Δh / σh | rigorous: "
      "distance | σ E N h [m] |\n|---|---|---|---|---|---|\n");
  for (const Case& c : cases) {
    const auto g =
        resection::test::simulate_geocentric_photo(lat, lon, terrain, c.height, c.side, 4, c.f);
    const Eigen::Vector3d truth = resection::test::utm23s_of(g.camera);
    Eigen::Vector3d naive, rigorous, sd_naive, sd;
    if (!resect(simulated_file(g, ControlForm::utm_naive), naive, sd_naive) ||
        !resect(simulated_file(g, ControlForm::utm), rigorous, sd))
      return 1;
    const Eigen::Vector3d dn = naive - truth, dr = rigorous - truth;
    std::printf("| %s | %.3f m | %.3f %.3f %.3f | %.1f | %.4f m | %.3f %.3f %.3f |\n", c.name,
                dn.norm(), dn.x(), dn.y(), dn.z(), dn.z() / sd_naive.z(), dr.norm(), sd.x(), sd.y(),
                sd.z());
    if (dir != nullptr && c.height > 1000) {
      // the files get noise of σ = 3 µm (a fixed seed), as measured photo coordinates have
      auto noisy = g;
      std::mt19937 rng(1);
      std::normal_distribution<double> noise(0.0, 0.003);
      for (auto& x : noisy.photo) x += Eigen::Vector2d(noise(rng), noise(rng));
      for (const auto& [form, name] : {std::pair{ControlForm::utm, "aerial_utm.txt"},
                                       std::pair{ControlForm::latlon_dms, "aerial_latlon.txt"}}) {
        std::ofstream out(std::string(dir) + "/" + name);
        char head[400];
        std::snprintf(head, sizeof head,
                      "# A photo at 1:30 000 simulated in the geocentric frame (bench/crs_effect):"
                      "\n# the true projection centre is E %.4f m, N %.4f m, h %.4f m (UTM 23S)"
                      "\n# = latitude %.9f°, longitude %.9f° (SIRGAS 2000); the photo"
                      "\n# coordinates have simulated noise of σ = 3 µm.\n",
                      truth.x(), truth.y(), truth.z(), g.camera.x(), g.camera.y());
        out << head << simulated_file(noisy, form);
      }
    }
  }
  return 0;
}
