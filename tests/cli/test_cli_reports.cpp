// The CLI's writers on what they are given (src/cli/json_report.hpp, csv_report.hpp, text.hpp,
// settings.hpp): the points' JSON written as text against nlohmann's, names that are not UTF-8,
// CSV fields that a spreadsheet would run, option values that are not finite numbers.

#include <CLI/CLI.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <resection/io.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "csv_report.hpp"
#include "jobs.hpp"
#include "json_report.hpp"
#include "settings.hpp"

namespace {

/// The file `name` of data/ read and solved the way resect solves it with `s`.
struct Solved {
  resection::ReadResult read;
  resect::Job job;
  Solved(const std::string& name, const resect::Settings& s)
      : read(resection::read_observation_file(std::string(RESECTION_DATA_DIR) + "/" + name)) {
    REQUIRE(read.ok());
    job.file = name;
    job.data = &read.data;
    resect::solve_job(job, s);
  }
};

/// The whole report as one nlohmann object, its points built by DomSink: the reference.
nlohmann::ordered_json reference(const Solved& x) {
  auto j = resect::json_report(x.job.label(), nlohmann::ordered_json::object(), *x.job.data,
                               x.job.out());
  const resect::PointsJson points(*x.job.data, x.job.out());
  nlohmann::ordered_json all = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < points.size(); ++k) {
    resect::DomSink sink;
    points.write(k, sink);
    all.push_back(sink.result());
  }
  j["points"] = all;
  return j;
}

}  // namespace

TEST_CASE("TextSink writes what nlohmann writes, point by point and as a whole", "[cli]") {
  resect::Settings plain;
  resect::Settings robust;
  robust.robust = "danish";
  const std::pair<const char*, const resect::Settings*> cases[] = {
      {"exercise.txt", &plain},           // mm, quality control
      {"selfcal_pixels.txt", &plain},     // pixels (vx_px), check points, self-calibration
      {"exercise_ground.txt", &plain},    // weighted ground control (X_adjusted …)
      {"exercise_blunder.txt", &robust},  // robust weights, a rejected point
      {"collinear.txt", &plain},          // unusable: nulls
  };
  for (const auto& [name, settings] : cases) {
    INFO(name);
    const Solved x(name, *settings);
    const auto whole = reference(x);
    for (const int indent : {-1, 2}) {
      std::ostringstream text;
      auto head = whole;
      head.erase("points");
      resect::write_json_report(text, head, *x.job.data, x.job.out(), indent);
      CHECK(text.str() == resect::json_text(whole, indent));
    }
  }
  // Strings that need escapes, numbers at the edges of the fixed layout, non-finite values.
  resect::DomSink dom;
  std::string text;
  resect::TextSink sink(text, 2, 0);
  const double values[] = {0.0,
                           -0.0,
                           1e-5,
                           1e-4,
                           123456789012345.0,
                           1e16,
                           -2.5e-300,
                           std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity(),
                           0.1 + 0.2};
  const std::string keys[] = {"a", "b", "c", "d", "e", "f", "g", "h", "i", "j"};
  for (std::size_t i = 0; i < std::size(values); ++i) {
    dom.number(keys[i].c_str(), values[i]);
    sink.number(keys[i].c_str(), values[i]);
  }
  dom.text("id", "a\"b\\c\td\x01");
  sink.text("id", "a\"b\\c\td\x01");
  dom.object("o", [](auto& inner) { inner.integer("n", -7); });
  sink.object("o", [](auto& inner) { inner.integer("n", -7); });
  dom.object("empty", [](auto&) {});
  sink.object("empty", [](auto&) {});
  sink.close();
  CHECK(text == resect::json_text(dom.result(), 2));
}

TEST_CASE("displayable(): names that are not UTF-8 stay legible and valid", "[cli]") {
  CHECK(resect::displayable("data/exercise.txt") == "data/exercise.txt");
  CHECK(resect::displayable("ação/ñ.txt") == "ação/ñ.txt");     // valid UTF-8: unchanged
  CHECK(resect::displayable("caf\xE9.txt") == "caf\\xE9.txt");  // Latin-1 é
  CHECK(resect::displayable("a\nb\x7F") == "a\\x0Ab\\x7F");     // control characters
  CHECK(resect::displayable("\xC3") == "\\xC3");                // a sequence cut short
  // Whatever the bytes, the result is valid JSON text (nlohmann's strict dump does not throw).
  std::string all;
  for (int c = 1; c < 256; ++c) all += char(c);
  nlohmann::json j = resect::displayable(all);
  CHECK_NOTHROW(j.dump());
}

TEST_CASE("csv_field(): quotes, and a leading = + - @ neutralised", "[cli]") {
  CHECK(resect::csv_field("P1") == "P1");
  CHECK(resect::csv_field("a,b") == "\"a,b\"");
  CHECK(resect::csv_field("say \"x\"") == "\"say \"\"x\"\"\"");
  CHECK(resect::csv_field("=HYPERLINK(\"http://x\")") == "\"'=HYPERLINK(\"\"http://x\"\")\"");
  CHECK(resect::csv_field("+1") == "'+1");
  CHECK(resect::csv_field("-5") == "'-5");
  CHECK(resect::csv_field("@SUM(A1)") == "'@SUM(A1)");
  CHECK(resect::csv_field("\tx") == "'\tx");
}

TEST_CASE("every number option refuses NaN and infinity (a usage error)", "[cli]") {
  const char* const options[] = {"--alpha",           "--alpha0",    "--beta",
                                 "--tol-position",    "--tol-angle", "--max-removed-share",
                                 "--systematic-share"};
  for (const char* option : options)
    for (const char* value : {"nan", "NaN", "inf", "-inf", "infinity"}) {
      INFO(option << " " << value);
      CLI::App app;
      resect::Settings s;
      resect::add_options(app, s);
      std::vector<std::string> args = {"file.txt", value, option};  // CLI11 parses in reverse
      CHECK_THROWS_AS(app.parse(args), CLI::ValidationError);
    }
  CLI::App app;
  resect::Settings s;
  resect::add_options(app, s);
  std::vector<std::string> args = {"file.txt", "0.01", "--alpha"};
  CHECK_NOTHROW(app.parse(args));
  CHECK(s.quality.alpha == 0.01);
}
