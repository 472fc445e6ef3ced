// libFuzzer target: resect's option parsing and its writers on arbitrary bytes.
//
// An input is `ARGS \0 NAME \0 FILE`: ARGS, one command-line argument per line, go to the
// CLI's option parser; NAME (any bytes, as a file name may be) names FILE, which is read, solved
// the way the options say and written as JSON, CSV and SVG. Checked on every input (a violation
// aborts):
//  - the parser either accepts the options or throws CLI::ParseError (a usage error, exit 2),
//    and what it accepts holds no NaN or infinite number;
//  - the JSON parses back (strict UTF-8), the CSV and the SVG are valid UTF-8 without control
//    characters other than line feeds, and the SVG has as many '<' as '>'.

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "csv_report.hpp"
#include "jobs.hpp"
#include "json_report.hpp"
#include "plot.hpp"
#include "settings.hpp"

namespace {

void require(bool condition) {
  if (!condition) std::abort();
}

/// Valid UTF-8 without control characters other than line feeds (and tabs).
bool clean_text(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if ((c < 0x20 && c != '\n' && c != '\t') || c == 0x7F) return false;
    const std::size_t n = resection::detail::utf8_sequence_length(s, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

/// The settings the arguments give, or false for a usage error.
bool parse_settings(std::string_view args, resect::Settings& s) {
  CLI::App app{"", "resect"};
  resect::add_options(app, s);
  std::vector<std::string> argv;
  for (std::size_t begin = 0; begin <= args.size();) {
    std::size_t end = args.find('\n', begin);
    if (end == std::string_view::npos) end = args.size();
    argv.emplace_back(args.substr(begin, end - begin));
    begin = end + 1;
  }
  std::vector<std::string> reversed(argv.rbegin(), argv.rend());  // CLI11 parses from the back
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError&) {
    return false;
  }
  for (const double v :
       {s.quality.alpha, s.quality.alpha0, s.quality.beta, s.quality.max_removed_share,
        s.quality.systematic_share, s.options.position_tolerance, s.tol_angle_deg})
    require(std::isfinite(v));
  return !s.simulate->parsed();  // the simulation is not fuzzed here (its runs cost too much)
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(bytes), size);
  const std::size_t a = input.find('\0');
  const std::size_t b = a == std::string_view::npos ? a : input.find('\0', a + 1);
  if (b == std::string_view::npos) return 0;
  resect::Settings s;
  if (!parse_settings(input.substr(0, a), s)) return 0;
  resect::apply(s);
  s.options.gauss_newton.max_iterations = std::min(s.options.gauss_newton.max_iterations, 30);
  const std::string name = resect::displayable(input.substr(a + 1, b - a - 1));
  const resection::ImagesResult read = resection::parse_images(input.substr(b + 1), name);
  std::vector<resect::Job> jobs;
  for (const auto& image : read.images) {
    if (!image.read.ok() || image.read.data.problem.points.size() > 200) continue;
    resect::Job job;
    job.file = name;
    job.image = image.line > 0 ? image.name : std::string();
    job.data = &image.read.data;
    resect::solve_job(job, s);
    jobs.push_back(std::move(job));
  }
  for (const auto& job : jobs) {
    std::ostringstream json;
    const auto head =
        resect::json_report(job.label(), nlohmann::ordered_json::object(), *job.data, job.out());
    resect::write_json_report(json, head, *job.data, job.out(), 2);
    require(nlohmann::json::accept(json.str()));
    std::ostringstream csv;
    resect::write_csv_rows(csv, job.file, job.image, *job.data, job.out());
    require(clean_text(csv.str()));
  }
  std::vector<resect::PlotPage> pages;
  for (const auto& job : jobs) pages.push_back({job.label(), job.data, job.outcome.get(), ""});
  if (!read.ok()) pages.push_back({name, nullptr, nullptr, read.error.what()});
  std::ostringstream svg;
  resect::write_svg(svg, pages);
  const std::string text = svg.str();
  require(clean_text(text));
  require(std::count(text.begin(), text.end(), '<') == std::count(text.begin(), text.end(), '>'));
  return 0;
}
