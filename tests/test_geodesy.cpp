// Ground control in a CRS (geodesy.hpp) against PROJ's command-line tools and the textbook
// formulas.

#include <catch2/catch.hpp>
#include <cstdio>
#include <resection/geodesy.hpp>
#include <resection/io.hpp>
#include <resection/resection.hpp>
#include <sstream>
#include <string>

#include "support/geocentric_photo.hpp"

using resection::geodesy::CrsSpec;
using resection::geodesy::LocalFrame;
using resection::test::geocentric_of;

namespace {

/// The three numbers a PROJ tool (cs2cs, cct) prints for one input line.
Eigen::Vector3d run_tool(const std::string& command, const Eigen::Vector3d& in) {
  char line[256];
  std::snprintf(line, sizeof line, "echo '%.12f %.12f %.12f' | %s", in.x(), in.y(), in.z(),
                command.c_str());
  FILE* p = popen(line, "r");
  REQUIRE(p != nullptr);
  Eigen::Vector3d out = Eigen::Vector3d::Constant(NAN);
  const int got = std::fscanf(p, "%lf %lf %lf", &out.x(), &out.y(), &out.z());
  pclose(p);
  REQUIRE(got == 3);
  return out;
}

const std::vector<Eigen::Vector3d> kLatLon = {
    {-23.0, -45.5, 800.0}, {-23.02, -45.47, 812.5}, {-22.97, -45.53, 790.1}};

/// The centre and the level attitude of a simulated file resected (resect_file_text()).
void resect_text(const std::string& text, Eigen::Vector3d* centre, Eigen::Vector3d* level_angles) {
  const auto r = resection::test::resect_file_text(text);
  INFO(r.message);
  REQUIRE(r.ok);
  *centre = r.centre;
  *level_angles = r.level_angles;
}

/// The reader's and the conversion's error for `text` (empty: none).
std::string error_of(const std::string& text) {
  std::istringstream in(text);
  resection::ReadResult r = resection::read_observations(in, "f.txt");
  if (!r.ok()) return r.error.what();
  auto local = resection::geodesy::to_local_frame(r.data, "f.txt");
  return local.ok() ? std::string() : local.error.what();
}

const char* const kRows =
    "f 153\napprox 448758 7456392 5400 0 0 30\n"
    "1 -10 -10 447000 7455000 800\n2 10 -10 450000 7455000 800\n3 10 10 450000 7458000 800\n"
    "4 -10 10 447000 7458000 800\n";

}  // namespace

TEST_CASE("UTM, latitude and longitude, geocentric: round trips against cs2cs") {
  const auto frame = LocalFrame::make({"EPSG:31983", "ellipsoidal"}, {}).frame;
  REQUIRE(frame == nullptr);  // no points: no centroid
  std::vector<Eigen::Vector3d> utm;
  for (const auto& p : kLatLon) utm.push_back(run_tool("cs2cs -d 6 EPSG:4989 EPSG:31983", p));
  const auto made = LocalFrame::make({"EPSG:31983", "ellipsoidal"}, utm);
  REQUIRE(made.frame != nullptr);
  const LocalFrame& f = *made.frame;
  for (std::size_t i = 0; i < utm.size(); ++i) {
    const Eigen::Vector3d local = f.to_local(utm[i]);
    const Eigen::Vector3d llh = f.geographic(local);
    CHECK(llh.x() == Approx(kLatLon[i].x()).margin(1e-8));  // 1 mm
    CHECK(llh.y() == Approx(kLatLon[i].y()).margin(1e-8));
    CHECK(llh.z() == Approx(kLatLon[i].z()).margin(1e-3));
    const Eigen::Vector3d back = f.to_crs(local);
    CHECK((back - utm[i]).norm() < 1e-6);
    // geocentric: cs2cs, and the textbook formula on GRS80
    const Eigen::Vector3d xyz = run_tool("cs2cs -d 6 EPSG:4989 EPSG:4978", kLatLon[i]);
    CHECK((f.geocentric(utm[i]) - xyz).norm() < 1e-3);
    CHECK((geocentric_of(kLatLon[i].x(), kLatLon[i].y(), kLatLon[i].z()) - xyz).norm() < 1e-3);
  }
}

TEST_CASE("the local frame is PROJ's topocentric frame at the centroid (cct)") {
  const auto made = LocalFrame::make({"EPSG:4989", ""}, kLatLon);
  REQUIRE(made.frame != nullptr);
  const LocalFrame& f = *made.frame;
  char topo[200];
  std::snprintf(topo, sizeof topo,
                "cct -d 6 +proj=topocentric +ellps=GRS80 +lat_0=%.12f "
                "+lon_0=%.12f +h_0=%.6f",
                f.origin().x(), f.origin().y(), f.origin().z());
  for (const auto& p : kLatLon) {
    const Eigen::Vector3d xyz = geocentric_of(p.x(), p.y(), p.z());
    const Eigen::Vector3d enu = run_tool(topo, xyz);
    CHECK((f.to_local(p) - enu).norm() < 1e-3);
  }
}

TEST_CASE("earth curvature: a point 2 km away on the ellipsoid lies 0.0785·K² m below the plane") {
  // Ghilani & Wolf, Elementary Surveying: the curvature correction C = 0.0785·K² m for a sight
  // of K km, 0.314 m at 2 km; here at latitude 45°, northwards, on the ellipsoid (h = 0)
  // of ETRS89 (GRS80).
  const auto made = LocalFrame::make({"EPSG:4937", ""}, {{45.0, 10.0, 0.0}});  // ETRS89;
  REQUIRE(made.frame != nullptr);
  const double M = resection::test::kGrs80A * (1 - 0.00669438) /
                   std::pow(1 - 0.00669438 * 0.5, 1.5);  // meridian radius at 45°
  const Eigen::Vector3d p = made.frame->to_local({45.0 + 2000 / M * 180 / M_PI, 10.0, 0.0});
  CHECK(p.y() == Approx(2000).margin(0.5));
  CHECK(std::round(-p.z() * 1000) / 1000 == Approx(0.314));
}

TEST_CASE("a photo simulated in the geocentric frame resects to its pose from UTM and lat/lon") {
  using resection::test::ControlForm;
  const auto g = resection::test::simulate_geocentric_photo(-23.0, -45.5, 800, 4590, 6000, 4, 153);
  const Eigen::Vector3d truth_utm = resection::test::utm23s_of(g.camera);
  Eigen::Vector3d centre, angles;
  resect_text(simulated_file(g, ControlForm::utm), &centre, &angles);
  CHECK((centre - truth_utm).norm() < 2e-3);
  CHECK(angles.x() == Approx(g.omega).margin(1e-6));
  CHECK(angles.y() == Approx(g.phi).margin(1e-6));
  CHECK(angles.z() == Approx(g.kappa).margin(1e-6));
  for (const auto form : {ControlForm::latlon, ControlForm::latlon_dms}) {
    Eigen::Vector3d llh, a;
    resect_text(simulated_file(g, form), &llh, &a);
    CHECK(llh.x() == Approx(g.camera.x()).margin(2e-8));
    CHECK(llh.y() == Approx(g.camera.y()).margin(2e-8));
    CHECK(llh.z() == Approx(g.camera.z()).margin(2e-3));
    CHECK((a - angles).norm() < 1e-7);
  }
  // UTM taken as Cartesian lands over a metre off, which the rigorous answer does not
  Eigen::Vector3d naive, unused;
  resect_text(simulated_file(g, ControlForm::utm_naive), &naive, &unused);
  CHECK((naive - truth_utm).norm() > 1.0);
}

namespace {

/// The meridian convergence [deg] `proj -V` gives at latitude, longitude [deg] for a projection.
double proj_convergence(const std::string& projection, double lat, double lon) {
  char line[300];
  std::snprintf(line, sizeof line, "echo '%.10f %.10f' | proj -V %s", lon, lat, projection.c_str());
  FILE* p = popen(line, "r");
  REQUIRE(p != nullptr);
  double gamma = NAN;
  char buf[256];
  while (std::fgets(buf, sizeof buf, p) != nullptr) {
    const std::string text(buf);
    const auto at = text.find('[');
    if (text.find("onvergence") != std::string::npos && at != std::string::npos)
      gamma = std::strtod(text.c_str() + at + 1, nullptr);
  }
  pclose(p);
  return gamma;
}

}  // namespace

TEST_CASE("the meridian convergence agrees with proj -V, on polar and south-oriented grids too") {
  struct Case {
    const char *crs, *projection;
    double lat, lon;
  };
  const Case cases[] = {
      {"EPSG:31983", "+proj=utm +zone=23 +south +ellps=GRS80", -23.0, -45.5},
      {"EPSG:3031", "+proj=stere +lat_0=-90 +lat_ts=-71 +lon_0=0 +datum=WGS84", -75.0, 30.0},
      {"EPSG:3413", "+proj=stere +lat_0=90 +lat_ts=70 +lon_0=-45 +datum=WGS84", 75.0, 30.0},
      {"EPSG:3995", "+proj=stere +lat_0=90 +lat_ts=71 +lon_0=0 +datum=WGS84", 75.0, 30.0},
      {"EPSG:32760", "+proj=utm +zone=60 +south +datum=WGS84", -17.0, 179.99},
  };
  for (const Case& c : cases) {
    // the CRS's coordinates of the point, by PROJ from latitude and longitude
    const auto geo = LocalFrame::make({"EPSG:4979", ""}, {{c.lat, c.lon, 0}});
    REQUIRE(geo.frame != nullptr);
    PJ_CONTEXT* ctx = proj_context_create();
    PJ* op = proj_create_crs_to_crs(ctx, "EPSG:4979", c.crs, nullptr);
    const PJ_COORD x = proj_trans(op, PJ_FWD, proj_coord(c.lat, c.lon, 0, 0));
    proj_destroy(op);
    proj_context_destroy(ctx);
    const auto made = LocalFrame::make({c.crs, "ellipsoidal"}, {{x.v[0], x.v[1], 0}});
    INFO(c.crs);
    REQUIRE(made.frame != nullptr);
    const double gamma = made.frame->convergence(Eigen::Vector3d::Zero()) * 180 / M_PI;
    CHECK(gamma == Approx(proj_convergence(c.projection, c.lat, c.lon)).margin(1e-6));
  }
}

TEST_CASE("points across the antimeridian are inside a zone that ends there") {
  // UTM 60S ends at 180°E: a point at 179.98°W lies 0.02° beyond, not 360° − 6°
  CHECK(resection::geodesy::detail::longitude_outside(-179.98, 174, 180) == Approx(0.02));
  CHECK(resection::geodesy::detail::longitude_outside(177, 174, 180) == 0);
  CHECK(resection::geodesy::detail::longitude_outside(-170, 170, -170) == 0);  // across it
  CHECK(resection::geodesy::detail::longitude_outside(0, 170, -170) == Approx(170));
  CHECK(resection::geodesy::detail::longitude_outside(-45, -48, -42) == 0);
}

TEST_CASE("to_local_frame() of data without records is an error, not a crash") {
  resection::ObservationFile data;
  data.crs.definition = "EPSG:4979";
  data.crs.line = 1;
  const auto local = resection::geodesy::to_local_frame(data, "f.txt");
  CHECK_FALSE(local.ok());
  CHECK_THAT(local.error.what(), Catch::StartsWith("f.txt:1:") && Catch::Contains("none"));
}

TEST_CASE("a problem whose control is still in its CRS is refused by the solver") {
  std::istringstream in(std::string("crs EPSG:31983\nheights ellipsoidal\n") + kRows);
  const resection::ReadResult r = resection::read_observations(in, "f.txt");
  REQUIRE(r.ok());
  const auto rep = resection::solve(r.data.problem, *r.data.approximation);
  CHECK(rep.status == resection::Status::invalid_input);
  CHECK_THAT(rep.message, Catch::Contains("EPSG:31983") && Catch::Contains("to_local_frame"));
}

TEST_CASE("the errors of a CRS name the line and what is wrong") {
  const std::string rows = kRows;
  CHECK_THAT(error_of("crs EPSG:99999\nheights ellipsoidal\n" + rows),
             Catch::StartsWith("f.txt:1:") && Catch::Contains("not a coordinate reference system"));
  CHECK_THAT(error_of("crs EPSG:31983\n" + rows),
             Catch::StartsWith("f.txt:1:") && Catch::Contains("has no height axis"));
  CHECK_THAT(error_of("crs EPSG:31983\nheights EPSG:3855\n" + rows),
             Catch::StartsWith("f.txt:2:") && Catch::Contains("us_nga_egm08_25.tif"));
  CHECK_THAT(error_of("crs EPSG:4979\nheights ellipsoidal\n" + rows),
             Catch::Contains("has heights of its own"));
  CHECK_THAT(error_of("heights ellipsoidal\n" + rows), Catch::Contains("there is no `crs` line"));
  // a point 1000 km east of the zone: outside its area of use
  std::string far = "crs EPSG:31983\nheights ellipsoidal\n" + rows;
  far.replace(far.find("450000 7458000"), 6, "1450000");
  CHECK_THAT(error_of(far), Catch::StartsWith("f.txt:7:") && Catch::Contains("point 3") &&
                                Catch::Contains("outside the area of use"));
  // the same with orthometric heights: the compound CRS made of the two has no area of use of
  // its own, its horizontal part's is taken
  std::string far_geoid = far;
  far_geoid.replace(far_geoid.find("heights ellipsoidal"), 19, "heights EPSG:5773");
  CHECK_THAT(error_of(far_geoid), Catch::StartsWith("f.txt:7:") && Catch::Contains("point 3") &&
                                      Catch::Contains("outside the area of use"));
  far_geoid.replace(0, far_geoid.find("f 153"), "crs EPSG:31983+5773\n");
  CHECK_THAT(error_of(far_geoid), Catch::StartsWith("f.txt:6:") && Catch::Contains("point 3") &&
                                      Catch::Contains("outside the area of use"));
  CHECK_THAT(error_of("crs EPSG:4989+5773\n" + rows),
             Catch::Contains("a compound CRS is a 2D horizontal CRS and a vertical one"));
  CHECK_THAT(error_of("crs EPSG:31983\nheights ellipsoidal\nfix kappa\n" + rows),
             Catch::Contains("`fix` with `crs`"));
  CHECK_THAT(error_of("crs EPSG:31983\nheights ellipsoidal\nf 153\napprox 23:00:00S 45:30:00W "
                      "5400 0 0 30\n1 -10 -10 447000 7455000 800\n2 10 -10 450000 7455000 800\n"
                      "3 10 10 450000 7458000 800\n"),
             Catch::Contains("not a geographic CRS"));
  CHECK_THAT(error_of("crs EPSG:4989\nf 153\n1 -10 -10 23:61:00S 45:30:00W 800\n"),
             Catch::StartsWith("f.txt:3:") && Catch::Contains("below 60"));
  CHECK(error_of("crs EPSG:31983\nheights EPSG:5773\n" + rows).empty());  // EGM96 is installed
  CHECK_THAT(error_of("crs EPSG:4989\nf 153\n1 -10 -10 -23:01:00S 45:30:00W 800\n"),
             Catch::StartsWith("f.txt:3:") && Catch::Contains("not both"));
  // hemisphere letters against the CRS's axes (EPSG:4989: latitude first)
  const std::string ll = "crs EPSG:4989\nf 153\napprox -23 -45.5 5400 0 0 30\n";
  CHECK_THAT(error_of(ll + "1 -10 -10 45:31:00W 23:01:00S 800\n2 10 -10 45:29:00W 23:01:00S "
                           "800\n3 10 10 45:29:00W 22:59:00S 800\n"),
             Catch::StartsWith("f.txt:4:") && Catch::Contains("is a longitude (E, W)") &&
                 Catch::Contains("Geodetic latitude"));
  CHECK_THAT(error_of(ll + "1 -10 -10 23:01:00S 45:31:00W 800\n2 10 -10 45:29:00W 23:01:00S "
                           "800\n3 10 10 22:59:00S 45:29:00W 800\n"),
             Catch::StartsWith("f.txt:5:") && Catch::Contains("point 2") &&
                 Catch::Contains("on another (line 4)"));
  // a plan's photo coordinates would be projected from the CRS's numbers: refused
  CHECK_THAT(error_of("crs EPSG:31983\nheights ellipsoidal\nf 153\nsigma 0.003\n"
                      "approx 448758 7456392 5400 0 0 30\ncolumns id X Y Z\n"
                      "1 447000 7455000 800\n2 450000 7455000 800\n3 450000 7458000 800\n"),
             Catch::Contains("a plan with `crs`"));
  // coordinates of another CRS: geocentric numbers for UTM ones
  CHECK_THAT(error_of("crs EPSG:4978\n" + rows),
             Catch::Contains("point 1") && Catch::Contains("far from the ground"));
}
