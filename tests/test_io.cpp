// io.hpp: the observation-file reader, every accepted variant and every error with its line.

#include <catch2/catch.hpp>
#include <cmath>
#include <resection/io.hpp>
#include <sstream>
#include <string>

#include "support/exercise.hpp"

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

TEST_CASE("reads the seed's exercise", "[io]") {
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
      "\xEF\xBB\xBF# the seed's table, as printed\r\n"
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
