// A program that uses the library as a user would: read an observation file, solve, print.
#include <cstdio>
#include <resection/io.hpp>
#include <resection/resection.hpp>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const auto read = resection::read_observation_file(argv[1]);
  if (!read.ok()) {
    std::fprintf(stderr, "%s\n", read.error.what().c_str());
    return 2;
  }
  const auto& data = read.data;
  const auto report = data.approximation ? resection::solve(data.problem, *data.approximation)
                                         : resection::solve(data.problem);
  std::printf("%s X0=%.4f sigma0^2=%.6f version=%s\n", resection::to_string(report.status),
              report.estimate.position.x(), report.precision.sigma0_squared,
              resection::version_string);
  return report.usable() ? 0 : 1;
}
