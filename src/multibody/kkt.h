#pragma once
// The saddle-point (KKT) system of a constrained mechanical system, the
// choice of independent constraint rows and least-norm solutions: the one
// implementation that the constrained dynamics (dynamics.h, its derivatives),
// the DIRCON transcription, the IDA reference and the simulator share.
//
// Notation: H (nv x nv, SPD) the mass matrix, J (d x nv) the constraint rows,
// possibly rank-deficient (toe and heel of one foot held in 3D, a redundant
// loop); r = rank(J) and J_r (r x nv) the independent rows chosen by
// independentRows; J = T J_r with T = J J_rᵀ (J_r J_rᵀ)⁻¹ (d x r), the
// identity on the chosen rows.
#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "common/check.h"
#include "common/error.h"
#include "multibody/scalar.h"
#include "multibody/spatial.h"

namespace dircon::multibody {

/// b ← M⁻¹ b for a vector b, with M an LLT factorisation or a triangular view
/// of a matrix of scalar S. The solve runs on b as an n x 1 matrix (Eigen's
/// dynamic-column path), not as a vector: Eigen's vector triangular solve
/// (TriangularSolverVector.h) skips an entry whose value is exactly 0
/// (numext::not_equal_strict), which for the autodiff scalar drops that
/// entry's derivative: e.g. at rest the floating-base x row of H v̇ = B u − C
/// is exactly 0 while its derivatives are not. Every vector solve of the
/// templated dynamics goes through here; double takes Eigen's vector path unchanged.
template <class Solver, class Derived>
void solveVectorInPlace(const Solver& M, Eigen::MatrixBase<Derived>& b) {
  static_assert(Derived::ColsAtCompileTime == 1, "solveVectorInPlace: b must be a vector");
  using S = typename Derived::Scalar;
  if constexpr (std::is_same_v<S, double>) {
    M.solveInPlace(b);
  } else {
    MatX<S> B = b;  // n x 1, dynamic columns
    M.solveInPlace(B);
    b = B.col(0);
  }
}

/// x = M⁻¹ b for a vector b (see solveVectorInPlace).
template <class Solver, class Derived>
VecX<typename Derived::Scalar> solveVector(const Solver& M, const Eigen::MatrixBase<Derived>& b) {
  VecX<typename Derived::Scalar> x = b;
  solveVectorInPlace(M, x);
  return x;
}

/// Relative tolerance used to decide the rank of J.
constexpr double kRankTolerance = 1e-9;

/// Numerical rank r of J (d x nv) and the indices of r linearly independent
/// rows, ascending. Row-pivoted modified Gram-Schmidt (the same pivots as a
/// column-pivoted QR of Jᵀ): each step takes the row with the largest
/// residual norm ρ_k and stops once ρ_k ≤ kRankTolerance · ρ_0; residual
/// norms are recomputed, not downdated. Stops at the rank, so it is cheaper
/// than a full QR when J is rank-deficient.
inline int independentRows(const Eigen::MatrixXd& J, std::vector<int>& rows) {
  const Eigen::Index d = J.rows(), n = J.cols();
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> W = J;  // residual rows
  Eigen::VectorXd rho2 = W.rowwise().squaredNorm();  // -1 marks a chosen row
  rows.clear();
  double rho0 = 0.0;
  for (Eigen::Index k = 0; k < std::min(d, n); ++k) {
    Eigen::Index best = 0;
    const double rho = std::sqrt(std::max(rho2.maxCoeff(&best), 0.0));
    if (k == 0) rho0 = rho;
    if (!(rho > kRankTolerance * rho0)) break;
    rows.push_back(static_cast<int>(best));
    const Eigen::RowVectorXd e = W.row(best) / rho;
    rho2(best) = -1.0;
    for (Eigen::Index i = 0; i < d; ++i) {
      if (rho2(i) < 0.0) continue;
      W.row(i) -= W.row(i).dot(e) * e;
      rho2(i) = W.row(i).squaredNorm();
    }
  }
  std::sort(rows.begin(), rows.end());
  return static_cast<int>(rows.size());
}

/// Indices (into `candidates`, ascending) of the rows J[candidates] that stay
/// linearly independent once the rows J[base] are held: independentRows of
/// the candidates' residuals after projecting out span(J[base]ᵀ) (a
/// column-pivoted QR of J[base]ᵀ at kRankTolerance). Empty when every
/// residual is below 1e-8 × the largest row norm of J. Throws ArgumentError
/// on an index outside J's rows.
std::vector<int> independentRowsBeyond(const Eigen::MatrixXd& J, const std::vector<int>& base,
                                       const std::vector<int>& candidates);

/// x = argmin ‖x‖ over the least-squares solutions of A x = b (A: m x n,
/// b: m), by a complete orthogonal decomposition with rank threshold
/// kRankTolerance. Covers the least-norm force λ = (Wᵀ)⁺ g with Wᵀλ = g
/// (A = Wᵀ), the force on independent rows λ_r with J_rᵀλ_r = Jᵀλ, and the
/// least-norm correction J_r⁺ e. Throws ArgumentError if b has not m rows or
/// A or b is not finite.
Eigen::VectorXd leastNormSolution(const Eigen::MatrixXd& A, const Eigen::VectorXd& b);

/// The factorisations and the row choice of one solveKkt call, kept so that
/// the derivatives of the constrained dynamics (derivatives.h,
/// analytic_derivatives.h) reuse them. With H = L Lᵀ, the r independent rows
/// J_r (`rows`, ascending; the other d − r rows `others`), Z = L⁻¹ J_rᵀ and,
/// when r < d, T_o = J_o J_rᵀ (J_r J_rᵀ)⁻¹ (T on `others`):
template <class S>
struct KktFactors {
  Eigen::LLT<MatX<S>> H_llt;       ///< H = L Lᵀ (nv x nv)
  MatX<S> J;                       ///< d x nv; the caller's input to solveKkt
  std::vector<int> rows, others;   ///< r and d − r row indices of J
  MatX<S> Jr;                      ///< J_r, r x nv
  MatX<S> Z;                       ///< L⁻¹ J_rᵀ, nv x r
  Eigen::LLT<MatX<S>> ZtZ_llt;     ///< ZᵀZ = J_r H⁻¹ J_rᵀ (r x r)
  Eigen::LLT<MatX<S>> JrJrT_llt;   ///< J_r J_rᵀ (r x r); only when r < d
  MatX<S> To;                      ///< T_o, (d − r) x r; 0 rows at full rank
  Eigen::LLT<MatX<S>> TtT_llt;     ///< TᵀT = 1 + T_oᵀ T_o (r x r); only when r < d
};

/// Solution of a KKT system: x (nv), the least-norm force on all d rows, and r.
template <class S>
struct KktSolution {
  VecX<S> x;
  VecX<S> force;
  int rank = 0;
};

/// λ = T (TᵀT)⁻¹ μ, column by column (μ: r x c, λ: d x c): the least-norm
/// force on all d rows of fac.J with Jᵀλ = J_rᵀμ, from the factors of a
/// solveKkt call; λ = μ at full rank. T is the identity on fac.rows and T_o
/// on fac.others, so TᵀT = 1 + T_oᵀT_o is the only solve.
template <class S, class Derived>
typename Derived::PlainObject leastNormForce(const KktFactors<S>& fac, const Eigen::MatrixBase<Derived>& mu) {
  const int r = static_cast<int>(fac.rows.size()), d = static_cast<int>(fac.J.rows());
  checkSize("leastNormForce", "mu (rows)", mu.rows(), r);
  typename Derived::PlainObject M = mu;
  if (r == d) return M;
  if constexpr (Derived::ColsAtCompileTime == 1) solveVectorInPlace(fac.TtT_llt, M);
  else fac.TtT_llt.solveInPlace(M);
  typename Derived::PlainObject out(d, mu.cols());
  for (int i = 0; i < r; ++i) out.row(fac.rows[i]) = M.row(i);
  for (int k = 0; k < d - r; ++k) out.row(fac.others[k]).noalias() = fac.To.row(k) * M;
  return out;
}

/// P = (Jᵀ)⁺ = T (TᵀT)⁻¹ (J_r J_rᵀ)⁻¹ J_r (d x nv) from the factors of a
/// rank-deficient solveKkt call (r < d): λ = P f is the least-norm force
/// with Jᵀλ = f for f in range(Jᵀ), and N = 1 − P Jᵀ projects onto null(Jᵀ).
template <class S>
MatX<S> forcePseudoInverse(const KktFactors<S>& fac) {
  if (!(fac.rows.size() < static_cast<size_t>(fac.J.rows())))
    throw ArgumentError("forcePseudoInverse: argument 'fac': needs the factors of a rank-deficient J (r < d)");
  MatX<S> Pr = fac.Jr;
  fac.JrJrT_llt.solveInPlace(Pr);
  return leastNormForce(fac, Pr);
}

/// The KKT sensitivity: implicit differentiation of a solveKkt solution
/// (x, μ) in c directions at once, shared by both derivative paths of the
/// constrained dynamics (derivatives.cpp, analytic_derivatives.cpp). With
/// the factors of that solveKkt call and the right-hand sides R1 (nv x c)
/// and R2 (r x c, on fac.rows) of
///   H dx − J_rᵀ dμ = R1,   J_r dx = R2,
/// by the half-solves of the values (X = L⁻¹R1, Z = L⁻¹J_rᵀ):
///   (ZᵀZ) dμ = R2 − ZᵀX,   dx = L⁻ᵀ (X + Z dμ);
/// dx overwrites R1 and dμ R2. Without rows (d = 0), dx = H⁻¹R1.
void kktSensitivity(const KktFactors<double>& fac, Eigen::MatrixXd& R1_dx, Eigen::MatrixXd& R2_dmu);

/// The derivative of solveKkt's least-norm force λ = T (TᵀT)⁻¹ μ in the
/// directions of dμ (r x c, from kktSensitivity): at constant rank
///   dλ = T (TᵀT)⁻¹ dμ + N ∂(J w)/∂q,   N = 1 − P Jᵀ,  w = Pᵀλ,
/// P = forcePseudoInverse(fac); the second term (rank-deficient J only,
/// added to the first nq columns) from the caller's dJw_dq = ∂(J(q) w)/∂q at
/// fixed w (d x nq). At full rank dλ = dμ and P, dJw_dq are not read.
Eigen::MatrixXd forceSensitivity(const KktFactors<double>& fac, const Eigen::MatrixXd& dmu, const Eigen::MatrixXd& P,
                                 const Eigen::MatrixXd& dJw_dq);

/// Solves the KKT system with the rows J of fac.J (d x nv, set by the
/// caller; d may be 0):
///   H x = f + Jᵀλ,   J x = b          (H: nv x nv SPD; f: nv; b: d)
/// e.g. H v̇ + C = B u + Jᵀλ, J v̇ + J̇v = 0 (paper eqs. 2, 5) with
/// f = B u − C, b = −J̇v. The rows J_r (independentRows of the double values
/// of J) give the full-rank system
///   (J_r H⁻¹ J_rᵀ) μ = b_r − J_r H⁻¹ f,   x = H⁻¹ (f + J_rᵀ μ),
/// formed as ZᵀZ with Z = L⁻¹ J_rᵀ (half the work of H⁻¹ J_rᵀ); the rows
/// must be consistent (b = T b_r, true for b = −J̇v at constant rank). λ is
/// the least-norm force with Jᵀλ = J_rᵀμ: λ = T (TᵀT)⁻¹ μ (λ = μ at full
/// rank). Every step is smooth at constant rank, so autodiff through it
/// gives the exact derivative. fac receives the factorisations.
template <class S>
KktSolution<S> solveKkt(const MatX<S>& H, const VecX<S>& f, const VecX<S>& b, KktFactors<S>& fac) {
  const Eigen::Index nv = H.rows();
  const int d = static_cast<int>(fac.J.rows());
  checkSize("solveKkt", "J (columns)", fac.J.cols(), nv);
  checkSize("solveKkt", "f", f.size(), nv);
  checkSize("solveKkt", "b", b.size(), d);
  fac.H_llt.compute(H);
  const auto& Hllt = fac.H_llt;
  KktSolution<S> out;
  fac.rows.clear();
  fac.others.clear();
  if (d == 0) {
    fac.Jr.resize(0, nv);
    fac.Z.resize(nv, 0);
    fac.To.resize(0, 0);
    out.x = solveVector(Hllt, f);
    out.force.resize(0);
    return out;
  }
  const MatX<S>& J = fac.J;
  // Rank and independent rows from the double values.
  const int r = independentRows(valuesOf(J), fac.rows);
  const std::vector<int>& rows = fac.rows;
  out.rank = r;
  fac.Jr = J(rows, Eigen::all);
  const MatX<S>& Jr = fac.Jr;
  const VecX<S> a0 = solveVector(Hllt, f);
  // J_r H⁻¹ J_rᵀ = ZᵀZ (r x r, SPD) and H⁻¹ J_rᵀ μ = L⁻ᵀ (Z μ).
  fac.Z = Jr.transpose();
  Hllt.matrixL().solveInPlace(fac.Z);
  MatX<S> Lambda_inv(r, r);
  Lambda_inv.noalias() = fac.Z.transpose() * fac.Z;
  fac.ZtZ_llt.compute(Lambda_inv);
  VecX<S> rhs = b(rows);
  rhs.noalias() -= Jr * a0;
  const VecX<S> mu = solveVector(fac.ZtZ_llt, rhs);
  VecX<S> dx = fac.Z * mu;
  solveVectorInPlace(Hllt.matrixU(), dx);
  out.x = a0 + dx;
  if (r == d) {
    // Full rank: λ = μ up to the row order (rows is then 0..d-1).
    fac.To.resize(0, r);
    out.force = mu;
    return out;
  }
  // T (d x r) is the identity on the selected rows; only the other rows
  // T_o = J_o J_rᵀ (J_r J_rᵀ)⁻¹ are formed, and TᵀT = 1 + T_oᵀ T_o.
  for (int i = 0, k = 0; i < d; ++i) {
    if (k < r && rows[k] == i) ++k;
    else fac.others.push_back(i);
  }
  const std::vector<int>& others = fac.others;
  const MatX<S> Jo = J(others, Eigen::all);
  MatX<S> JrJrT(r, r);
  JrJrT.noalias() = Jr * Jr.transpose();
  fac.JrJrT_llt.compute(JrJrT);
  MatX<S> JrJoT(r, d - r);
  JrJoT.noalias() = Jr * Jo.transpose();
  fac.To = fac.JrJrT_llt.solve(JrJoT).transpose();  // (d - r) x r
  MatX<S> TtT = MatX<S>::Identity(r, r);
  TtT.noalias() += fac.To.transpose() * fac.To;
  fac.TtT_llt.compute(TtT);
  out.force = leastNormForce(fac, mu);
  return out;
}

/// The KKT system with separate held rows G and force rows W (k x nv each,
/// e.g. a sliding contact holds its normal row and pushes along the normal
/// plus μ times the slip direction):
///   H x = f + Wᵀ Λ,   G x = b          (f: nv; b: k)
/// on the independent rows r of G (independentRows): (G_r H⁻¹ W_rᵀ) Λ_r =
/// b_r − G_r H⁻¹ f (full-pivot LU: not symmetric when W ≠ G), x = H⁻¹(f +
/// W_rᵀΛ_r), and Λ over all k rows the least-norm solution of WᵀΛ = W_rᵀΛ_r
/// (leastNormSolution). When W equals G this is solveKkt. Throws
/// ArgumentError on mismatched sizes.
KktSolution<double> solveKkt(const Eigen::MatrixXd& H, const Eigen::MatrixXd& G, const Eigen::MatrixXd& W,
                             const Eigen::VectorXd& f, const Eigen::VectorXd& b);

}  // namespace dircon::multibody

// Specialisations instantiated once, in instantiations_{double,ad}.cpp (instantiations.h).
#include "multibody/instantiations.h"
namespace dircon::multibody {
DIRCON_MULTIBODY_KKT_INSTANTIATIONS(extern, double)
DIRCON_MULTIBODY_KKT_INSTANTIATIONS(extern, AD)
}  // namespace dircon::multibody
