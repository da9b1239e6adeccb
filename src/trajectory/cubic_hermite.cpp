#include "trajectory/cubic_hermite.h"

#include <cmath>
#include <sstream>

#include "common/error.h"
#include "trajectory/samples.h"

namespace dircon::trajectory {

CubicHermiteSpline::CubicHermiteSpline(const Eigen::VectorXd& times, const Eigen::MatrixXd& values,
                                       const Eigen::MatrixXd& slopes)
    : times_(times), values_(values), slopes_(slopes) {
  const char* where = "CubicHermiteSpline";
  checkSamples(where, "times", times, "values", values);
  checkSamples(where, "times", times, "slopes", slopes);
  if (slopes.rows() != values.rows()) {
    std::ostringstream os;
    os << where << ": argument 'slopes' has " << slopes.rows() << " rows, 'values' has " << values.rows();
    throw ArgumentError(os.str());
  }
}

Eigen::VectorXd CubicHermiteSpline::combine(Eigen::Index i, double t, int order) const {
  const double h = times_(i + 1) - times_(i);
  const double s = (t - times_(i)) / h, s2 = s * s, s3 = s2 * s;
  double a, b, c, e;  // weights of x_i, h ẋ_i, x_{i+1}, h ẋ_{i+1}
  switch (order) {
    case 0: a = 2 * s3 - 3 * s2 + 1; b = s3 - 2 * s2 + s; c = -2 * s3 + 3 * s2; e = s3 - s2; break;
    case 1: a = 6 * s2 - 6 * s; b = 3 * s2 - 4 * s + 1; c = -6 * s2 + 6 * s; e = 3 * s2 - 2 * s; break;
    default: a = 12 * s - 6; b = 6 * s - 4; c = -12 * s + 6; e = 6 * s - 2; break;
  }
  const double scale = 1.0 / std::pow(h, order);
  return scale * (a * values_.col(i) + (b * h) * slopes_.col(i) + c * values_.col(i + 1) +
                  (e * h) * slopes_.col(i + 1));
}

Eigen::VectorXd CubicHermiteSpline::value(double t) const {
  return combine(locateInterval("CubicHermiteSpline::value", times_, t), t, 0);
}
Eigen::VectorXd CubicHermiteSpline::derivative(double t) const {
  return combine(locateInterval("CubicHermiteSpline::derivative", times_, t), t, 1);
}
Eigen::VectorXd CubicHermiteSpline::secondDerivative(double t) const {
  return combine(locateInterval("CubicHermiteSpline::secondDerivative", times_, t), t, 2);
}
Eigen::Index CubicHermiteSpline::intervalAt(double t) const {
  return locateInterval("CubicHermiteSpline::intervalAt", times_, t);
}
Eigen::VectorXd CubicHermiteSpline::pieceValue(Eigen::Index i, double t) const {
  if (i < 0 || i + 1 >= times_.size() || !std::isfinite(t)) {
    std::ostringstream os;
    os << "CubicHermiteSpline::pieceValue: argument 'i' = " << i << " (intervals 0.." << times_.size() - 2
       << ") or 't' = " << t << " is invalid";
    throw ArgumentError(os.str());
  }
  return combine(i, t, 0);
}

}  // namespace dircon::trajectory
