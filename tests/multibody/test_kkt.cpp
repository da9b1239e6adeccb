// The shared KKT solve, independent-row choice and least-norm solutions of
// multibody/kkt.h against dense reference solves.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <iostream>
#include <random>
#include <string>

#include <Eigen/Dense>

#include "common/error.h"
#include "common/random.h"
#include "multibody/kkt.h"

namespace dircon::multibody {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr std::uint64_t kSeed = 20261215;

struct Rng {
  Rng() : rng(kSeed) { std::cout << "test_kkt: seed " << kSeed << "\n"; }
  MatrixXd matrix(int r, int c) {
    MatrixXd A(r, c);
    for (int j = 0; j < c; ++j)
      for (int i = 0; i < r; ++i) A(i, j) = standardNormal(rng);
    return A;
  }
  MatrixXd spd(int n) {
    const MatrixXd A = matrix(n, n);
    return A * A.transpose() + n * MatrixXd::Identity(n, n);
  }
  std::mt19937_64 rng;
};

double maxAbs(const MatrixXd& A) { return A.size() ? A.cwiseAbs().maxCoeff() : 0.0; }

/// [H −Jᵀ; J 0] [x; λ] = [f; b] by a dense LU of the whole KKT matrix.
void denseKkt(const MatrixXd& H, const MatrixXd& J, const VectorXd& f, const VectorXd& b, VectorXd& x,
              VectorXd& lambda) {
  const int n = static_cast<int>(H.rows()), d = static_cast<int>(J.rows());
  MatrixXd K = MatrixXd::Zero(n + d, n + d);
  K.topLeftCorner(n, n) = H;
  K.topRightCorner(n, d) = -J.transpose();
  K.bottomLeftCorner(d, n) = J;
  VectorXd rhs(n + d);
  rhs << f, b;
  const VectorXd s = K.fullPivLu().solve(rhs);
  x = s.head(n);
  lambda = s.tail(d);
}

TEST(Kkt, FullRankMatchesDenseSolve) {
  Rng g;
  const int n = 7, d = 3;
  const MatrixXd H = g.spd(n), J = g.matrix(d, n);
  const VectorXd f = g.matrix(n, 1), b = g.matrix(d, 1);
  KktFactors<double> fac;
  fac.J = J;
  const KktSolution<double> s = solveKkt<double>(H, f, b, fac);
  VectorXd x, lambda;
  denseKkt(H, J, f, b, x, lambda);
  EXPECT_EQ(s.rank, d);
  EXPECT_LT(maxAbs(s.x - x), 1e-11 * (1.0 + maxAbs(x)));
  EXPECT_LT(maxAbs(s.force - lambda), 1e-11 * (1.0 + maxAbs(lambda)));
  EXPECT_TRUE(fac.others.empty());
}

TEST(Kkt, RankDeficientGivesLeastNormForce) {
  Rng g;
  const int n = 8, r = 3, d = 5;
  const MatrixXd H = g.spd(n), Jr = g.matrix(r, n);
  // Rows 1 and 4 are combinations of the others: J = T J_r, rank 3 of 5.
  MatrixXd J(d, n);
  J.row(0) = Jr.row(0);
  J.row(2) = Jr.row(1);
  J.row(3) = Jr.row(2);
  J.row(1) = 2.0 * Jr.row(0) - 0.5 * Jr.row(2);
  J.row(4) = Jr.row(1) + Jr.row(2);
  const VectorXd f = g.matrix(n, 1), x_star = g.matrix(n, 1);
  const VectorXd b = J * x_star;  // consistent right-hand side
  KktFactors<double> fac;
  fac.J = J;
  const KktSolution<double> s = solveKkt<double>(H, f, b, fac);
  EXPECT_EQ(s.rank, r);
  ASSERT_EQ(fac.others.size(), 2u);
  // x from the full-rank system on the chosen rows.
  VectorXd x_ref, mu_ref;
  denseKkt(H, J(fac.rows, Eigen::all), f, b(fac.rows), x_ref, mu_ref);
  EXPECT_LT(maxAbs(s.x - x_ref), 1e-10 * (1.0 + maxAbs(x_ref)));
  EXPECT_LT(maxAbs(J * s.x - b), 1e-10 * (1.0 + maxAbs(b)));
  // λ: the least-norm solution of Jᵀλ = H x − f (pseudo-inverse by SVD).
  const VectorXd g_force = H * s.x - f;
  const Eigen::JacobiSVD<MatrixXd> svd(J.transpose(), Eigen::ComputeThinU | Eigen::ComputeThinV);
  const VectorXd lambda_ref = svd.solve(g_force);
  EXPECT_LT(maxAbs(s.force - lambda_ref), 1e-9 * (1.0 + maxAbs(lambda_ref)));
  EXPECT_LT(maxAbs(J.transpose() * s.force - g_force), 1e-9 * (1.0 + maxAbs(g_force)));
  EXPECT_LT(maxAbs(leastNormSolution(J.transpose(), g_force) - lambda_ref), 1e-9 * (1.0 + maxAbs(lambda_ref)));
  // P = (Jᵀ)⁺ from the factors.
  const MatrixXd P_ref = svd.solve(MatrixXd::Identity(n, n));
  EXPECT_LT(maxAbs(forcePseudoInverse(fac) - P_ref), 1e-9 * (1.0 + maxAbs(P_ref)));
}

TEST(Kkt, SeparateForceRows) {
  Rng g;
  const int n = 6, k = 3;
  const MatrixXd H = g.spd(n), G = g.matrix(k, n);
  MatrixXd W = G;
  W.row(1) += 0.3 * g.matrix(1, n);  // a sliding row pushes off its held direction
  const VectorXd f = g.matrix(n, 1), b = g.matrix(k, 1);
  const KktSolution<double> s = solveKkt(H, G, W, f, b);
  EXPECT_EQ(s.rank, k);
  EXPECT_LT(maxAbs(H * s.x - f - W.transpose() * s.force), 1e-10 * (1.0 + maxAbs(f)));
  EXPECT_LT(maxAbs(G * s.x - b), 1e-10 * (1.0 + maxAbs(b)));
  // With W = G the general entry point is the symmetric solve.
  KktFactors<double> fac;
  fac.J = G;
  const KktSolution<double> sym = solveKkt<double>(H, f, b, fac);
  const KktSolution<double> gen = solveKkt(H, G, G, f, b);
  EXPECT_EQ(maxAbs(sym.x - gen.x), 0.0);
  EXPECT_EQ(maxAbs(sym.force - gen.force), 0.0);
}

TEST(Kkt, NoRows) {
  Rng g;
  const MatrixXd H = g.spd(4);
  const VectorXd f = g.matrix(4, 1);
  KktFactors<double> fac;
  fac.J.resize(0, 4);
  const KktSolution<double> s = solveKkt<double>(H, f, VectorXd(0), fac);
  EXPECT_EQ(s.rank, 0);
  EXPECT_EQ(s.force.size(), 0);
  EXPECT_LT(maxAbs(H * s.x - f), 1e-12 * (1.0 + maxAbs(f)));
}

TEST(Kkt, IndependentRowsAndRowsBeyond) {
  MatrixXd J(4, 3);
  J << 1, 0, 0,   //
      2, 0, 0,    // = 2 × row 0
      0, 1, 0,    //
      1, 1, 0;    // = row 0 + row 2
  std::vector<int> rows;
  EXPECT_EQ(independentRows(J, rows), 2);
  // Largest residual first (row 1), then the first of the tied rows 2 and 3.
  EXPECT_EQ(rows, (std::vector<int>{1, 2}));
  // With row 0 held, of rows {1, 2, 3} only one stays independent (row 2 or 3).
  const std::vector<int> beyond = independentRowsBeyond(J, {0}, {1, 2, 3});
  EXPECT_EQ(beyond, (std::vector<int>{1}));  // index into candidates: row 2
  EXPECT_TRUE(independentRowsBeyond(J, {0, 2}, {1, 3}).empty());
}

TEST(Kkt, BadInputIsRefused) {
  Rng g;
  const MatrixXd H = g.spd(4), J = g.matrix(2, 4);
  KktFactors<double> fac;
  fac.J = J;
  auto message = [](auto&& call) {
    try {
      call();
    } catch (const ArgumentError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string wrong_b = message([&] { solveKkt<double>(H, VectorXd::Zero(4), VectorXd::Zero(3), fac); });
  EXPECT_NE(wrong_b.find("solveKkt"), std::string::npos) << wrong_b;
  EXPECT_NE(wrong_b.find("'b'"), std::string::npos) << wrong_b;
  const std::string wrong_w = message([&] { solveKkt(H, J, g.matrix(3, 4), VectorXd::Zero(4), VectorXd::Zero(2)); });
  EXPECT_NE(wrong_w.find("'W (rows)'"), std::string::npos) << wrong_w;
  MatrixXd A = J;
  A(1, 2) = std::nan("");
  const std::string nan = message([&] { leastNormSolution(A, VectorXd::Zero(2)); });
  EXPECT_NE(nan.find("leastNormSolution"), std::string::npos) << nan;
  EXPECT_NE(nan.find("'A'"), std::string::npos) << nan;
  const std::string row = message([&] { independentRowsBeyond(J, {5}, {0}); });
  EXPECT_NE(row.find("'base'"), std::string::npos) << row;
  solveKkt<double>(H, VectorXd::Zero(4), VectorXd::Zero(2), fac);  // full rank
  const std::string full = message([&] { forcePseudoInverse(fac); });
  EXPECT_NE(full.find("rank-deficient"), std::string::npos) << full;
}

}  // namespace
}  // namespace dircon::multibody
