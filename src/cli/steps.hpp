#pragma once
// resect --steps: the parametric method step by step, as it is taught (La = F(Xa), in the
// notation of Gemael's "Introdução ao Ajustamento de Observações"), so that a student can check
// each matrix of their own computation. The steps are replayed here from the start the
// adjustment used, with the library's collinearity function and its Jacobian (collinearity.hpp),
// building the 2n×6 design matrix that the library itself never builds; they are shown for the
// plain model only (the six exterior parameters, fixed control, no distortion, no priors).

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <ostream>
#include <resection/resection.hpp>
#include <string>
#include <vector>

#include "csv_report.hpp"
#include "lang_pt.hpp"
#include "text.hpp"

namespace resect {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// One iteration of the parametric method at the parameters X0 (X0 Y0 Z0 [m], ω φ κ [rad]).
/// The observation vectors hold x1 y1 x2 y2 … [mm], in the order of the control points.
struct ParametricStep {
  Vector6d X0 = Vector6d::Zero();
  Eigen::VectorXd L0;                          ///< F(X0) [mm]
  Eigen::VectorXd Lb;                          ///< the observations [mm]
  Eigen::VectorXd L;                           ///< L = L0 − Lb [mm]
  Eigen::Matrix<double, Eigen::Dynamic, 6> A;  ///< ∂F/∂X at X0 [mm/m, mm/rad]
  std::vector<Eigen::Matrix2d> P;  ///< P = σ0²·Σ⁻¹ (σ0 = 1), a 2×2 block per point [mm⁻²]
  Matrix6d N = Matrix6d::Zero();   ///< N = AᵀPA
  Vector6d U = Vector6d::Zero();   ///< U = AᵀPL
  Vector6d X = Vector6d::Zero();   ///< X = −N⁻¹U, the correction
  Vector6d Xa = Vector6d::Zero();  ///< Xa = X0 + X
};

/// The whole computation: every iteration, then the residuals and the precision of the last.
struct ParametricSteps {
  std::vector<ParametricStep> iterations;
  bool converged = false;  ///< the last correction within the tolerances (else max_iterations)
  Eigen::VectorXd V;       ///< V = AX + L of the last iteration [mm]
  double vtpv = std::numeric_limits<double>::quiet_NaN();            ///< VᵀPV
  int redundancy = 0;                                                ///< r = 2n − 6
  double sigma0_squared = std::numeric_limits<double>::quiet_NaN();  ///< σ̂0² = VᵀPV / r
  Matrix6d sigma_Xa = Matrix6d::Zero();   ///< ΣXa = σ̂0²·N⁻¹ [m², m·rad, rad²]
  std::vector<Eigen::Matrix2d> sigma_La;  ///< the 2×2 block of each point of ΣLa = A·ΣXa·Aᵀ
};

/// Why --steps cannot show `pb` (empty when it can): its model is not the plain one.
inline std::string steps_refusal(const resection::Problem<double>& pb) {
  if (pb.interior.forward_distortion.enabled)
    return tr("the file gives a camera model of computer vision (`camera`)");
  if (pb.interior.distorted()) return tr("the file gives a lens distortion");
  if (!resection::plain_settings(pb))
    return resection::num_priors(pb) != 0
               ? tr("the file gives priors")
               : tr("the file fixes or adds parameters (`fix`, `estimate`)");
  for (std::size_t i = 0; i < pb.points.size(); ++i)
    if (!resection::ground_fixed(pb, i)) return tr("the file weights ground coordinates");
  return {};
}

/// The parametric method from `start`, iterated until every correction is within the options'
/// tolerances or max_iterations (at least one) is reached; `pb` must pass steps_refusal().
inline ParametricSteps parametric_steps(const resection::Problem<double>& pb,
                                        const resection::ExteriorOrientation<double>& start,
                                        const resection::Options<double>& options) {
  ParametricSteps out;
  const auto n = Eigen::Index(pb.points.size());
  Vector6d x0 = start.to_vector();
  for (int k = 0; k < std::max(options.gauss_newton.max_iterations, 1); ++k) {
    ParametricStep s;
    s.X0 = x0;
    s.L0.resize(2 * n), s.Lb.resize(2 * n), s.A.resize(2 * n, 6);
    const resection::Collinearity<double> F(resection::ExteriorOrientation<double>::from_vector(x0),
                                            pb.interior);
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto& p = pb.points[std::size_t(i)];
      resection::Matrix26<double> J;
      s.L0.segment<2>(2 * i) = F.project(p.ground, J);
      s.Lb.segment<2>(2 * i) = p.image;
      s.A.middleRows<2>(2 * i) = J;
      // + 0: no −0 where a point has no correlation
      s.P.push_back(p.weight * resection::image_covariance(pb, std::size_t(i)).inverse() +
                    Eigen::Matrix2d::Zero());
      const Eigen::Matrix<double, 6, 2> AtP = J.transpose() * s.P.back();
      s.N += AtP * J;
      s.U += AtP * (s.L0.segment<2>(2 * i) - p.image);
    }
    s.L = s.L0 - s.Lb;
    s.N = (0.5 * (s.N + s.N.transpose())).eval();  // symmetric to the last bit, as printed
    s.X = -s.N.ldlt().solve(s.U);
    s.Xa = s.X0 + s.X;
    out.iterations.push_back(std::move(s));
    const Vector6d& X = out.iterations.back().X;
    out.converged = X.head<3>().cwiseAbs().maxCoeff() <= options.position_tolerance &&
                    X.tail<3>().cwiseAbs().maxCoeff() <= options.angle_tolerance;
    x0 = out.iterations.back().Xa;
    if (out.converged || !X.allFinite()) break;
  }
  const ParametricStep& last = out.iterations.back();
  // Point by point, with fixed-size products: a dynamic one instantiates Eigen's blocked
  // matrix product, which doubled the CLI's compile time.
  out.V.resize(2 * n);
  for (Eigen::Index i = 0; i < n; ++i)
    out.V.segment<2>(2 * i) = Eigen::Matrix<double, 2, 6>(last.A.middleRows<2>(2 * i)) * last.X +
                              last.L.segment<2>(2 * i);
  out.vtpv = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    out.vtpv += out.V.segment<2>(2 * i).dot(last.P[std::size_t(i)] * out.V.segment<2>(2 * i));
  out.redundancy = int(2 * n) - resection::kNumEop;
  // Without redundancy σ̂0² is not defined: ΣXa is then σ0²·N⁻¹ with the a-priori σ0² = 1.
  out.sigma0_squared = out.redundancy > 0 ? out.vtpv / out.redundancy : 1.0;
  out.sigma_Xa = out.sigma0_squared * last.N.inverse();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Matrix<double, 2, 6> Ai = last.A.middleRows<2>(2 * i);
    out.sigma_La.push_back(Ai * out.sigma_Xa * Ai.transpose());
  }
  return out;
}

namespace detail {

/// The points shown of n: all up to kStepsAllPoints, else the first kStepsHead and the last
/// two (--steps-dir writes every row).
constexpr std::size_t kStepsAllPoints = 12;
constexpr std::size_t kStepsHead = 8;

inline bool step_point_shown(std::size_t i, std::size_t n) {
  return n <= kStepsAllPoints || i < kStepsHead || i + 2 >= n;
}

/// The note where rows are left out, after point kStepsHead − 1.
inline void steps_gap(std::ostream& os, std::size_t i, std::size_t n) {
  if (n > kStepsAllPoints && i + 1 == kStepsHead)
    os << fmt(tr("  … %zu points left out (--steps-dir writes every row)\n"), n - kStepsHead - 2);
}

/// "name [unit]" of parameter j, for the heads of the columns.
inline const char* step_parameter(int j) {
  static const char* const names[6] = {"X0 [m]",  "Y0 [m]",  "Z0 [m]",
                                       "ω [rad]", "φ [rad]", "κ [rad]"};
  return names[j];
}

/// A 6-vector of parameters, one per line, angles also in degrees.
inline void print_parameters(std::ostream& os, const char* title, const Vector6d& v) {
  os << title;
  for (int j = 0; j < 6; ++j) {
    os << fmt("    %-8s %20.10f", step_parameter(j), v(j));
    if (j >= 3) os << fmt("  (%.8f°)", resection::rad_to_deg(v(j)));
    os << "\n";
  }
}

/// A 6×6 matrix with its rows and columns named by parameter.
inline void print_matrix6(std::ostream& os, const char* title, const Matrix6d& m) {
  os << title << "            ";
  for (int j = 0; j < 6; ++j) os << fmt(" %16s", step_parameter(j));
  os << "\n";
  for (int i = 0; i < 6; ++i) {
    os << fmt("    %-8s", step_parameter(i));
    for (int j = 0; j < 6; ++j) os << fmt(" %16.9g", m(i, j));
    os << "\n";
  }
}

/// L0, Lb and L, with A beside them, one row per observation.
inline void print_observation_rows(std::ostream& os, const resection::Problem<double>& pb,
                                   const ParametricStep& s) {
  os << tr("  L0 = F(X0), Lb, L = L0 − Lb [mm] and A = ∂F/∂X at X0 [mm/m, mm/rad]\n");
  os << tr("    point    obs            L0             Lb              L");
  for (int j = 0; j < 6; ++j) os << fmt(" %14s", step_parameter(j));
  os << "\n";
  const std::size_t n = pb.points.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!step_point_shown(i, n)) continue;
    for (int c = 0; c < 2; ++c) {
      const Eigen::Index r = Eigen::Index(2 * i) + c;
      os << fmt("    %-8s %-3s %14.6f %14.6f %14.6f", pb.points[i].id.c_str(), c == 0 ? "x" : "y",
                s.L0(r), s.Lb(r), s.L(r));
      for (int j = 0; j < 6; ++j) os << fmt(" %14.7g", s.A(r, j));
      os << "\n";
    }
    steps_gap(os, i, n);
  }
}

/// P: its diagonal when every block is diagonal, else each point's 2×2 block.
inline void print_weights(std::ostream& os, const resection::Problem<double>& pb,
                          const std::vector<Eigen::Matrix2d>& P) {
  bool diagonal = true;
  for (const auto& b : P) diagonal = diagonal && b(0, 1) == 0 && b(1, 0) == 0;
  os << (diagonal ? tr("  P = σ0²·Σ⁻¹ (σ0 = 1), diagonal: p_x, p_y of each point [mm⁻²]\n")
                  : tr("  P = σ0²·Σ⁻¹ (σ0 = 1), block-diagonal: the 2×2 block of each point "
                       "[mm⁻²]\n"));
  const std::size_t n = P.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!step_point_shown(i, n)) continue;
    if (diagonal)
      os << fmt("    %-8s %16.9g %16.9g\n", pb.points[i].id.c_str(), P[i](0, 0), P[i](1, 1));
    else
      os << fmt("    %-8s %16.9g %16.9g %16.9g\n", pb.points[i].id.c_str(), P[i](0, 0), P[i](0, 1),
                P[i](1, 1));
    steps_gap(os, i, n);
  }
}

}  // namespace detail

/// The steps as text: every iteration, then V, vᵀPv, σ̂0², ΣXa and ΣLa.
inline void print_steps(std::ostream& os, const resection::Problem<double>& pb,
                        const ParametricSteps& st) {
  using namespace detail;
  os << tr(
      "\nThe parametric method step by step (La = F(Xa)): angles in radians in the "
      "matrices, in degrees beside the parameters\n");
  for (std::size_t k = 0; k < st.iterations.size(); ++k) {
    const ParametricStep& s = st.iterations[k];
    os << fmt(tr("\nIteration %zu\n"), k + 1);
    print_parameters(os, tr("  X0, the parameters of this iteration\n"), s.X0);
    print_observation_rows(os, pb, s);
    print_weights(os, pb, s.P);
    print_matrix6(os, tr("  N = AᵀPA\n"), s.N);
    os << tr("  U = AᵀPL\n");
    for (int j = 0; j < 6; ++j) os << fmt("    %-8s %20.10g\n", step_parameter(j), s.U(j));
    print_parameters(os, tr("  X = −N⁻¹U, the correction\n"), s.X);
    print_parameters(os, tr("  Xa = X0 + X\n"), s.Xa);
  }
  os << (st.converged ? fmt(tr("\nAfter iteration %zu (every correction within the tolerances)\n"),
                            st.iterations.size())
                      : fmt(tr("\nAfter iteration %zu (the corrections did not fall within the "
                               "tolerances)\n"),
                            st.iterations.size()));
  os << tr("  V = AX + L [mm]\n");
  const std::size_t n = pb.points.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!step_point_shown(i, n)) continue;
    os << fmt("    %-8s %14.6f %14.6f\n", pb.points[i].id.c_str(), st.V(Eigen::Index(2 * i)),
              st.V(Eigen::Index(2 * i + 1)));
    steps_gap(os, i, n);
  }
  if (st.redundancy > 0)
    os << fmt(tr("  VᵀPV = %.6f, r = 2n − u = %d, σ̂0² = VᵀPV / r = %.6f\n"), st.vtpv, st.redundancy,
              st.sigma0_squared);
  else
    os << fmt(tr("  VᵀPV = %.6f, r = 2n − u = 0: σ̂0² is not defined\n"), st.vtpv);
  print_matrix6(
      os,
      st.redundancy > 0
          ? tr("  ΣXa = σ̂0²·N⁻¹ [m², m·rad, rad²]\n")
          : tr("  ΣXa = σ0²·N⁻¹ (no redundancy: the a-priori σ0² = 1) [m², m·rad, rad²]\n"),
      st.sigma_Xa);
  os << tr("  ΣLa = A·ΣXa·Aᵀ, the 2×2 block of each point: σ²x, σxy, σ²y [mm²]\n");
  for (std::size_t i = 0; i < n; ++i) {
    if (!step_point_shown(i, n)) continue;
    const auto& b = st.sigma_La[i];
    os << fmt("    %-8s %16.9g %16.9g %16.9g\n", pb.points[i].id.c_str(), b(0, 0), b(0, 1),
              b(1, 1));
    steps_gap(os, i, n);
  }
}

namespace detail {

/// Writes `rows` × `cols` values as CSV at dir/name: a header row (`corner`, then `heads`) and a
/// label first in each row; all digits (%.17g). False when it cannot be written.
template <class Value>
bool write_csv_matrix(const std::string& dir, const std::string& name, const char* corner,
                      const std::vector<std::string>& heads, const std::vector<std::string>& labels,
                      Value&& value) {
  std::ofstream f(dir + "/" + name, std::ios::binary);
  f << corner;
  for (const auto& h : heads) f << ',' << csv_field(h);
  f << '\n';
  for (std::size_t i = 0; i < labels.size(); ++i) {
    f << csv_field(labels[i]);
    for (std::size_t j = 0; j < heads.size(); ++j)
      f << ',' << resect::detail::format_all("%.17g", value(i, j));
    f << '\n';
  }
  return bool(f.flush());
}

}  // namespace detail

/// A point id as a label of the steps' CSV files: its commas become `;`, so that a reader that
/// splits at every comma (Octave's and MATLAB's dlmread) keeps the columns.
inline std::string steps_label(std::string id) {
  for (char& c : id) c = c == ',' ? ';' : c;
  return id;
}

/// Removes from `dir` the files an earlier --steps-dir wrote there (steps.m, iterationK_*.csv,
/// V, SigmaXa, SigmaLa, SigmaLa_full, summary), so that a run of fewer iterations or points
/// leaves none of them beside its own; nothing else is touched.
inline void remove_earlier_steps(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    const bool ours =
        name == "steps.m" || name == "V.csv" || name == "SigmaXa.csv" || name == "SigmaLa.csv" ||
        name == "SigmaLa_full.csv" || name == "summary.csv" ||
        (name.rfind("iteration", 0) == 0 && name.size() > 4 &&
         name.compare(name.size() - 4, 4, ".csv") == 0 && name.find('_') != std::string::npos);
    if (ours && e.is_regular_file(ec)) fs::remove(e.path(), ec);
  }
}

/// Up to this many points --steps-dir also writes the whole ΣLa (2n×2n; 100 points: 40 000
/// numbers), beyond them only each point's block.
constexpr std::size_t kStepsFullSigmaLa = 100;

/// --steps-dir: every matrix of every iteration as CSV in `dir` (iterationK_X0.csv, _L0, _Lb,
/// _L, _A, _P, _N, _U, _X, _Xa; then V.csv, SigmaXa.csv, SigmaLa.csv, summary.csv, and up to
/// kStepsFullSigmaLa points SigmaLa_full.csv) and steps.m, which loads them into Octave or
/// MATLAB. P and SigmaLa.csv as the 2×2 block of each point (columns xx, xy, yy). The file that
/// could not be written, or empty.
inline std::string write_steps_dir(const std::string& dir, const resection::Problem<double>& pb,
                                   const ParametricSteps& st) {
  remove_earlier_steps(dir);
  const std::vector<std::string> params = {"X0", "Y0", "Z0", "omega", "phi", "kappa"};
  std::vector<std::string> obs, points;
  for (const auto& p : pb.points) {
    const std::string label = steps_label(p.id);
    obs.push_back(label + " x"), obs.push_back(label + " y");
    points.push_back(label);
  }
  const std::vector<std::string> value = {"value"}, block = {"xx", "xy", "yy"};
  auto vec = [](const auto& v) {
    return [&v](std::size_t i, std::size_t) { return v(Eigen::Index(i)); };
  };
  auto mat = [](const auto& m) {
    return [&m](std::size_t i, std::size_t j) { return m(Eigen::Index(i), Eigen::Index(j)); };
  };
  auto blocks = [](const std::vector<Eigen::Matrix2d>& b) {
    return [&b](std::size_t i, std::size_t j) {
      return j == 0 ? b[i](0, 0) : j == 1 ? b[i](0, 1) : b[i](1, 1);
    };
  };
  std::ofstream m(dir + "/steps.m", std::ios::binary);
  m << "% The matrices of resect --steps, each CSV file with a header row and a label column.\n";
  std::string failed;  // the first file that could not be written
  auto write = [&](const std::string& var, const std::string& file, const char* corner,
                   const std::vector<std::string>& heads, const std::vector<std::string>& labels,
                   auto&& v) {
    if (!failed.empty()) return;
    if (!detail::write_csv_matrix(dir, file, corner, heads, labels, v)) {
      failed = dir + "/" + file;
      return;
    }
    m << var << " = dlmread('" << file << "', ',', 1, 1);\n";
  };
  for (std::size_t k = 0; k < st.iterations.size(); ++k) {
    const ParametricStep& s = st.iterations[k];
    const std::string it = "iteration" + std::to_string(k + 1), n = std::to_string(k + 1);
    write("X0" + n, it + "_X0.csv", "parameter", value, params, vec(s.X0));
    write("L0" + n, it + "_L0.csv", "observation", value, obs, vec(s.L0));
    write("Lb" + n, it + "_Lb.csv", "observation", value, obs, vec(s.Lb));
    write("L" + n, it + "_L.csv", "observation", value, obs, vec(s.L));
    write("A" + n, it + "_A.csv", "observation", params, obs, mat(s.A));
    write("P" + n, it + "_P.csv", "point", block, points, blocks(s.P));
    write("N" + n, it + "_N.csv", "parameter", params, params, mat(s.N));
    write("U" + n, it + "_U.csv", "parameter", value, params, vec(s.U));
    write("X" + n, it + "_X.csv", "parameter", value, params, vec(s.X));
    write("Xa" + n, it + "_Xa.csv", "parameter", value, params, vec(s.Xa));
  }
  const Eigen::Matrix<double, 5, 1> summary(st.vtpv, double(st.redundancy),
                                            st.redundancy > 0 ? st.sigma0_squared : std::nan(""),
                                            double(st.iterations.size()), st.converged ? 1.0 : 0.0);
  write("V", "V.csv", "observation", value, obs, vec(st.V));
  write("SigmaXa", "SigmaXa.csv", "parameter", params, params, mat(st.sigma_Xa));
  write("SigmaLa", "SigmaLa.csv", "point", block, points, blocks(st.sigma_La));
  write("summary", "summary.csv", "quantity", value,
        {"vtpv", "r", "sigma0_squared", "iterations", "converged"}, vec(summary));
  if (pb.points.size() <= kStepsFullSigmaLa) {  // the whole 2n×2n matrix, as a course writes it
    const auto& A = st.iterations.back().A;
    Eigen::MatrixXd full(A.rows(), A.rows());  // A·ΣXa·Aᵀ, an entry at a time (no dynamic GEMM)
    for (Eigen::Index r = 0; r < A.rows(); ++r) {
      const Eigen::Matrix<double, 1, 6> a = A.row(r) * st.sigma_Xa;
      for (Eigen::Index c = 0; c < A.rows(); ++c)
        full(r, c) = a.dot(Eigen::Matrix<double, 1, 6>(A.row(c)));
    }
    write("SigmaLa_full", "SigmaLa_full.csv", "observation", obs, obs, mat(full));
  }
  if (!failed.empty()) return failed;
  return m.flush() ? std::string() : dir + "/steps.m";
}

}  // namespace resect
