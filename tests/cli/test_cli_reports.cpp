// The CLI's writers on what they are given (src/cli/json_report.hpp, csv_report.hpp, text.hpp,
// settings.hpp): the points' JSON written as text against nlohmann's, names that are not UTF-8,
// CSV fields that a spreadsheet would run, option values that are not finite numbers.

#include <CLI/CLI.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <resection/io.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../support/exercise.hpp"
#include "csv_report.hpp"
#include "jobs.hpp"
#include "json_report.hpp"
#include "settings.hpp"
#include "steps.hpp"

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

namespace {

/// x, y and their 2×6 Jacobian at point (X, Y, Z) from the parameters p, written out as the
/// source exercise writes them: M = R(κ)R(φ)R(ω) entry by entry, Q = M·(X − X0), x = −f·Qx/Qz,
/// and its table of derivatives ∂Fx/∂X0 … ∂Fy/∂κ (not the library's functions).
void exercise_row(const Eigen::Matrix<double, 6, 1>& p, double f, const Eigen::Vector3d& G,
                  Eigen::Vector2d* F, Eigen::Matrix<double, 2, 6>* A) {
  const double o = p(3), ph = p(4), k = p(5);
  const double m11 = std::cos(ph) * std::cos(k),
               m12 = std::cos(o) * std::sin(k) + std::sin(o) * std::sin(ph) * std::cos(k),
               m13 = std::sin(o) * std::sin(k) - std::cos(o) * std::sin(ph) * std::cos(k),
               m21 = -std::cos(ph) * std::sin(k),
               m22 = std::cos(o) * std::cos(k) - std::sin(o) * std::sin(ph) * std::sin(k),
               m23 = std::sin(o) * std::cos(k) + std::cos(o) * std::sin(ph) * std::sin(k),
               m31 = std::sin(ph), m32 = -std::sin(o) * std::cos(ph),
               m33 = std::cos(o) * std::cos(ph);
  const double dX = G(0) - p(0), dY = G(1) - p(1), dZ = G(2) - p(2);
  const double Qx = m11 * dX + m12 * dY + m13 * dZ, Qy = m21 * dX + m22 * dY + m23 * dZ,
               Qz = m31 * dX + m32 * dY + m33 * dZ, Q2 = Qz * Qz;
  *F = {-f * Qx / Qz, -f * Qy / Qz};
  const double dphi_common =
      dX * std::cos(ph) + dY * std::sin(o) * std::sin(ph) - dZ * std::cos(o) * std::sin(ph);
  (*A)(0, 0) = -f * (Qz * -m11 - Qx * -m31) / Q2;
  (*A)(0, 1) = -f * (Qz * -m12 - Qx * -m32) / Q2;
  (*A)(0, 2) = -f * (Qz * -m13 - Qx * -m33) / Q2;
  (*A)(0, 3) = -f * (Qz * (dY * -m13 + dZ * m12) - Qx * (dY * -m33 + dZ * m32)) / Q2;
  (*A)(0, 4) =
      -f *
          (Qz * (dX * -std::sin(ph) * std::cos(k) + dY * std::sin(o) * std::cos(ph) * std::cos(k) +
                 dZ * -std::cos(o) * std::cos(ph) * std::cos(k))) /
          Q2 +
      f * (Qx * dphi_common) / Q2;
  (*A)(0, 5) = -f * (Qz * (dX * -std::cos(ph) * std::sin(k) + dY * m22 + dZ * m23)) / Q2;
  (*A)(1, 0) = -f * (Qz * -m21 - Qy * -m31) / Q2;
  (*A)(1, 1) = -f * (Qz * -m22 - Qy * -m32) / Q2;
  (*A)(1, 2) = -f * (Qz * -m23 - Qy * -m33) / Q2;
  (*A)(1, 3) = -f * (Qz * (dY * -m23 + dZ * m22) - Qy * (dY * -m33 + dZ * m32)) / Q2;
  (*A)(1, 4) =
      -f *
          (Qz * (dX * std::sin(ph) * std::sin(k) + dY * -std::sin(o) * std::cos(ph) * std::sin(k) +
                 dZ * std::cos(o) * std::cos(ph) * std::sin(k))) /
          Q2 +
      f * (Qy * dphi_common) / Q2;
  // ∂Fy/∂κ: ∂Qy/∂κ = −Qx (the exercise's page ends before it), ∂Qz/∂κ = 0.
  (*A)(1, 5) = -f * (Qz * -Qx) / Q2;
}

/// The numbers of one CSV line after its label.
std::vector<double> csv_numbers(const std::string& line) {
  std::vector<double> v;
  std::stringstream ss(line.substr(line.find(',') + 1));
  std::string field;
  while (std::getline(ss, field, ',')) v.push_back(std::stod(field));
  return v;
}

}  // namespace

TEST_CASE("steps: the exercise's first iteration against the source's derivatives", "[cli]") {
  const auto read =
      resection::read_observation_file(std::string(RESECTION_DATA_DIR) + "/exercise.txt");
  REQUIRE(read.ok());
  const auto& pb = read.data.problem;
  REQUIRE(resect::steps_refusal(pb).empty());
  const auto st = resect::parametric_steps(pb, *read.data.approximation, {});
  REQUIRE(st.iterations.size() >= 2);
  const auto& s = st.iterations.front();
  const Eigen::Matrix<double, 6, 1> x0 = read.data.approximation->to_vector();
  CHECK((s.X0 - x0).norm() == 0);
  // A, L, N and U from the written-out derivatives, P = 1/σ² = 1/0.4² = 6.25 mm⁻².
  Eigen::Matrix<double, 6, 6> N = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> U = Eigen::Matrix<double, 6, 1>::Zero();
  for (std::size_t i = 0; i < pb.points.size(); ++i) {
    Eigen::Vector2d F;
    Eigen::Matrix<double, 2, 6> A;
    exercise_row(x0, 153.010, pb.points[i].ground, &F, &A);
    const Eigen::Vector2d L = F - pb.points[i].image;
    const auto r = Eigen::Index(2 * i);
    for (int c = 0; c < 2; ++c) {
      CHECK_THAT(s.L(r + c), Catch::Matchers::WithinAbs(L(c), 1e-9));
      for (int j = 0; j < 6; ++j)
        CHECK_THAT(s.A(r + c, j), Catch::Matchers::WithinRel(A(c, j), 1e-9));
    }
    CHECK(s.P[i](0, 0) == Approx(6.25).epsilon(1e-12));
    N += 6.25 * A.transpose() * A;
    U += 6.25 * A.transpose() * L;
  }
  for (int i = 0; i < 6; ++i) {
    CHECK_THAT(s.U(i), Catch::Matchers::WithinRel(U(i), 1e-9));
    for (int j = 0; j < 6; ++j)
      CHECK_THAT(s.N(i, j), Catch::Matchers::WithinAbs(N(i, j), 1e-9 * std::abs(N(i, i))));
  }
  // The end: the 40-digit reference's answer and precision.
  using Ref = testdata::Reference;
  REQUIRE(st.converged);
  const auto& xa = st.iterations.back().Xa;
  CHECK_THAT(xa(0), Catch::Matchers::WithinAbs(Ref::X0, 1e-4));
  CHECK_THAT(xa(1), Catch::Matchers::WithinAbs(Ref::Y0, 1e-4));
  CHECK_THAT(xa(2), Catch::Matchers::WithinAbs(Ref::Z0, 1e-4));
  CHECK_THAT(resection::rad_to_deg(xa(5)), Catch::Matchers::WithinAbs(Ref::kappa_deg, 1e-6));
  CHECK_THAT(st.vtpv, Catch::Matchers::WithinAbs(Ref::vtpv, 1e-5));
  CHECK_THAT(st.sigma0_squared, Catch::Matchers::WithinAbs(Ref::sigma0_squared, 1e-6));
  for (int j = 0; j < 6; ++j) {
    const double sd = std::sqrt(st.sigma_Xa(j, j)) * (j < 3 ? 1 : resection::rad_to_deg(1.0));
    CHECK_THAT(sd, Catch::Matchers::WithinRel(Ref::std_post[j], 1e-4));
  }
  CHECK_THAT(st.V(6), Catch::Matchers::WithinAbs(Ref::vx_point4, 1e-5));  // vx of point 4
}

TEST_CASE("steps directory: the CSV files hold what the text shows, with all digits", "[cli]") {
  const auto read =
      resection::read_observation_file(std::string(RESECTION_DATA_DIR) + "/exercise.txt");
  REQUIRE(read.ok());
  const auto& pb = read.data.problem;
  const auto st = resect::parametric_steps(pb, *read.data.approximation, {});
  const auto dir = std::filesystem::temp_directory_path() / "resection_steps_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  REQUIRE(resect::write_steps_dir(dir.string(), pb, st).empty());
  // iteration1_A.csv: a header, then 14 rows of 6, equal to the computation to the last digit.
  std::ifstream a(dir / "iteration1_A.csv");
  std::string line;
  REQUIRE(std::getline(a, line));
  CHECK(line == "observation,X0,Y0,Z0,omega,phi,kappa");
  std::vector<std::vector<double>> rows;
  while (std::getline(a, line)) rows.push_back(csv_numbers(line));
  REQUIRE(rows.size() == 14);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    REQUIRE(rows[r].size() == 6);
    for (int j = 0; j < 6; ++j)
      CHECK(rows[r][std::size_t(j)] == st.iterations[0].A(Eigen::Index(r), j));
  }
  // The text's row of point 1, x, in iteration 1: L0 Lb L and A to the digits it shows.
  std::ostringstream text;
  resect::print_steps(text, pb, st);
  std::istringstream lines(text.str());
  std::vector<double> shown;
  while (std::getline(lines, line))
    if (line.rfind("    1        x ", 0) == 0) {
      std::istringstream ss(line.substr(15));
      double v = 0;
      while (ss >> v) shown.push_back(v);
      break;
    }
  REQUIRE(shown.size() == 9);
  CHECK_THAT(shown[2], Catch::Matchers::WithinAbs(st.iterations[0].L(0), 1e-6));
  for (int j = 0; j < 6; ++j)
    CHECK_THAT(shown[std::size_t(3 + j)],
               Catch::Matchers::WithinRel(rows[0][std::size_t(j)], 1e-6));
  // steps.m loads every file that was written.
  std::ifstream m(dir / "steps.m");
  const std::string loader((std::istreambuf_iterator<char>(m)), std::istreambuf_iterator<char>());
  CHECK(loader.find("A1 = dlmread('iteration1_A.csv', ',', 1, 1);") != std::string::npos);
  CHECK(loader.find("SigmaXa = dlmread('SigmaXa.csv', ',', 1, 1);") != std::string::npos);
  // The whole ΣLa of 7 points: its diagonal blocks are SigmaLa.csv's.
  std::ifstream full(dir / "SigmaLa_full.csv");
  REQUIRE(std::getline(full, line));
  std::vector<std::vector<double>> la;
  while (std::getline(full, line)) la.push_back(csv_numbers(line));
  REQUIRE(la.size() == 14);
  CHECK_THAT(la[6][6], Catch::Matchers::WithinRel(st.sigma_La[3](0, 0), 1e-12));
  CHECK_THAT(la[6][7], Catch::Matchers::WithinRel(st.sigma_La[3](0, 1), 1e-12));
  CHECK_THAT(la[7][6], Catch::Matchers::WithinRel(la[6][7], 1e-12));
  for (std::size_t k = 1; k <= st.iterations.size(); ++k)
    CHECK(std::filesystem::exists(dir / ("iteration" + std::to_string(k) + "_Xa.csv")));
  // A second run of two iterations into the same directory leaves none of the first's others,
  // and says in summary.csv that it did not converge; a file of the user's stays.
  { std::ofstream(dir / "notes.txt") << "mine\n"; }
  resection::Options<double> two;
  two.gauss_newton.max_iterations = 2;
  const auto st2 = resect::parametric_steps(pb, *read.data.approximation, two);
  REQUIRE_FALSE(st2.converged);
  REQUIRE(resect::write_steps_dir(dir.string(), pb, st2).empty());
  CHECK(std::filesystem::exists(dir / "iteration2_A.csv"));
  CHECK_FALSE(std::filesystem::exists(dir / "iteration3_A.csv"));
  CHECK(std::filesystem::exists(dir / "notes.txt"));
  std::ifstream summary(dir / "summary.csv");
  const std::string sum((std::istreambuf_iterator<char>(summary)),
                        std::istreambuf_iterator<char>());
  CHECK(sum.find("\niterations,2\nconverged,0\n") != std::string::npos);
  // A point id with a comma keeps the columns for a reader that splits at every comma.
  auto comma = pb;
  comma.points[0].id = "a,b";
  REQUIRE(resect::write_steps_dir(dir.string(), comma, st2).empty());
  std::ifstream l(dir / "iteration1_L.csv");
  std::getline(l, line);
  std::getline(l, line);
  CHECK(line.rfind("a;b x,", 0) == 0);
  std::filesystem::remove_all(dir);
}
