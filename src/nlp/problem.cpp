#include "nlp/problem.h"

#include <cmath>
#include <set>
#include <sstream>

#include "common/error.h"

namespace dircon::nlp {
namespace {
void append(Eigen::VectorXd& v, const Eigen::VectorXd& tail) {
  const Eigen::Index n = v.size();
  v.conservativeResize(n + tail.size());
  v.tail(tail.size()) = tail;
}
/// The rows `keep` of another term: values and Jacobian rows picked, the
/// Hessian weights scattered back onto the full term.
class RowSubsetTerm : public Term {
 public:
  RowSubsetTerm(std::shared_ptr<const Term> full, std::vector<int> keep) : full_(std::move(full)), keep_(std::move(keep)) {}
  std::string name() const override { return full_->name(); }
  int rows() const override { return static_cast<int>(keep_.size()); }
  int vars() const override { return full_->vars(); }
  void evaluate(const Eigen::VectorXd& z, Eigen::VectorXd& value, Eigen::MatrixXd* jac) const override {
    Eigen::VectorXd all;
    Eigen::MatrixXd all_jac;
    full_->evaluate(z, all, jac ? &all_jac : nullptr);
    value.resize(rows());
    if (jac) jac->resize(rows(), vars());
    for (int k = 0; k < rows(); ++k) {
      value(k) = all(keep_[k]);
      if (jac) jac->row(k) = all_jac.row(keep_[k]);
    }
  }
  void hessian(const Eigen::VectorXd& z, const Eigen::VectorXd& w, Eigen::MatrixXd& H) const override {
    Eigen::VectorXd w_full = Eigen::VectorXd::Zero(full_->rows());
    for (int k = 0; k < rows(); ++k) w_full(keep_[k]) = w(k);
    full_->hessian(z, w_full, H);
  }
  bool hessianIsZero() const override { return full_->hessianIsZero(); }

 private:
  std::shared_ptr<const Term> full_;
  std::vector<int> keep_;
};

}  // namespace

VariableBlock Problem::addVariables(const std::string& name, int size, const Eigen::VectorXd& lower,
                                    const Eigen::VectorXd& upper, const Eigen::VectorXd& initial) {
  if (size < 0) throw ArgumentError("Problem::addVariables('" + name + "'): negative size");
  if (lower.size() != size || upper.size() != size || initial.size() != size)
    throw ArgumentError("Problem::addVariables('" + name + "'): lower/upper/initial must have size " +
                        std::to_string(size));
  for (int i = 0; i < size; ++i) {
    if (std::isnan(lower(i)) || std::isnan(upper(i)) || !std::isfinite(initial(i))) {
      throw ArgumentError("Problem::addVariables('" + name + "'): entry " + std::to_string(i) +
                          " has a NaN bound or a non-finite initial guess");
    }
    if (lower(i) > upper(i)) {
      std::ostringstream os;
      os << "Problem::addVariables('" << name << "'): entry " << i << " has lower bound " << lower(i)
         << " above upper bound " << upper(i);
      throw ArgumentError(os.str());
    }
  }
  VariableBlock b{name, numVariables(), size};
  append(z_lower_, lower);
  append(z_upper_, upper);
  append(z_init_, initial);
  blocks_.push_back(b);
  return b;
}

VariableBlock Problem::addVariables(const std::string& name, int size) {
  const double inf = std::numeric_limits<double>::infinity();
  return addVariables(name, size, Eigen::VectorXd::Constant(size, -inf), Eigen::VectorXd::Constant(size, inf),
                      Eigen::VectorXd::Zero(size));
}

void Problem::checkBinding(const Term& term, const std::vector<int>& vars, const std::string& label) const {
  if (static_cast<int>(vars.size()) != term.vars())
    throw ArgumentError("Problem: binding '" + label + "' gives " + std::to_string(vars.size()) +
                        " variables, term '" + term.name() + "' needs " + std::to_string(term.vars()));
  std::set<int> seen;
  for (int v : vars) {
    if (v < 0 || v >= numVariables())
      throw ArgumentError("Problem: binding '" + label + "' uses variable index " + std::to_string(v) +
                          " outside [0, " + std::to_string(numVariables()) + ")");
    if (!seen.insert(v).second)
      throw ArgumentError("Problem: binding '" + label + "' uses variable " + variableName(v) + " twice");
  }
}

void Problem::addConstraint(std::shared_ptr<const Term> term, std::vector<int> vars, const Eigen::VectorXd& lower,
                            const Eigen::VectorXd& upper, const std::string& label) {
  checkBinding(*term, vars, label);
  if (lower.size() != term->rows() || upper.size() != term->rows())
    throw ArgumentError("Problem: constraint '" + label + "' bounds must have " + std::to_string(term->rows()) +
                        " rows");
  for (int i = 0; i < term->rows(); ++i) {
    if (std::isnan(lower(i)) || std::isnan(upper(i)) || lower(i) > upper(i))
      throw ArgumentError("Problem: constraint '" + label + "' row " + std::to_string(i) +
                          " has inconsistent or NaN bounds");
  }
  Binding b{std::move(term), std::move(vars), lower, upper, label, num_rows_};
  num_rows_ += b.term->rows();
  constraints_.push_back(std::move(b));
}

void Problem::keepConstraintRows(int index, const std::vector<int>& rows) {
  if (index < 0 || index >= static_cast<int>(constraints_.size()))
    throw ArgumentError("Problem::keepConstraintRows: binding index " + std::to_string(index) + " out of range");
  Binding& b = constraints_[index];
  const int old_rows = b.term->rows();
  for (size_t k = 0; k < rows.size(); ++k)
    if (rows[k] < 0 || rows[k] >= old_rows || (k > 0 && rows[k] <= rows[k - 1]))
      throw ArgumentError("Problem::keepConstraintRows('" + b.label + "'): rows must be increasing in [0, " +
                          std::to_string(old_rows) + ")");
  if (static_cast<int>(rows.size()) == old_rows) return;
  const int removed = old_rows - static_cast<int>(rows.size());
  for (size_t i = index + 1; i < constraints_.size(); ++i) constraints_[i].row_start -= removed;
  num_rows_ -= removed;
  if (rows.empty()) {  // nothing left: the binding goes
    constraints_.erase(constraints_.begin() + index);
    return;
  }
  Eigen::VectorXd lower(rows.size()), upper(rows.size());
  for (size_t k = 0; k < rows.size(); ++k) lower(k) = b.lower(rows[k]), upper(k) = b.upper(rows[k]);
  b.term = std::make_shared<RowSubsetTerm>(b.term, rows);
  b.lower = lower;
  b.upper = upper;
}

void Problem::addEquality(std::shared_ptr<const Term> term, std::vector<int> vars, const std::string& label) {
  const int r = term->rows();
  addConstraint(std::move(term), std::move(vars), Eigen::VectorXd::Zero(r), Eigen::VectorXd::Zero(r), label);
}

void Problem::addCost(std::shared_ptr<const Term> term, std::vector<int> vars, const std::string& label) {
  checkBinding(*term, vars, label);
  if (term->rows() != 1) throw ArgumentError("Problem: cost '" + label + "' must have exactly one row");
  costs_.push_back(Binding{std::move(term), std::move(vars), {}, {}, label, 0});
}

void Problem::setBounds(int index, double lower, double upper) {
  if (index < 0 || index >= numVariables())
    throw ArgumentError("Problem::setBounds: index " + std::to_string(index) + " out of range");
  if (std::isnan(lower) || std::isnan(upper) || lower > upper) {
    std::ostringstream os;
    os << "Problem::setBounds(" << variableName(index) << "): lower " << lower << " above upper " << upper
       << " or NaN";
    throw ArgumentError(os.str());
  }
  z_lower_(index) = lower;
  z_upper_(index) = upper;
}

void Problem::setInitialGuess(int index, double value) {
  if (index < 0 || index >= numVariables())
    throw ArgumentError("Problem::setInitialGuess: index " + std::to_string(index) + " out of range");
  if (!std::isfinite(value))
    throw ArgumentError("Problem::setInitialGuess(" + variableName(index) + "): value is not finite");
  z_init_(index) = value;
}

std::string Problem::variableName(int index) const {
  for (const auto& b : blocks_)
    if (index >= b.start && index < b.start + b.size) return b.name + "[" + std::to_string(index - b.start) + "]";
  return "z[" + std::to_string(index) + "]";
}

int Problem::jacobianNonzeros() const {
  int nnz = 0;
  for (const auto& b : constraints_) nnz += b.term->rows() * b.term->vars();
  return nnz;
}

Eigen::VectorXd Problem::constraintLower() const {
  Eigen::VectorXd r(num_rows_);
  for (const auto& b : constraints_) r.segment(b.row_start, b.term->rows()) = b.lower;
  return r;
}

Eigen::VectorXd Problem::constraintUpper() const {
  Eigen::VectorXd r(num_rows_);
  for (const auto& b : constraints_) r.segment(b.row_start, b.term->rows()) = b.upper;
  return r;
}

Eigen::VectorXd Problem::gather(const Binding& b, const Eigen::VectorXd& z) const {
  Eigen::VectorXd zl(b.vars.size());
  for (size_t i = 0; i < b.vars.size(); ++i) zl(i) = z(b.vars[i]);
  return zl;
}

double Problem::cost(const Eigen::VectorXd& z) const {
  double f = 0.0;
  Eigen::VectorXd val;
  for (const auto& b : costs_) {
    b.term->evaluate(gather(b, z), val, nullptr);
    f += val(0);
  }
  return f;
}

void Problem::costGradient(const Eigen::VectorXd& z, Eigen::VectorXd& grad) const {
  grad.setZero(numVariables());
  Eigen::VectorXd val;
  Eigen::MatrixXd jac;
  for (const auto& b : costs_) {
    b.term->evaluate(gather(b, z), val, &jac);
    for (size_t i = 0; i < b.vars.size(); ++i) grad(b.vars[i]) += jac(0, i);
  }
}

void Problem::constraints(const Eigen::VectorXd& z, Eigen::VectorXd& g) const {
  g.resize(num_rows_);
  Eigen::VectorXd val;
  for (const auto& b : constraints_) {
    b.term->evaluate(gather(b, z), val, nullptr);
    g.segment(b.row_start, b.term->rows()) = val;
  }
}

void Problem::jacobianStructure(std::vector<int>& rows, std::vector<int>& cols) const {
  rows.clear();
  cols.clear();
  rows.reserve(jacobianNonzeros());
  cols.reserve(jacobianNonzeros());
  for (const auto& b : constraints_) {
    for (int j = 0; j < static_cast<int>(b.vars.size()); ++j) {
      for (int i = 0; i < b.term->rows(); ++i) {
        rows.push_back(b.row_start + i);
        cols.push_back(b.vars[j]);
      }
    }
  }
}

void Problem::jacobianValues(const Eigen::VectorXd& z, Eigen::VectorXd& values) const {
  values.resize(jacobianNonzeros());
  Eigen::VectorXd val;
  Eigen::MatrixXd jac;
  int k = 0;
  for (const auto& b : constraints_) {
    b.term->evaluate(gather(b, z), val, &jac);
    const int n = b.term->rows() * b.term->vars();
    values.segment(k, n) = Eigen::Map<const Eigen::VectorXd>(jac.data(), n);  // column-major = our order
    k += n;
  }
}

double Problem::maxViolation(const Eigen::VectorXd& z, std::string* worst) const {
  double worst_v = 0.0;
  Eigen::VectorXd val;
  for (const auto& b : constraints_) {
    b.term->evaluate(gather(b, z), val, nullptr);
    for (int i = 0; i < val.size(); ++i) {
      const double v = std::max({b.lower(i) - val(i), val(i) - b.upper(i), 0.0});
      const double vv = std::isfinite(val(i)) ? v : std::numeric_limits<double>::infinity();
      if (vv > worst_v) {
        worst_v = vv;
        if (worst) *worst = b.label + " row " + std::to_string(i);
      }
    }
  }
  for (int i = 0; i < numVariables(); ++i) {
    const double v = std::max({z_lower_(i) - z(i), z(i) - z_upper_(i), 0.0});
    if (v > worst_v) {
      worst_v = v;
      if (worst) *worst = "bound on " + variableName(i);
    }
  }
  return worst_v;
}

}  // namespace dircon::nlp
