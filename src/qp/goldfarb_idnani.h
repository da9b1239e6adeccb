#pragma once
// Internal pieces of the QP solver (see solver.h for the method):
// StandardForm, the problem with every constraint one-sided and every row
// normalised, and GoldfarbIdnani, the dual active-set iteration for a
// positive definite Hessian.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Householder>
#include <Eigen/Core>

#include "qp/problem.h"
#include "qp/solver.h"
#include "qp/status.h"

namespace dircon::qp::detail {

/// One one-sided constraint nᵀx ≥ rhs (or nᵀx = rhs when `equality`), with
/// n = sign·(row of A_eq or C)/scale, or n = sign·e_index for a bound.
struct Constraint {
  enum class Kind : signed char { kEqRow, kRow, kBound };
  Kind kind;
  int index;     ///< row of A_eq or C, or variable
  double sign;   ///< +1 lower side (or equality), −1 upper side
  double rhs;    ///< normalised right-hand side
  double scale;  ///< ‖row‖ (1 for bounds): original multiplier = sign·u/scale
  bool equality;
};

/// The problem in the solver's form. Equalities come first in `cons`.
struct StandardForm {
  int n = 0;
  Eigen::MatrixXd Ne;  ///< n×m_eq, normalised rows of A_eq as columns
  Eigen::MatrixXd Nr;  ///< n×m_in, normalised rows of C as columns
  std::vector<Constraint> cons;
  int num_equalities = 0;
  /// cons index of each side (−1 if that side is absent or the row is zero).
  std::vector<int> row_lower, row_upper, bound_lower, bound_upper;
  /// Non-empty if a zero row or the data alone already make the problem infeasible.
  std::string infeasible;

  /// Builds the form from a validated problem (reusing this object's storage).
  void assign(const Problem& p, double feasibility_tol);

  double dot(const Constraint& c, const Eigen::VectorXd& v) const;
  /// out = n_c (with its sign), n entries.
  void normal(const Constraint& c, Eigen::VectorXd& out) const;
  /// d = Jᵀ n_c.
  void jacobianTimesNormal(const Constraint& c, const Eigen::MatrixXd& J, Eigen::VectorXd& d) const;
  /// H + ρ Σ_eq n nᵀ and g − ρ Σ_eq rhs·n over all equalities.
  void augmentWithEqualities(double rho, Eigen::MatrixXd& H, Eigen::VectorXd& g) const;
  /// Constraint ids of the active sides of an ActiveSet (kEquality entries are skipped).
  std::vector<int> idsOf(const ActiveSet& warm) const;

 private:
  std::vector<Constraint> ineq_;  ///< scratch of assign()
};

/// The Goldfarb–Idnani iteration on min ½xᵀHx + gᵀx with H ≻ 0 (factored once
/// by factor(); solve() may then be called for several g, e.g. by the
/// proximal loop). The object is reusable scratch: its matrices keep their
/// storage from one problem to the next of the same size.
class GoldfarbIdnani {
 public:
  /// The form and settings must outlive the following factor() / solve() calls.
  void bind(const StandardForm& form, const Settings& settings);

  /// Cholesky of H; false if it fails or the factor is numerically singular
  /// (min/max diagonal of L below 1e-7). H must outlive the solve() calls.
  bool factor(const Eigen::MatrixXd& H);

  /// Runs the iteration from the unconstrained minimiser, warm started with
  /// the constraint ids `warm`. Fills x(), multipliers(), active().
  Status solve(const Eigen::VectorXd& g, const std::vector<int>& warm, int max_iterations);

  const Eigen::VectorXd& x() const { return x_; }
  /// Multiplier of active()[j] (normalised constraint) at position j.
  double multiplier(int j) const { return u_(j); }
  const std::vector<int>& active() const { return active_; }
  std::vector<int> activeInequalities() const;
  int iterations() const { return iterations_; }
  int warmStartChanges() const { return warm_changes_; }
  int refinements() const { return refinements_; }
  const std::string& message() const { return message_; }

 private:
  /// d = Jᵀn_c, z = J₂d₂, r = R⁻¹d₁; returns ‖d₂‖ (0 when n_c is dependent on the active normals).
  double directions(const Constraint& c);
  void add(int id, double multiplier);  ///< uses d_ from directions(); rotates it into R
  void drop(int position);
  /// x and u of the minimiser on the current active face (after a release).
  void faceMinimiser(const Eigen::VectorXd& g);
  /// The same, computed afresh from a Householder QR of the active normals
  /// N_A = Q [R₀; 0] (null-space method: x = Q₁R₀⁻ᵀb_A + Q₂w with
  /// (Q₂ᵀHQ₂)w = −Q₂ᵀ(g + HQ₁R₀⁻ᵀb_A), u = R₀⁻¹Q₁ᵀ(Hx + g)), so that the
  /// active constraints hold to round-off whatever accuracy the updated
  /// J = L⁻ᵀQ has lost (it loses ~cond(H)·ε; issue 23). J and R are kept.
  void refineOnFace(const Eigen::VectorXd& g);
  /// Worst |n_iᵀx − b_i| / (1 + |b_i|) over every equality and every active inequality.
  double activeResidual() const;
  /// Drops the active inequality with the most negative multiplier (below
  /// −tol) and recomputes the face minimiser, until none is left; returns the drops.
  int releaseNegativeMultipliers(const Eigen::VectorXd& g, double tol, bool refined);
  // The stages of solve():
  void reset(const Eigen::VectorXd& g);  ///< the unconstrained minimiser, nothing active
  bool addAsEquality(int id);            ///< false: dependent on the active set
  bool addEqualities();                  ///< false: inconsistent (message_ says why)
  int mostViolated();                    ///< the most violated inactive side, or -1
  /// With no side violated: optimal, refined on the face (nullopt), or a numerical error.
  std::optional<Status> checkActiveFace(const Eigen::VectorXd& g);
  /// Steps until side p is active (nullopt), or a failure status.
  std::optional<Status> addViolated(int p, int max_iterations);

  const StandardForm* form_ = nullptr;
  const Settings* settings_ = nullptr;
  int n_ = 0;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  const Eigen::MatrixXd* H_ = nullptr;
  Eigen::MatrixXd J0_;  ///< L⁻ᵀ
  Eigen::MatrixXd J_, R_;
  Eigen::VectorXd x_, u_, d_, z_, r_, Nr_x_;
  Eigen::VectorXd householder_essential_, householder_workspace_;
  Eigen::MatrixXd face_normals_;  ///< scratch of refineOnFace()
  std::vector<int> active_;
  std::vector<char> is_active_;
  int q_ = 0;
  double d_norm_ = 0.0;
  int iterations_ = 0, warm_changes_ = 0;
  int refinements_ = 0;  ///< refineOnFace() calls of this solve
  std::string message_;
};

}  // namespace dircon::qp::detail
