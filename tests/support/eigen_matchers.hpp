#pragma once
// A Catch2 matcher for Eigen matrices that prints both matrices on failure.

#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <sstream>

namespace testdata {

class IsApproxMatrix : public Catch::MatcherBase<Eigen::MatrixXd> {
 public:
  IsApproxMatrix(Eigen::MatrixXd expected, double abs_tol)
      : expected_(std::move(expected)), tol_(abs_tol) {}
  bool match(const Eigen::MatrixXd& actual) const override {
    return actual.rows() == expected_.rows() && actual.cols() == expected_.cols() &&
           (actual - expected_).cwiseAbs().maxCoeff() <= tol_;
  }
  std::string describe() const override {
    std::ostringstream os;
    os << "is within " << tol_ << " of\n" << expected_;
    return os.str();
  }

 private:
  Eigen::MatrixXd expected_;
  double tol_;
};

template <typename Derived>
IsApproxMatrix IsApprox(const Eigen::MatrixBase<Derived>& expected, double abs_tol) {
  return IsApproxMatrix(expected.template cast<double>(), abs_tol);
}

// Catch's CHECK_THAT needs a MatrixXd on the left: cast with this.
template <typename Derived>
Eigen::MatrixXd dense(const Eigen::MatrixBase<Derived>& m) {
  return m.template cast<double>();
}

}  // namespace testdata

namespace Catch {
template <>
struct StringMaker<Eigen::MatrixXd> {
  static std::string convert(const Eigen::MatrixXd& m) {
    std::ostringstream os;
    os << "\n" << m;
    return os.str();
  }
};
}  // namespace Catch
