#pragma once
// The seven-point exercise of "Ressecção – Método paramétrico" and its answer computed
// independently by a 40-digit Gauss–Newton (the numbers quoted in issue 2), for the tests.

#include <resection/observations.hpp>
#include <resection/orientation.hpp>

namespace testdata {

inline resection::Problem<double> exercise_problem() {
  resection::Problem<double> p;
  p.interior.f = 153.010;
  p.image_sigma << 0.40, 0.40;
  p.sigma_given = true;
  const double rows[7][5] = {{57.880, 3.726, 3027.941, 4629.186, 920.184},
                             {76.097, 48.110, 2953.797, 5222.251, 903.042},
                             {-15.803, 58.601, 1903.811, 4765.178, 905.396},
                             {-14.876, 86.594, 1730.967, 5061.563, 911.622},
                             {-53.442, -28.298, 2039.821, 3603.992, 918.265},
                             {-104.090, 6.251, 1298.400, 3665.744, 935.397},
                             {17.817, -77.461, 3102.065, 3517.488, 915.447}};
  for (int i = 0; i < 7; ++i) {
    resection::ControlPoint<double> c;
    c.id = std::to_string(i + 1);
    c.image << rows[i][0], rows[i][1];
    c.ground << rows[i][2], rows[i][3], rows[i][4];
    p.points.push_back(c);
  }
  return p;
}

inline resection::ExteriorOrientation<double> exercise_approximation() {
  return resection::ExteriorOrientation<double>::from_degrees(2400, 4200, 2800, 0, 0, 30);
}

// The 40-digit reference (issue 2, section 3), rounded as quoted.
struct Reference {
  static constexpr double X0 = 2429.34841, Y0 = 4225.86489, Z0 = 2800.53224;  // m
  static constexpr double omega_deg = 0.2001848, phi_deg = -0.1179753, kappa_deg = 30.0802019;
  static constexpr double sigma0_squared = 0.557436, vtpv = 4.459490;
  static constexpr int redundancy = 8;
  static constexpr double std_post[6] = {10.6189, 11.1217, 2.92535, 0.296453, 0.284448, 0.0845079};
  static constexpr double std_prior[6] = {14.2228, 14.8961, 3.91815, 0.397062, 0.380983, 0.113188};
  static constexpr double rho_X0_phi = 0.990938;
  static constexpr double vx_point4 = -0.676495;  // mm
};

}  // namespace testdata
