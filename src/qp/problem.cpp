#include "qp/problem.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace dircon::qp {
namespace {

template <class... Args>
std::string concat(const Args&... args) {
  std::ostringstream os;
  os.precision(17);
  os << "qp::Problem: ";
  (os << ... << args);
  return os.str();
}

/// Message for the first NaN (and, unless allow_inf, ±∞) entry of m.
std::string firstNonFinite(const char* name, const Eigen::MatrixXd& m, bool allow_inf) {
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      const double v = m(i, j);
      if (std::isnan(v) || (!allow_inf && std::isinf(v))) {
        if (m.cols() == 1) return concat("'", name, "'(", i, ") = ", v, " is not ", allow_inf ? "a number" : "finite");
        return concat("'", name, "'(", i, ",", j, ") = ", v, " is not finite");
      }
    }
  return {};
}

/// Checks a two-sided bound pair lo ≤ hi of size `size`.
std::string checkPair(const char* lo_name, const Eigen::VectorXd& lo, const char* hi_name, const Eigen::VectorXd& hi,
                      Eigen::Index size, const char* what) {
  if (lo.size() != size) return concat("'", lo_name, "' has size ", lo.size(), ", expected ", size, " (", what, ")");
  if (hi.size() != size) return concat("'", hi_name, "' has size ", hi.size(), ", expected ", size, " (", what, ")");
  if (auto m = firstNonFinite(lo_name, lo, true); !m.empty()) return m;
  if (auto m = firstNonFinite(hi_name, hi, true); !m.empty()) return m;
  const double inf = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < size; ++i) {
    if (lo(i) > hi(i)) return concat(lo_name, "(", i, ") = ", lo(i), " > ", hi_name, "(", i, ") = ", hi(i));
    if (lo(i) == inf) return concat(lo_name, "(", i, ") = +inf");
    if (hi(i) == -inf) return concat(hi_name, "(", i, ") = -inf");
  }
  return {};
}

}  // namespace

std::string validate(const Problem& p) {
  const Eigen::Index n = p.g.size();
  if (n == 0) return concat("no variables (g has size 0)");
  if (p.H.rows() != n || p.H.cols() != n)
    return concat("'H' is ", p.H.rows(), "x", p.H.cols(), ", expected ", n, "x", n, " (the size of g)");
  if (auto m = firstNonFinite("g", p.g, false); !m.empty()) return m;
  if (auto m = firstNonFinite("H", p.H, false); !m.empty()) return m;
  const double h_scale = std::max(1.0, p.H.cwiseAbs().maxCoeff());
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = j + 1; i < n; ++i)
      if (std::abs(p.H(i, j) - p.H(j, i)) > 1e-10 * h_scale)
        return concat("H is not symmetric: H(", i, ",", j, ") = ", p.H(i, j), " but H(", j, ",", i, ") = ", p.H(j, i));

  if (p.A_eq.rows() > 0 && p.A_eq.cols() != n)
    return concat("'A_eq' has ", p.A_eq.cols(), " columns, expected ", n, " (the size of g)");
  if (p.b_eq.size() != p.A_eq.rows())
    return concat("'b_eq' has size ", p.b_eq.size(), ", expected ", p.A_eq.rows(), " (the rows of A_eq)");
  if (auto m = firstNonFinite("A_eq", p.A_eq, false); !m.empty()) return m;
  if (auto m = firstNonFinite("b_eq", p.b_eq, false); !m.empty()) return m;

  if (p.C.rows() > 0 && p.C.cols() != n)
    return concat("'C' has ", p.C.cols(), " columns, expected ", n, " (the size of g)");
  if (auto m = firstNonFinite("C", p.C, false); !m.empty()) return m;
  if (auto m = checkPair("c_lo", p.c_lo, "c_hi", p.c_hi, p.C.rows(), "the rows of C"); !m.empty()) return m;

  if (p.hasBounds())
    if (auto m = checkPair("x_lo", p.x_lo, "x_hi", p.x_hi, n, "the size of g, or 0 for no bounds"); !m.empty())
      return m;
  return {};
}

std::string validateWarmStart(const Problem& p, const ActiveSet& w) {
  auto check = [&](const std::vector<Side>& sides, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                   const char* what) -> std::string {
    if (static_cast<Eigen::Index>(sides.size()) != lo.size())
      return concat("warm start '", what, "' has size ", sides.size(), ", expected ", lo.size());
    for (size_t i = 0; i < sides.size(); ++i) {
      const Side s = sides[i];
      if ((s == Side::kLower && std::isinf(lo(i))) || (s == Side::kUpper && std::isinf(hi(i))))
        return concat("warm start '", what, "'(", i, ") marks an infinite side active");
      if (s == Side::kEquality && lo(i) != hi(i))
        return concat("warm start '", what, "'(", i, ") is kEquality but the two sides differ");
      if (s != Side::kInactive && s != Side::kLower && s != Side::kUpper && s != Side::kEquality)
        return concat("warm start '", what, "'(", i, ") is not a valid Side");
    }
    return {};
  };
  if (auto m = check(w.rows, p.c_lo, p.c_hi, "rows"); !m.empty()) return m;
  if (p.hasBounds()) return check(w.bounds, p.x_lo, p.x_hi, "bounds");
  if (!w.bounds.empty())
    return concat("warm start 'bounds' has size ", w.bounds.size(), " but the problem has no bounds");
  return {};
}

int ActiveSet::size() const {
  auto count = [](const std::vector<Side>& v) {
    return static_cast<int>(std::count_if(v.begin(), v.end(), [](Side s) { return s != Side::kInactive; }));
  };
  return count(rows) + count(bounds);
}

double Problem::maxViolation(const Eigen::VectorXd& x) const {
  double worst = 0.0;
  if (A_eq.rows() > 0) worst = std::max(worst, (A_eq * x - b_eq).cwiseAbs().maxCoeff());
  if (C.rows() > 0) {
    const Eigen::VectorXd cx = C * x;
    worst = std::max(worst, (c_lo - cx).cwiseMax(cx - c_hi).maxCoeff());
  }
  if (hasBounds()) worst = std::max(worst, (x_lo - x).cwiseMax(x - x_hi).maxCoeff());
  return std::max(worst, 0.0);
}

}  // namespace dircon::qp
