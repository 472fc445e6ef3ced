// io.hpp: the observation-file reader, every accepted variant and every error with its line.

#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <resection/io.hpp>
#include <resection/io/lexer.hpp>
#include <resection/outliers.hpp>
#include <resection/solve.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/exercise.hpp"
#include "support/sanitizer.hpp"
#include "support/scenes.hpp"

using resection::parse_observations;
using resection::ReadError;

namespace {

const char* const kHeader =
    "f 153.010\n"
    "sigma 0.40\n"
    "approx 2400 4200 2800 0 0 30\n";
const char* const kPoints =
    "1   57.880    3.726  3027.941  4629.186  920.184\n"
    "2   76.097   48.110  2953.797  5222.251  903.042\n"
    "3  -15.803   58.601  1903.811  4765.178  905.396\n";

// Parses text and requires a parse error on `line` whose message contains `words`.
void expect_error(const std::string& text, int line, const std::string& words) {
  const auto r = parse_observations(text, "in.txt");
  INFO("text:\n" << text << "\nerror: " << r.error.what());
  REQUIRE_FALSE(r.ok());
  CHECK(r.error.kind == ReadError::Kind::parse);
  CHECK(r.error.line == line);
  CHECK(r.error.message.find(words) != std::string::npos);
  CHECK(r.error.what().rfind("in.txt:" + std::to_string(line) + ": ", 0) == 0);
}

}  // namespace

TEST_CASE("reads the seven-point exercise", "[io]") {
  const auto r = resection::read_observation_file(RESECTION_DATA_DIR "/exercise.txt");
  REQUIRE(r.ok());
  const auto& d = r.data;
  const auto expected = testdata::exercise_problem();
  CHECK(d.problem.interior.f == 153.010);
  CHECK(d.problem.interior.x0 == 0.0);
  CHECK(d.problem.sigma_given);
  CHECK(d.problem.image_sigma(0) == 0.40);
  CHECK(d.problem.image_sigma(1) == 0.40);
  REQUIRE(d.problem.points.size() == 7);
  for (std::size_t i = 0; i < 7; ++i) {
    CHECK(d.problem.points[i].id == expected.points[i].id);
    CHECK(d.problem.points[i].image == expected.points[i].image);
    CHECK(d.problem.points[i].ground == expected.points[i].ground);
    CHECK(d.problem.points[i].line > 0);
  }
  REQUIRE(d.approximation.has_value());
  CHECK(d.approximation->position.x() == 2400.0);
  CHECK(d.approximation->kappa == Approx(resection::deg_to_rad(30.0)));
}

TEST_CASE("decimal commas, tabs, CRLF, a byte-order mark and comments", "[io]") {
  const std::string text =
      "\xEF\xBB\xBF# the exercise's table, as printed\r\n"
      "f\t153,010\r\n"
      "pp 0,010 -0,020   # principal point\r\n"
      "sigma 0,40 0,30\r\n"
      "approx 2400 4200 2800 0 0 30\r\n"
      "\r\n"
      "1\t57,880\t3,726\t3027,941\t4629,186\t920,184\r\n"
      "2 76.097 48.110 2953.797 5222.251 903.042 # a trailing comment\r\n"
      "3 -15,803 +58.601 1903.811 4765.178 905.396\r\n";
  const auto r = parse_observations(text, "seed.txt");
  INFO(r.error.what());
  REQUIRE(r.ok());
  CHECK(r.data.problem.interior.f == 153.010);
  CHECK(r.data.problem.interior.x0 == 0.010);
  CHECK(r.data.problem.interior.y0 == -0.020);
  CHECK(r.data.problem.image_sigma(1) == 0.30);
  REQUIRE(r.data.problem.points.size() == 3);
  CHECK(r.data.problem.points[0].image(0) == 57.880);
  CHECK(r.data.problem.points[0].line == 7);
  CHECK(r.data.problem.points[2].image(0) == -15.803);
  CHECK(r.data.problem.points[2].image(1) == 58.601);
  CHECK(r.data.problem.points[1].ground(2) == 903.042);
}

TEST_CASE("without sigma the weights are unit weights", "[io]") {
  const auto r = parse_observations(std::string("f 150\napprox 0 0 1000 0 0 0\n") + kPoints, "x");
  REQUIRE(r.ok());
  CHECK_FALSE(r.data.problem.sigma_given);
  CHECK(r.data.problem.image_sigma(0) == 1.0);
  CHECK(r.data.problem.interior.x0 == 0.0);  // pp absent: 0 0
}

TEST_CASE("every error names its line", "[io]") {
  const std::string H = kHeader, P = kPoints;
  SECTION("missing f") {
    expect_error("sigma 0.4\napprox 0 0 1 0 0 0\n" + P, 5, "`f VALUE`");
  }
  SECTION("f <= 0") {
    expect_error("f 0\n" + P, 1, "must be > 0");
    expect_error("f -153.01\n" + P, 1, "must be > 0");
  }
  SECTION("a keyword given twice") {
    expect_error(H + "f 150\n" + P, 4, "`f` is given twice (first on line 1)");
    expect_error(H + P + "sigma 0.5\n", 7, "`sigma` is given twice (first on line 2)");
  }
  SECTION("wrong number of values") {
    expect_error("f 153 1\n" + P, 1, "`f` takes 1 value");
    expect_error("f 153\npp 0\n", 2, "`pp` takes 2 values");
    expect_error("f 153\nsigma 1 2 3\n", 2, "`sigma` takes 1 value");
    expect_error("f 153\napprox 1 2 3 4 5\n", 2, "`approx` takes 6 values");
    expect_error(H + "4 1 2 3 4\n", 4, "`4` is followed by 4 values");
    expect_error(H + "4 1 2 3 4 5 6\n", 4, "`4` is followed by 6 values");
  }
  SECTION("values that are not finite numbers") {
    expect_error("f abc\n", 1, "`abc`, is not a number");
    expect_error("f nan\n", 1, "is not a finite number");
    expect_error("f inf\n", 1, "is not a finite number");
    expect_error("f -inf\n", 1, "is not a finite number");
    expect_error("f 1e999\n", 1, "out of the range");
    expect_error("f " + std::string(400, '9') + "\n", 1, "out of the range");
    expect_error("f 1.5.3\n", 1, "more than one decimal separator");
    expect_error("f 1,5.3\n", 1, "more than one decimal separator");
    expect_error("f 0x10\n", 1, "is not a number");
    expect_error("f 12mm\n", 1, "is not a number");
    expect_error(H + "7 1 2 3 4 x\n", 4, "value 5 of point 7, `x`, is not a number");
  }
  SECTION("sigma <= 0") {
    expect_error("f 153\nsigma 0\n", 2, "must be > 0");
    expect_error("f 153\nsigma 0.4 -0.4\n", 2, "must be > 0");
  }
  SECTION("two points with the same id") {
    expect_error(H + P + "2 1 2 3 4 5\n", 7, "`2` is used twice: first on line 5, again on line 7");
    // The first error in file order wins, whether it is the duplicate or a later/earlier one.
    expect_error(H + P + "2 1 2 3 4 5\n9 1 2 3 4 x\n", 7, "`2` is used twice");
    expect_error(H + P + "9 1 2 3 4 x\n2 1 2 3 4 5\n", 7, "value 5 of point 9");
    expect_error(H + P + "3 1 2 3 4 5\n1 1 2 3 4 5\n", 7,
                 "`3` is used twice: first on line 6, again on line 7");
    expect_error(H + P + "2 1 2 3 4 5\n2 1 2 3 4 6\n", 7,
                 "`2` is used twice: first on line 5, again on line 7");
    expect_error(H + P + "7 1 2 3 4 5\n2 1 2 3 4 6\n7 1 2 3 4 6\n", 8,
                 "`2` is used twice: first on line 5, again on line 8");
  }
  SECTION("fewer than 3 points") {
    expect_error(H + "1 1 2 3 4 5\n2 1 2 3 4 6\n", 5, "only 2 points");
    expect_error(H + "1 1 2 3 4 5\n", 4, "only 1 point:");
  }
  SECTION("an empty file, or one without points") {
    expect_error("", 1, "empty");
    expect_error("\xEF\xBB\xBF", 1, "empty");
    expect_error(H, 3, "without any point rows");
    expect_error("# only a comment\n\n", 2, "without the principal distance");
  }
  SECTION("the approximation is optional") {
    const auto r = parse_observations("f 153\n" + P, "in.txt");
    REQUIRE(r.ok());
    CHECK_FALSE(r.data.approximation.has_value());
  }
  SECTION("misspelt keywords") {
    expect_error("sigmaa 0.40\n", 1, "did you mean `sigma`?");
    expect_error("aprox 2400 4200 2800 0 0 30\n", 1, "did you mean `approx`?");
    expect_error("F 153.01\n", 1, "did you mean `f`?");
    expect_error(std::string(kHeader) + "2 76.097 48.110 2953.797 5222.251\n", 4,
                 "is followed by 4 values (a misspelt keyword, or a value missing?)");
    expect_error("focal 153.01\n", 1, "is followed by 1 value (a misspelt keyword");
  }
  SECTION("binary data, control characters, lone CR, invalid UTF-8, long lines") {
    expect_error(H + std::string("1 2\0 3", 6) + "\n", 4, "NUL byte");
    expect_error("f 153\r1 2 3 4 5 6\n", 1, "carriage return");
    expect_error("f 153\n\x01\x02\x03\n", 2, "control character (0x01)");
    expect_error("f 153\n\xFF\xFE garbage\n", 2, "not valid UTF-8");
    expect_error("f 153\n\xC3\x28 1 2 3 4 5\n", 2, "not valid UTF-8");
    expect_error(H + std::string(5'000'000, '7') + "\n", 4, "longer than 4096 bytes");
  }
}

TEST_CASE("the last line needs no line feed, even when it is the first point row", "[io]") {
  // Found by fuzz_reader: the reader sized its point vector from the text after the first row
  // and counted from one byte past the end when that row was the unterminated last line.
  expect_error(std::string(kHeader) + "1 57.880 3.726 3027.941 4629.186 920.184", 4,
               "only 1 point");
  const auto r = parse_observations(std::string(kHeader) + kPoints + "4 1 2 3 4 5", "in.txt");
  REQUIRE(r.ok());
  CHECK(r.data.problem.points.size() == 4);
  CHECK(r.data.problem.points.back().line == 7);
}

TEST_CASE("a point id that looks like a keyword is refused, unless quoted", "[io]") {
  // A calibration line in another format's words has as many fields as a point row: it must not
  // become a control point at ground (0, 0, 0).
  const std::string H(kHeader);
  expect_error(H + "distortion 0.0001 0 0 0 0\n" + kPoints, 4,
               "a point row with the id `distortion`, but `distortion` names a camera parameter "
               "in other calibration formats; this format gives it by `radial K1 K2 K3`");
  expect_error(H + "k1 -2.5e-5 0 0 0 0\n" + kPoints, 4, "the id `k1`");
  expect_error(H + "fx: 3500 0 0 0 0\n" + kPoints, 4, "the id `fx:`");
  expect_error(H + "distortion_coefficients 1e-5 0 0 0 0\n" + kPoints, 4, "`distortion` names");
  expect_error(H + "fx 3500 0 0 0 0\n" + kPoints, 4, "gives it by `f` [mm]");
  expect_error(H + "Kappa 1 2 3 4 5\n" + kPoints, 4, "`approx X0 Y0 Z0 omega phi kappa`");
  // A misspelt keyword with five values.
  expect_error(H + "radiall 1e-5 0 0 0 0\n" + kPoints, 4, "looks like the keyword `radial`");

  // Ids that are points: survey names beside the list, and any id in double quotes.
  const auto r = parse_observations(
      H + "P1 1 2 3 4 5\nB2 1 2 3 4 5\nK101 1 2 3 4 5\n\"k1\" 1 2 3 4 5\nK1 1 2 3 4 5\n" +
          "Image1 1 2 3 4 5\nLocal 1 2 3 4 5\nEnigma 1 2 3 4 5\nCX 1 2 3 4 5\n" + kPoints,
      "x");
  REQUIRE(r.ok());
  CHECK(r.data.problem.points[0].id == "P1");
  CHECK(r.data.problem.points[2].id == "K101");
  CHECK(r.data.problem.points[3].id == "k1");
  // The quotes are not part of the id: "7" and 7 are the same point.
  expect_error(H + kPoints + "\"3\" 1 2 3 4 5\n", 7, "point id `3` is used twice");
}

TEST_CASE("UTF-8 point ids are accepted", "[io]") {
  const auto r =
      parse_observations(std::string(kHeader) + "Ponto-\xC3\xA9 1 2 3 4 5\n" + kPoints, "x");
  REQUIRE(r.ok());
  CHECK(r.data.problem.points[0].id == "Ponto-\xC3\xA9");
}

TEST_CASE("a file that cannot be read is an I/O error", "[io]") {
  const auto r = resection::read_observation_file("/nonexistent/dir/file.txt");
  REQUIRE_FALSE(r.ok());
  CHECK(r.error.kind == ReadError::Kind::io);
  CHECK(r.error.what().find("/nonexistent/dir/file.txt: cannot open") == 0);
  const auto d = resection::read_observation_file(RESECTION_DATA_DIR);
  CHECK(d.error.kind == ReadError::Kind::io);
}

TEST_CASE("read_observations reads a stream", "[io]") {
  std::istringstream in(std::string(kHeader) + kPoints);
  const auto r = resection::read_observations(in, "<stdin>");
  REQUIRE(r.ok());
  CHECK(r.data.problem.points.size() == 3);
}

TEST_CASE("camera and observation keywords", "[io]") {
  const std::string H = kHeader;
  SECTION("distortion, sigma_ground, prior, fix, estimate") {
    const auto r = parse_observations(H +
                                          "radial 1e-5 -2e-8\n"
                                          "decentering 3e-6 -4e-6\n"
                                          "affinity 1e-4 2e-4\n"
                                          "sigma_ground 0.5 0.5 0.8\n"
                                          "prior 2410 - 2790 0 - 30\n"
                                          "prior_sigma 5 - 5 0.1 - 0.2\n"
                                          "fix omega\n"
                                          "estimate f K1\n" +
                                          kPoints,
                                      "in.txt");
    REQUIRE(r.ok());
    const auto& p = r.data.problem;
    CHECK(p.interior.K1 == 1e-5);
    CHECK(p.interior.K2 == -2e-8);
    CHECK(p.interior.K3 == 0);
    CHECK(p.interior.P2 == -4e-6);
    CHECK(p.interior.B2 == 2e-4);
    CHECK(p.ground_sigma.z() == 0.8);
    CHECK(p.prior(0) == 2410);
    CHECK(std::isnan(p.prior(1)));
    CHECK_THAT(p.prior(5), Catch::Matchers::WithinAbs(resection::deg_to_rad(30.0), 1e-15));
    CHECK_THAT(p.prior_sigma(5), Catch::Matchers::WithinAbs(resection::deg_to_rad(0.2), 1e-15));
    CHECK(p.fixed[resection::kOmega]);
    CHECK_FALSE(p.fixed[resection::kPhi]);
    CHECK(p.estimate[resection::kF]);
    CHECK(p.estimate[resection::kK1]);
    CHECK_FALSE(p.estimate[resection::kK2]);
  }
  SECTION("columns, per-point weights and use") {
    const auto r = parse_observations(H + "columns id x y X Y Z sx sy rxy sX sY sZ use\n"
                                          "1 57.880 3.726 3027.941 4629.186 920.184 0.3 0.5 0.2 "
                                          "0.1 0.1 0.2 control\n"
                                          "2 76.097 48.110 2953.797 5222.251 903.042 - - - - - - "
                                          "check\n"
                                          "3 -15.803 58.601 1903.811 4765.178 905.396 - - - 0 0 "
                                          "0 control\n"
                                          "4 -14.876 86.594 1730.967 5061.563 911.622 - - - - - - "
                                          "off\n"
                                          "5 -53.442 -28.298 2039.821 3603.992 918.265 - - - - - - "
                                          "control\n"
                                          "6 -104.090 6.251 1298.400 3665.744 935.397 - - - - - - "
                                          "control\n",
                                      "in.txt");
    REQUIRE(r.ok());
    const auto& p = r.data.problem;
    REQUIRE(p.points.size() == 4);
    REQUIRE(p.check_points.size() == 1);
    REQUIRE(r.data.off_points.size() == 1);
    CHECK(r.data.uses.size() == 6);
    CHECK(p.points[0].sigma == Eigen::Vector2d(0.3, 0.5));
    CHECK(p.points[0].rho == 0.2);
    CHECK(p.points[0].ground_sigma == Eigen::Vector3d(0.1, 0.1, 0.2));
    CHECK(std::isnan(p.points[2].sigma(0)));
    CHECK(p.check_points[0].id == "2");
    CHECK(p.points[1].ground_sigma == Eigen::Vector3d::Zero());
    CHECK(resection::image_covariance(p, 2).isApprox(0.16 * Eigen::Matrix2d::Identity()));
  }
  SECTION("columns in another order: the id need not come first") {
    // The exercise's rows with the columns X Y Z use x id y: every field where `columns` says.
    const auto expected = testdata::exercise_problem();
    std::string text = H + "columns X Y Z use x id y\n";
    for (const auto& pt : expected.points)
      text += std::to_string(pt.ground(0)) + " " + std::to_string(pt.ground(1)) + " " +
              std::to_string(pt.ground(2)) + " control " + std::to_string(pt.image(0)) + " " +
              pt.id + " " + std::to_string(pt.image(1)) + "\n";
    const auto r = parse_observations(text, "in.txt");
    REQUIRE(r.ok());
    REQUIRE(r.data.problem.points.size() == expected.points.size());
    for (std::size_t i = 0; i < expected.points.size(); ++i) {
      const auto& p = r.data.problem.points[i];
      CHECK(p.id == expected.points[i].id);
      CHECK(p.image.isApprox(expected.points[i].image, 1e-9));
      CHECK(p.ground.isApprox(expected.points[i].ground, 1e-9));
    }
    // An error names the value by its place among the row's values (the id not counted), and
    // the id comes from the id column.
    expect_error(H + "columns x id y X Y Z\n1.0 P7 2.0 3 4 abc\n", 5,
                 "value 5 of point P7, `abc`, is not a number (column Z)");
    expect_error(H + "columns x id y X Y Z\n1 P 2 3 4 5\n1 Q 2 3 4 5\n1 P 2 3 4 5\n", 7,
                 "point id `P` is used twice: first on line 5");
  }
  SECTION("pixel coordinates") {
    const auto r = parse_observations(
        "f 35\nsigma 0.5\nimage 6000 4000 0.004\ncolumns id x y X Y Z sx sy\n"
        "a 3000 2000 1 2 3 - -\nb 0 0 4 5 6 1 2\nc 6000 4000 7 8 9 - -\n",
        "in.txt");
    REQUIRE(r.ok());
    const auto& p = r.data.problem;
    CHECK(p.image_sigma == Eigen::Vector2d(0.002, 0.002));
    CHECK(p.points[0].image == Eigen::Vector2d(0, 0));
    CHECK(p.points[1].image == Eigen::Vector2d(-12, 8));  // top-left corner: x < 0, y > 0
    CHECK(p.points[2].image == Eigen::Vector2d(12, -8));
    CHECK(p.points[1].sigma == Eigen::Vector2d(0.004, 0.008));
    REQUIRE(r.data.pixels.has_value());
    CHECK(r.data.pixels->pixel(p.points[1].image).isApprox(Eigen::Vector2d(0, 0)));
  }
  SECTION("errors") {
    expect_error(H + "radial\n", 4, "`radial` takes 1 to 3 values");
    expect_error(H + "decentering 1\n", 4, "`decentering` takes 2 values");
    expect_error(H + "image 100 0 0.01\n", 4, "must be > 0");
    expect_error(H + "sigma_ground 1 2\n", 4, "`sigma_ground` takes 1 value");
    expect_error(H + "sigma_ground -1\n", 4, "must be >= 0");
    expect_error(H + "prior 1 2 3 4 5 6\n" + kPoints, 4, "`prior` needs `prior_sigma`");
    expect_error(H + "prior 1 2 3 4 5 6\nprior_sigma 1 1 1 0 1 1\n" + kPoints, 5,
                 "standard deviation of omega must be > 0");
    expect_error(H + "prior 1 2 3 4 5 6\nprior_sigma 1 - 1 1 1 1\n" + kPoints, 4,
                 "prior on Y0 needs both");
    expect_error("f 153\nfix kappa\n" + std::string(kPoints), 2, "add an `approx` line");
    expect_error(H + "fix kapa\n", 4, "unknown parameter `kapa`");
    expect_error(H + "fix X0 X0\n", 4, "named twice");
    expect_error(H + "estimate K4\n", 4, "unknown parameter `K4`");
    expect_error(H + "columns id x y X Y\n", 4, "must name `Z`");
    expect_error(H + "columns id x y X Y Z q\n", 4, "unknown column `q`");
    expect_error(H + "columns id x y X Y Z sy\n", 4, "`sy` needs `sx`");
    expect_error(H + kPoints + "columns id x y X Y Z sx\n", 7, "before the point rows");
    expect_error(H + "columns id x y X Y Z sx sy\n7 1 2 3 4 5 0 1\n", 5, "sx must be > 0");
    expect_error(H + "columns id x y X Y Z rxy sx\n7 1 2 3 4 5 1 1\n", 5, "rxy must lie in");
    expect_error(H + "columns id x y X Y Z sX sY sZ\n7 1 2 3 4 5 1 -1 1\n", 5, "sY must be >= 0");
    expect_error(H + "columns id x y X Y Z sx sy\n7 1 2 3 4 5 1 -\n", 5, "both sx and sy");
    expect_error(H + "columns id x y X Y Z use\n7 1 2 3 4 5 maybe\n", 5,
                 "`control`, `check` or `off`");
    expect_error(H + "columns id x y X Y Z use\n7 1 2 3 4 5\n", 5, "has 7 fields");
    expect_error(H + "columns id x y X Y Z use\n1 1 2 3 4 5 check\n2 1 2 3 4 6 control\n"
                     "3 1 2 3 4 7 control\n",
                 7, "only 2 points used as control");
  }
}

TEST_CASE("the same scene in pixels and in mm gives the same answer", "[io][solve]") {
  // A near-vertical scene through a lens with radial and decentering distortion.
  auto s = testdata::near_vertical(12, 17, 0.004);
  auto& io = s.problem.interior;
  io.K1 = 3e-9, io.P1 = 2e-7;
  const resection::Collinearity<double> cam(s.truth, io);
  std::mt19937 rng(2);
  std::normal_distribution<double> G(0, 0.004);
  for (auto& p : s.problem.points) p.image = cam(p.ground) + Eigen::Vector2d(G(rng), G(rng));
  const resection::PixelGrid grid{11500, 11500, 0.02};
  std::ostringstream head, mm, px;
  head.precision(17);
  mm.precision(17);
  px.precision(17);
  head << "f " << io.f << "\npp " << io.x0 << " " << io.y0 << "\nradial " << io.K1
       << "\ndecentering " << io.P1 << " 0\napprox " << s.approximation.position.transpose() << " "
       << resection::rad_to_deg(s.approximation.omega) << " "
       << resection::rad_to_deg(s.approximation.phi) << " "
       << resection::rad_to_deg(s.approximation.kappa) << "\n";
  mm << head.str() << "sigma 0.004\n";
  px << head.str() << "sigma 0.2\nimage 11500 11500 0.02\n";
  for (const auto& p : s.problem.points) {
    const Eigen::Vector2d cr = grid.pixel(p.image);
    mm << p.id << " " << p.image.transpose() << " " << p.ground.transpose() << "\n";
    px << p.id << " " << cr.transpose() << " " << p.ground.transpose() << "\n";
  }
  const auto a = parse_observations(mm.str(), "mm.txt");
  const auto b = parse_observations(px.str(), "px.txt");
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  const auto ra = resection::solve(a.data.problem, *a.data.approximation);
  const auto rb = resection::solve(b.data.problem, *b.data.approximation);
  REQUIRE(ra.status == resection::Status::converged);
  REQUIRE(rb.status == resection::Status::converged);
  CHECK((ra.estimate.position - rb.estimate.position).norm() < 1e-6);
  CHECK(std::abs(ra.estimate.kappa - rb.estimate.kappa) < 1e-10);
  CHECK_THAT(ra.precision.vtpv, Catch::Matchers::WithinRel(rb.precision.vtpv, 1e-6));
  CHECK((ra.precision.std_dev - rb.precision.std_dev).cwiseAbs().maxCoeff() < 1e-6);
  // And it is the truth within the noise.
  CHECK((ra.estimate.position - s.truth.position).norm() <
        5 * ra.precision.std_dev.head<3>().norm());
}

TEST_CASE("a file of several images: photo blocks, shared lines, overrides", "[io][images]") {
  const std::string shared = "f 153.010\nsigma 0.40\n";                                 // lines 1-2
  const std::string rows = kPoints;                                                     // 3 rows
  const std::string text = shared + "photo A\napprox 2400 4200 2800 0 0 30\n" + rows +  // 3-7
                           "photo B  # the second image\nsigma 0.8\n" + rows +          // 8-12
                           "photo C\n" + rows;                                          // 13-16
  const auto r = resection::parse_images(text, "f.txt");
  REQUIRE(r.ok());
  REQUIRE(r.images.size() == 3);
  CHECK(r.images[0].name == "A");
  CHECK(r.images[0].line == 3);
  CHECK(r.images[1].name == "B");
  CHECK(r.images[1].line == 8);
  CHECK(r.images[2].line == 13);
  for (const auto& img : r.images) REQUIRE(img.read.ok());
  const auto& a = r.images[0].read.data;
  CHECK(a.approximation.has_value());
  CHECK(a.problem.image_sigma(0) == 0.40);
  CHECK(a.problem.points.front().line == 5);
  // Each image is what the file of that image alone gives (lines aside).
  const auto alone = parse_observations(shared + "approx 2400 4200 2800 0 0 30\n" + rows, "a");
  REQUIRE(alone.ok());
  REQUIRE(a.problem.points.size() == alone.data.problem.points.size());
  for (std::size_t i = 0; i < a.problem.points.size(); ++i) {
    CHECK(a.problem.points[i].image == alone.data.problem.points[i].image);
    CHECK(a.problem.points[i].ground == alone.data.problem.points[i].ground);
  }
  const auto& b = r.images[1].read.data;
  CHECK(b.problem.image_sigma(0) == 0.8);  // the block's override
  CHECK_FALSE(b.approximation.has_value());
  CHECK(b.problem.points.back().line == 12);
  CHECK(r.images[2].read.data.problem.image_sigma(0) == 0.40);  // not B's

  SECTION("a file without photo lines is one image") {
    const auto one = resection::parse_images(std::string(kHeader) + kPoints, "one.txt");
    REQUIRE(one.ok());
    REQUIRE(one.images.size() == 1);
    CHECK(one.images[0].line == 0);
    CHECK(one.images[0].name == "one.txt");
  }
  SECTION("a bad block is that image's error; the others are read") {
    const std::string bad =
        shared + "photo A\n" + rows + "photo B\n1 2 3\n" + rows + "photo C\n" + "1 1 2 3 4 5\n";
    const auto m = resection::parse_images(bad, "m.txt");
    REQUIRE(m.ok());
    REQUIRE(m.images.size() == 3);
    CHECK(m.images[0].read.ok());
    REQUIRE_FALSE(m.images[1].read.ok());
    CHECK(m.images[1].read.error.line == 8);
    CHECK(m.images[1].read.error.message.find("a point row has 6 fields") != std::string::npos);
    REQUIRE_FALSE(m.images[2].read.ok());
    CHECK(m.images[2].read.error.line == 13);
    CHECK(m.images[2].read.error.message.find("only 1 point") != std::string::npos);
  }
  SECTION("errors of the file as a whole") {
    auto whole = [](const std::string& t, int line, const std::string& words) {
      const auto m = resection::parse_images(t, "w.txt");
      INFO(t << "\n-> " << m.error.what());
      REQUIRE_FALSE(m.ok());
      CHECK(m.images.empty());
      CHECK(m.error.line == line);
      CHECK(m.error.message.find(words) != std::string::npos);
    };
    whole(shared + "photo A\n" + rows + "photo A\n" + rows, 7, "photo `A` is given twice");
    whole(shared + "photo\n" + rows, 3, "`photo` takes 1 value");
    whole(shared + "photo A B\n" + rows, 3, "`photo` takes 1 value");
    whole("f 0\nphoto A\n" + rows, 1, "must be > 0");
    whole(shared + "approx 2400 4200 2800 0 0 30\nphoto A\n" + rows, 3,
          "`approx` belongs to an image");
    whole(shared + rows + "photo A\n" + rows, 3, "a point row (`1` …) belongs to an image");
    whole(shared + "photo A\x01\n" + rows, 3, "control character");
  }
  SECTION("ids are unique within an image, not across images") {
    const auto m = resection::parse_images(
        shared + "photo A\n" + rows + "photo B\n" + rows + "3 1 2 3 4 5\n", "d.txt");
    REQUIRE(m.ok());
    CHECK(m.images[0].read.ok());
    REQUIRE_FALSE(m.images[1].read.ok());
    CHECK(m.images[1].read.error.line == 11);
    CHECK(m.images[1].read.error.message.find("`3` is used twice: first on line 10") !=
          std::string::npos);
  }
}

namespace {

// A seeded scene for the wrong-unit property test, as a user would write it: kind 0 a
// near-vertical aerial photo, 1 an oblique one (relief up to 10 % of the flying height), 2 a
// terrestrial photo of a facade whose points stand up to 15 % of their distance in front of or
// behind the wall (a flat facade fits a mirrored scene exactly: no data can tell); 6–25 points,
// σ = 5 µm. Returns the points as (x, y [mm], X, Y, Z [m]) with f [mm].
struct UserScene {
  double f = 0;
  std::vector<std::array<double, 5>> rows;
};

UserScene user_scene(int kind, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1, 1), P(0, 1);
  std::normal_distribution<double> G;
  UserScene s;
  s.f = kind == 2 ? 35 : 153;
  resection::ExteriorOrientation<double> eo;
  const double deg = resection::deg_to_rad(1.0);
  if (kind == 2) {
    eo.omega = (90 + 15 * U(rng)) * deg, eo.phi = 15 * U(rng) * deg, eo.kappa = 5 * U(rng) * deg;
    eo.position << 300 * U(rng), -20 - 60 * P(rng), 1.6;
  } else {
    const double tilt = kind == 0 ? 3 : 50;
    eo.omega = tilt * U(rng) * deg, eo.phi = (kind == 0 ? 3 : 20) * U(rng) * deg;
    eo.kappa = 180 * U(rng) * deg;
    eo.position << 5e5 + 1e3 * U(rng), 7e6 + 1e3 * U(rng), 500 + 2500 * P(rng);
  }
  const Eigen::Matrix3d M = resection::rotation_matrix(eo.omega, eo.phi, eo.kappa);
  const double relief = (kind == 2 ? 0.05 + 0.1 * P(rng) : 0.1 * P(rng));
  const double format = kind == 2 ? 18 : 110;  // half the photo's width [mm]
  const int n = 6 + int(rng() % 20);
  while (int(s.rows.size()) < n) {
    const Eigen::Vector3d ray =
        M.transpose() * Eigen::Vector3d(format * U(rng), 0.8 * format * U(rng), -s.f).normalized();
    Eigen::Vector3d X;
    if (kind == 2) {  // the wall Y = 0, points in front of and behind it
      if (ray.y() < 1e-3) continue;
      const double depth = -eo.position.y();
      X = eo.position + ((relief * depth * U(rng) - eo.position.y()) / ray.y()) * ray;
      if (X.z() < 0) continue;
    } else {  // terrain around Z = 0
      if (ray.z() > -1e-3) continue;
      const double h = eo.position.z();
      X = eo.position + ((relief * h * U(rng) - h) / ray.z()) * ray;
    }
    const Eigen::Vector2d x =
        resection::project(eo, resection::InteriorOrientation<double>{s.f, 0, 0}, X) +
        0.005 * Eigen::Vector2d(G(rng), G(rng));
    s.rows.push_back({x.x(), x.y(), X.x(), X.y(), X.z()});
  }
  return s;
}

// The scene as a file, with a user's mistake: "EN" (E and N swapped), "xy" (x and y swapped),
// "f_um" (f in µm), "f_cm" (f in cm), "f_px" (f in pixels of 5 µm), "pixel_um" (a pixel file
// with its pixel size in µm), or "" (none); with `sigma` (the measurements' 5 µm) or without.
std::string user_file(const UserScene& s, const std::string& mistake, bool sigma) {
  const bool pixels = mistake == "pixel_um";
  std::ostringstream out;
  out.precision(10);
  const double f = mistake == "f_um"   ? s.f * 1000
                   : mistake == "f_cm" ? s.f / 10
                   : mistake == "f_px" ? s.f / 0.005
                                       : s.f;
  out << "f " << f << "\n";
  if (sigma) out << "sigma " << (pixels ? 1 : 0.005) << "\n";
  if (pixels) out << "image 8000 6000 5\n";  // 8000 × 6000 px of 5 µm, written as 5 (mm)
  for (std::size_t i = 0; i < s.rows.size(); ++i) {
    auto r = s.rows[i];
    if (mistake == "EN") std::swap(r[2], r[3]);
    if (mistake == "xy") std::swap(r[0], r[1]);
    if (pixels) r[0] = r[0] / 0.005 + 4000, r[1] = 3000 - r[1] / 0.005;
    out << "P" << i + 1 << ' ' << r[0] << ' ' << r[1] << ' ' << r[2] << ' ' << r[3] << ' ' << r[4]
        << '\n';
  }
  return out.str();
}

// What `resect FILE` ends with: 2 (refused), 0 (usable) or 1; the CLI's plain run (jobs.hpp).
int plain_exit(const std::string& text) {
  const auto read = parse_observations(text, "scene.txt");
  if (!read.ok()) return 2;
  resection::Options<double> options;
  options.allow_upward_view = read.data.allow_upward_view;
  auto report = read.data.approximation
                    ? resection::solve(read.data.problem, *read.data.approximation, options)
                    : resection::solve(read.data.problem, options);
  resection::reject_spoilt_fit(read.data.problem, options, resection::QualityOptions<double>(),
                               report);
  return report.usable() ? 0 : 1;
}

}  // namespace

TEST_CASE("a user's mistake of units or columns never ends in a usable answer",
          "[io][plausibility][monte_carlo]") {
  // With `sigma` a mistake fits far worse than σ says; without it no test can say so, and the
  // plausibility of the field of view, of the camera's place and of the fit's scale must.
  std::mt19937 rng(1717);
  const char* mistakes[] = {"EN", "xy", "f_um", "f_cm", "f_px", "pixel_um"};
  int clean_ok = 0, scenes = 0;
  // 300 scenes; under ASan 3 (each swapped file runs the closed-form start's every triple)
  const int count = testdata::kSceneShare > 1 ? 3 : 300;
  for (int t = 0; t < count; ++t) {
    const int kind = t % 3;
    const UserScene s = user_scene(kind, rng);
    for (const bool sigma : {true, false}) {
      ++scenes;
      clean_ok += plain_exit(user_file(s, "", sigma)) == 0;
      for (const char* m : mistakes) {
        const int code = plain_exit(user_file(s, m, sigma));
        INFO("scene " << t << " (kind " << kind << ", n " << s.rows.size() << "), mistake " << m
                      << (sigma ? "" : ", no sigma"));
        CHECK(code != 0);
      }
    }
  }
  // the same scenes without the mistake are answered
  CHECK(clean_ok >= scenes * 98 / 100);
}

TEST_CASE("d:m:s in its forms, and what is not one") {
  double deg = 0;
  std::string why;
  using resection::detail::parse_dms;
  CHECK((parse_dms("23:01:37.5S", deg, &why) && deg == Approx(-(23 + 1 / 60.0 + 37.5 / 3600))));
  CHECK((parse_dms("23\xC2\xB0"
                   "01\xE2\x80\xB2"
                   "37.5\xE2\x80\xB3S",
                   deg, &why) &&
         deg == Approx(-(23 + 1 / 60.0 + 37.5 / 3600))));
  CHECK((parse_dms("23\xC2\xB0"
                   "01'37.5\"W",
                   deg, &why) &&
         deg < -23));
  CHECK((parse_dms("-0:30:00", deg, &why) && deg == Approx(-0.5)));
  CHECK((parse_dms("45:30:00E", deg, &why) && deg == Approx(45.5)));
  CHECK((parse_dms("+45:30:00", deg, &why) && deg == Approx(45.5)));
  for (const char* bad :
       {"23:60:00", "23:00:60", "23.5:00:00", "23:01", "-23:00:00S", ":01:02", "23:01:02X"}) {
    why.clear();
    CHECK_FALSE(parse_dms(bad, deg, &why));
    CHECK_FALSE(why.empty());
  }
  why.clear();
  CHECK_FALSE(parse_dms("23.5", deg, &why));  // a number, not a d:m:s
  CHECK(why.empty());
}
