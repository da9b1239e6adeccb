#pragma once
// A dense convex quadratic program
//
//     minimize    ½ xᵀ H x + gᵀ x                      x ∈ ℝⁿ
//     subject to  A_eq x = b_eq                        (m_eq rows)
//                 c_lo ≤ C x ≤ c_hi                    (m_in rows, two-sided)
//                 x_lo ≤   x ≤ x_hi                    (n bounds)
//
// Dimensions: H n×n symmetric positive semidefinite, g n; A_eq m_eq×n,
// b_eq m_eq; C m_in×n, c_lo, c_hi m_in; x_lo, x_hi n. Any of the constraint
// groups may be empty: A_eq and C with zero rows (any column count), x_lo and
// x_hi of size 0 meaning "no bounds". Inequality bounds may be ±∞ (that side
// is absent); a row with c_lo(i) = c_hi(i) (or a bound x_lo(i) = x_hi(i)) is
// an equality. Rows of A_eq may be linearly dependent as long as they are
// consistent.
//
// This is the problem of the QP controller of the paper (§III-C, eq. 24):
// x = (v̇, u, β, η) with tens to ~100 entries, the dynamics and the softened
// no-slip condition as A_eq, torque limits as bounds on u and β ≥ 0.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace dircon::qp {

struct Problem {
  Eigen::MatrixXd H;  ///< n×n, symmetric (checked to 1e-10 relative), PSD
  Eigen::VectorXd g;  ///< n
  Eigen::MatrixXd A_eq;  ///< m_eq×n (or 0 rows)
  Eigen::VectorXd b_eq;  ///< m_eq
  Eigen::MatrixXd C;     ///< m_in×n (or 0 rows)
  Eigen::VectorXd c_lo, c_hi;  ///< m_in each; -∞ / +∞ allowed
  Eigen::VectorXd x_lo, x_hi;  ///< n each, or both of size 0; -∞ / +∞ allowed

  int numVariables() const { return static_cast<int>(g.size()); }
  int numEqualities() const { return static_cast<int>(A_eq.rows()); }
  int numInequalities() const { return static_cast<int>(C.rows()); }
  bool hasBounds() const { return x_lo.size() > 0 || x_hi.size() > 0; }

  /// ½ xᵀHx + gᵀx.
  double objective(const Eigen::VectorXd& x) const { return 0.5 * x.dot(H * x) + g.dot(x); }
  /// Largest violation of any constraint at x (equalities, rows of C, bounds).
  double maxViolation(const Eigen::VectorXd& x) const;
};

/// Which side of a two-sided constraint is active.
enum class Side : signed char {
  kInactive = 0,
  kLower = 1,     ///< c_lo(i) = (Cx)(i), resp. x_lo(i) = x(i)
  kUpper = 2,     ///< (Cx)(i) = c_hi(i), resp. x(i) = x_hi(i)
  kEquality = 3,  ///< c_lo(i) = c_hi(i) (always active)
};

/// An active set: one Side per row of C and per variable (bounds). The
/// result of one solve, passed as the warm start of the next.
struct ActiveSet {
  std::vector<Side> rows;    ///< m_in
  std::vector<Side> bounds;  ///< n (empty if the problem has no bounds)
  int size() const;          ///< number of entries that are not kInactive
};

/// Empty if the problem is well formed; otherwise a message naming the first
/// problem found, e.g. "qp::Problem: c_lo(3) = 2 > c_hi(3) = 1",
/// "qp::Problem: H is not symmetric: H(0,2) = 1 but H(2,0) = 0.5",
/// "qp::Problem: 'A_eq' has 4 columns, expected 5 (the size of g)".
std::string validate(const Problem& problem);

/// Empty if `warm` fits `problem` (sizes, no kEquality on a two-sided row,
/// no active side that is infinite); otherwise a message naming the index.
std::string validateWarmStart(const Problem& problem, const ActiveSet& warm);

}  // namespace dircon::qp
