#include "multibody/kkt.h"
#include "multibody/row_space.h"

#include <sstream>
#include <string>

#include <Eigen/LU>
#include <Eigen/QR>

#include "common/error.h"

namespace dircon::multibody {

using Eigen::MatrixXd;
using Eigen::VectorXd;

std::vector<int> independentRowsBeyond(const MatrixXd& J, const std::vector<int>& base,
                                       const std::vector<int>& candidates) {
  for (const std::vector<int>* list : {&base, &candidates})
    for (int i : *list)
      if (i < 0 || i >= J.rows()) {
        std::ostringstream os;
        os << "independentRowsBeyond: argument '" << (list == &base ? "base" : "candidates") << "': row " << i
           << " is outside J's " << J.rows() << " rows";
        throw ArgumentError(os.str());
      }
  if (candidates.empty()) return {};
  MatrixXd W = J(candidates, Eigen::all);
  if (!base.empty()) {
    const MatrixXd B = J(base, Eigen::all).transpose();
    Eigen::ColPivHouseholderQR<MatrixXd> qr(B);
    qr.setThreshold(kRankTolerance);
    const MatrixXd Q = qr.householderQ() * MatrixXd::Identity(J.cols(), qr.rank());
    W -= (W * Q) * Q.transpose();
  }
  const double scale = J.rowwise().norm().maxCoeff();
  if (!(W.rowwise().norm().maxCoeff() > 1e-8 * scale)) return {};
  std::vector<int> keep;
  independentRows(W, keep);
  return keep;
}

VectorXd leastNormSolution(const MatrixXd& A, const VectorXd& b) {
  checkSize("leastNormSolution", "b", b.size(), A.rows());
  checkFinite("leastNormSolution", "A", A);
  checkFinite("leastNormSolution", "b", b);
  if (A.rows() == 0 || A.cols() == 0) return VectorXd::Zero(A.cols());
  Eigen::CompleteOrthogonalDecomposition<MatrixXd> cod(A);
  cod.setThreshold(kRankTolerance);
  return cod.solve(b);
}

VectorXd leastNormStep(const MatrixXd& Jr, const VectorXd& e) {
  checkSize("leastNormStep", "e", e.size(), Jr.rows());
  return Jr.transpose() * (Jr * Jr.transpose()).ldlt().solve(e);
}

MatrixXd rowDependence(const MatrixXd& J, const MatrixXd& Jr) {
  checkSize("rowDependence", "Jr (columns)", Jr.cols(), J.cols());
  return (Jr * Jr.transpose()).ldlt().solve(Jr * J.transpose()).transpose();
}

void kktSensitivity(const KktFactors<double>& fac, MatrixXd& R1_dx, MatrixXd& R2_dmu) {
  checkSize("kktSensitivity", "R1 (rows)", R1_dx.rows(), fac.J.cols());
  const Eigen::LLT<MatrixXd>& Hllt = fac.H_llt;
  if (fac.J.rows() == 0) {
    Hllt.solveInPlace(R1_dx);
    return;
  }
  checkSize("kktSensitivity", "R2 (rows)", R2_dmu.rows(), static_cast<Eigen::Index>(fac.rows.size()));
  checkSize("kktSensitivity", "R2 (columns)", R2_dmu.cols(), R1_dx.cols());
  Hllt.matrixL().solveInPlace(R1_dx);
  R2_dmu.noalias() -= fac.Z.transpose() * R1_dx;
  fac.ZtZ_llt.solveInPlace(R2_dmu);
  R1_dx.noalias() += fac.Z * R2_dmu;
  Hllt.matrixU().solveInPlace(R1_dx);
}

MatrixXd forceSensitivity(const KktFactors<double>& fac, const MatrixXd& dmu, const MatrixXd& P,
                          const MatrixXd& dJw_dq) {
  MatrixXd dlambda = leastNormForce(fac, dmu);  // T (TᵀT)⁻¹ dμ; dμ at full rank
  const Eigen::Index d = fac.J.rows(), n = fac.J.cols();
  if (static_cast<Eigen::Index>(fac.rows.size()) == d) return dlambda;
  checkSize("forceSensitivity", "P (rows)", P.rows(), d);
  checkSize("forceSensitivity", "dJw_dq (rows)", dJw_dq.rows(), d);
  MatrixXd JtB(n, dJw_dq.cols());
  JtB.noalias() = fac.J.transpose() * dJw_dq;
  MatrixXd null_term = dJw_dq;
  null_term.noalias() -= P * JtB;  // N ∂(J w)/∂q
  dlambda.leftCols(dJw_dq.cols()) += null_term;
  return dlambda;
}

KktSolution<double> solveKkt(const MatrixXd& H, const MatrixXd& G, const MatrixXd& W, const VectorXd& f,
                             const VectorXd& b) {
  const char* where = "solveKkt";
  checkSize(where, "H (columns)", H.cols(), H.rows());
  checkSize(where, "G (columns)", G.cols(), H.rows());
  checkSize(where, "W (rows)", W.rows(), G.rows());
  checkSize(where, "W (columns)", W.cols(), H.rows());
  checkSize(where, "f", f.size(), H.rows());
  checkSize(where, "b", b.size(), G.rows());
  if (W == G) {
    KktFactors<double> fac;
    fac.J = G;
    return solveKkt<double>(H, f, b, fac);
  }
  const Eigen::LLT<MatrixXd> Hllt(H);
  KktSolution<double> s;
  s.x = Hllt.solve(f);
  std::vector<int> rows;
  s.rank = independentRows(G, rows);
  const MatrixXd Gr = G(rows, Eigen::all), Wr = W(rows, Eigen::all);
  const MatrixXd HinvWt = Hllt.solve(Wr.transpose());  // nv x r
  const MatrixXd A = Gr * HinvWt;                      // r x r
  const VectorXd lam_r = A.fullPivLu().solve(VectorXd(b(rows)) - Gr * s.x);
  s.x += HinvWt * lam_r;
  s.force = leastNormSolution(W.transpose(), Wr.transpose() * lam_r);
  return s;
}

}  // namespace dircon::multibody
