// The example program of README.md (section "The library"), built and run by the tests.
#include <cstdio>
#include <resection/resection.hpp>

int main() {
  // The caller's data: x y [mm] and X Y Z [m] of each control point, one row per point.
  const double rows[7][5] = {{57.880, 3.726, 3027.941, 4629.186, 920.184},
                             {76.097, 48.110, 2953.797, 5222.251, 903.042},
                             {-15.803, 58.601, 1903.811, 4765.178, 905.396},
                             {-14.876, 86.594, 1730.967, 5061.563, 911.622},
                             {-53.442, -28.298, 2039.821, 3603.992, 918.265},
                             {-104.090, 6.251, 1298.400, 3665.744, 935.397},
                             {17.817, -77.461, 3102.065, 3517.488, 915.447}};
  resection::Problem<double> problem;
  problem.interior.f = 153.010;       // mm
  problem.image_sigma << 0.40, 0.40;  // mm
  problem.sigma_given = true;
  // Read in place, nothing copied: columns 0-1 and 2-4 of 7 rows of sizeof rows[0] bytes.
  problem.arrays.image = resection::StridedRows<double, 2>(&rows[0][0], 7, sizeof rows[0]);
  problem.arrays.ground = resection::StridedRows<double, 3>(&rows[0][2], 7, sizeof rows[0]);
  const auto approx =
      resection::ExteriorOrientation<double>::from_degrees(2400, 4200, 2800, 0, 0, 30);
  const auto report = resection::solve(problem, approx);  // never throws on bad data
  if (!report.usable()) {
    std::printf("%s: %s\n", resection::to_string(report.status), report.message.c_str());
    return 1;
  }
  std::printf("X0 = %.3f m ± %.3f m, kappa = %.6f deg\n", report.estimate.position.x(),
              report.precision.std_dev(resection::kX0),
              resection::rad_to_deg(report.estimate.kappa));
}
