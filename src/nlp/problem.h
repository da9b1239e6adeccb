#pragma once
// A nonlinear program assembled from named variable blocks and bound terms:
//   minimize Σ_c w_c c(z_c)   s.t.  g_lo <= g(z) <= g_hi,  z_lo <= z <= z_hi.
// The constraint Jacobian is sparse: each binding contributes one dense
// rows x vars block at its variable indices.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "nlp/term.h"

namespace dircon::nlp {

/// A named, contiguous range of decision variables.
struct VariableBlock {
  std::string name;
  int start = 0;
  int size = 0;
};

/// A term bound to specific decision variables.
struct Binding {
  std::shared_ptr<const Term> term;
  std::vector<int> vars;  ///< global indices, one per local variable (unique)
  Eigen::VectorXd lower, upper;  ///< constraint bounds (rows); unused for costs
  std::string label;             ///< e.g. "collocation_defect[3]"
  int row_start = 0;             ///< set by Problem (constraints only)
};

class Problem {
 public:
  /// Adds `size` variables with bounds and initial guess; returns the block.
  /// Throws ArgumentError if sizes disagree, a bound is NaN or lower > upper.
  VariableBlock addVariables(const std::string& name, int size, const Eigen::VectorXd& lower,
                             const Eigen::VectorXd& upper, const Eigen::VectorXd& initial);
  VariableBlock addVariables(const std::string& name, int size);  ///< free, initial 0

  /// Binds a constraint term: lower <= term(z[vars]) <= upper.
  void addConstraint(std::shared_ptr<const Term> term, std::vector<int> vars, const Eigen::VectorXd& lower,
                     const Eigen::VectorXd& upper, const std::string& label);
  /// Binds an equality constraint term(z[vars]) = 0.
  void addEquality(std::shared_ptr<const Term> term, std::vector<int> vars, const std::string& label);
  /// Binds a cost term (rows must be 1), added to the objective.
  void addCost(std::shared_ptr<const Term> term, std::vector<int> vars, const std::string& label);
  /// Keeps only `rows` (strictly increasing, within the term's rows) of
  /// constraint binding `index`, with their bounds; the rows of the bindings
  /// after it move up. For rows found implied by other constraints after the
  /// binding was added (e.g. periodic.h); with no rows left the binding is
  /// removed (the later bindings' indices move down by one). Throws
  /// ArgumentError on a bad index or row list.
  void keepConstraintRows(int index, const std::vector<int>& rows);

  void setBounds(int index, double lower, double upper);
  void setInitialGuess(int index, double value);

  int numVariables() const { return static_cast<int>(z_lower_.size()); }
  int numConstraints() const { return num_rows_; }
  int jacobianNonzeros() const;
  const Eigen::VectorXd& variableLower() const { return z_lower_; }
  const Eigen::VectorXd& variableUpper() const { return z_upper_; }
  const Eigen::VectorXd& initialGuess() const { return z_init_; }
  Eigen::VectorXd constraintLower() const;
  Eigen::VectorXd constraintUpper() const;
  const std::vector<Binding>& constraints() const { return constraints_; }
  const std::vector<Binding>& costs() const { return costs_; }
  const std::vector<VariableBlock>& blocks() const { return blocks_; }
  /// Name of the variable at a global index, e.g. "x[3][5]".
  std::string variableName(int index) const;

  // --- evaluation (what the solver adapter calls) ---
  double cost(const Eigen::VectorXd& z) const;
  void costGradient(const Eigen::VectorXd& z, Eigen::VectorXd& grad) const;
  void constraints(const Eigen::VectorXd& z, Eigen::VectorXd& g) const;
  /// Sparsity pattern (row, col) in the order jacobianValues fills.
  void jacobianStructure(std::vector<int>& rows, std::vector<int>& cols) const;
  void jacobianValues(const Eigen::VectorXd& z, Eigen::VectorXd& values) const;
  /// Max constraint violation (bounds on g and z) and the worst binding's label.
  double maxViolation(const Eigen::VectorXd& z, std::string* worst = nullptr) const;
  /// A binding's local variables z[b.vars].
  Eigen::VectorXd gather(const Binding& b, const Eigen::VectorXd& z) const;

 private:
  void checkBinding(const Term& term, const std::vector<int>& vars, const std::string& label) const;

  std::vector<VariableBlock> blocks_;
  Eigen::VectorXd z_lower_, z_upper_, z_init_;
  std::vector<Binding> constraints_;
  std::vector<Binding> costs_;
  int num_rows_ = 0;
};

}  // namespace dircon::nlp
