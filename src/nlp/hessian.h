#pragma once
// The exact Hessian of the Lagrangian, for Ipopt's hessian_approximation
// "exact" (ipopt_solver.h):
//
//   ∇²L(z) = σ Σ_costs ∇²c(z_c) + Σ_constraints Σ_r λ_r ∇²g_r(z_g),
//
// σ = Ipopt's obj_factor, λ its constraint multipliers. Every binding touches
// only its own local variables (a knot, or the two knots, slacks and h of a
// segment), so its Hessian is one dense vars x vars block at those indices:
// the global pattern is the union of the blocks' lower triangles, assembled
// once (LagrangianHessian), and each evaluation adds every block into it.
//
// A term gives its block through Term::hessian (term.h). The dynamics terms
// (AutoDiffTerm) take it by forward-over-forward autodiff of their templated
// eval<S>() with S = multibody::AD2 (multibody/second_order_ad.h; instantiated
// in transcription/term_hessians.cpp); the quadratic costs are analytic and
// the linear terms have none.
#include <algorithm>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/error.h"
#include "multibody/second_order_ad.h"
#include "nlp/problem.h"

namespace dircon::nlp {

/// H = Σ_r w_r ∇²f_r(z) (nz x nz, symmetric) of a templated vector function f
/// (as multibody::autodiffJacobian takes it: `template <class S> void
/// operator()(const VecX<S>& z, VecX<S>& out) const`), by forward-over-forward
/// AD: the directions are cut in chunks of c = kMaxDirections and every pair
/// of chunks I <= J is one pass of f on AD2 (inner seeds I, outer seeds J),
/// ⌈nz/c⌉(⌈nz/c⌉+1)/2 passes in all; the J < I blocks are the transposes.
/// If f is affine in the variables from `affine_from` on (jointly: every
/// ∂²f/∂z_i∂z_j with i, j ≥ affine_from is 0), the chunk pairs that lie
/// entirely there are skipped (left 0).
template <class F>
void autodiffWeightedHessian(const F& f, const Eigen::VectorXd& z, const Eigen::VectorXd& w, Eigen::MatrixXd& H,
                             int affine_from = -1) {
  constexpr int c = multibody::kMaxDirections;
  const int nz = static_cast<int>(z.size());
  const int nonlinear = affine_from < 0 ? nz : std::min(affine_from, nz);
  H.setZero(nz, nz);
  multibody::VecX<multibody::AD2> zad(nz);
  multibody::VecX<multibody::AD2> out;
  for (int I = 0; I < nonlinear; I += c) {
    const int wi = std::min(c, nz - I);
    for (int J = I; J < nz; J += c) {
      const int wj = std::min(c, nz - J);
      for (int i = 0; i < nz; ++i) {
        multibody::AD v(z(i));
        v.derivatives().setZero();
        if (i >= I && i < I + wi) v.derivatives()(i - I) = 1.0;
        zad(i).value() = v;
        for (int b = 0; b < c; ++b) {
          zad(i).derivatives()(b).value() = (i >= J && i < J + wj && i - J == b) ? 1.0 : 0.0;
          zad(i).derivatives()(b).derivatives().setZero();
        }
      }
      f(zad, out);
      if (out.size() != w.size())
        throw ArgumentError("autodiffWeightedHessian: " + std::to_string(w.size()) + " weights for " +
                            std::to_string(out.size()) + " rows");
      for (Eigen::Index r = 0; r < out.size(); ++r) {
        if (w(r) == 0.0) continue;
        for (int b = 0; b < wj; ++b)
          H.block(I, J + b, wi, 1) += w(r) * out(r).derivatives()(b).derivatives().head(wi);
      }
    }
  }
  for (int j = 0; j < nz; ++j)
    for (int i = j + 1; i < nz; ++i) H(i, j) = H(j, i);
}

/// The lower-triangular sparsity of ∇²L for a Problem (row >= column, each
/// (row, column) once) and its values, in Ipopt's eval_h triplet order.
/// The pattern is fixed at construction: add no bindings to the problem
/// afterwards.
class LagrangianHessian {
 public:
  explicit LagrangianHessian(const Problem& problem);
  int nonzeros() const { return static_cast<int>(rows_.size()); }
  const std::vector<int>& rows() const { return rows_; }
  const std::vector<int>& cols() const { return cols_; }
  /// values (nonzeros()) of σ ∇²(Σ costs) + Σ λ_r ∇²g_r at z; λ has
  /// problem.numConstraints() entries. Bindings whose weights are all zero
  /// are skipped.
  void values(const Eigen::VectorXd& z, double obj_factor, const Eigen::VectorXd& lambda,
              Eigen::VectorXd& values) const;

 private:
  /// Where each entry (i, j) of a binding's local block goes: slot[i + j·vars]
  /// for i, j with global row >= column, -1 otherwise (the other triangle).
  struct Block {
    const Binding* binding = nullptr;
    bool is_cost = false;
    std::vector<int> slot;
  };
  const Problem& problem_;
  std::vector<Block> blocks_;
  std::vector<int> rows_, cols_;
};

}  // namespace dircon::nlp
