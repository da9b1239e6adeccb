#include "transcription/periodic.h"

#include <map>
#include <set>

#include "common/error.h"
#include "transcription/costs.h"
#include "multibody/kkt.h"

namespace dircon::transcription {

namespace {

/// Indices of the equality bindings of p that constrain nothing but the
/// variables in `allowed` (at the cycle's two ends: φ and ψ at x_0 and
/// x_end, with their anchors).
std::vector<int> bindingsWithin(const nlp::Problem& p, const std::set<int>& allowed) {
  std::vector<int> out;
  for (size_t i = 0; i < p.constraints().size(); ++i) {
    const nlp::Binding& b = p.constraints()[i];
    if (b.lower != b.upper) continue;
    bool inside = true;
    for (int v : b.vars) inside = inside && allowed.count(v);
    if (inside) out.push_back(static_cast<int>(i));
  }
  return out;
}

bool touches(const nlp::Binding& b, int start, int size) {
  for (int v : b.vars)
    if (v >= start && v < start + size) return true;
  return false;
}

/// The periodicity rows x_0,r − s_r x_end,π(r) for every velocity row and
/// every position row outside `skip`, on the local variables (x_0, x_end).
PeriodicityRows periodicityRows(const Transcription& tr, const MirrorMap& mirror, const std::set<int>& skip) {
  const multibody::Model& model = tr.model();
  const int n = model.nq();
  const std::vector<std::string> names = model.coordinateNames();
  const ModeLayout& first = tr.layout(0);
  const ModeLayout& last = tr.layout(tr.numModes() - 1);
  PeriodicityRows P;
  std::vector<int> rows;
  for (int r = 0; r < 2 * n; ++r)
    if (r >= n || !skip.count(r)) rows.push_back(r);
  P.A = Eigen::MatrixXd::Zero(rows.size(), 4 * n);
  for (size_t k = 0; k < rows.size(); ++k) {
    const int r = rows[k], i = r % n, base = r - i;
    P.A(k, r) = 1.0;
    P.A(k, 2 * n + base + mirror.permutation[i]) = -mirror.sign(i);
    P.row_names.push_back((r < n ? "q[" : "v[") + names[i] + "]");
  }
  for (int i = 0; i < 2 * n; ++i) P.vars.push_back(first.x[0] + i);
  for (int i = 0; i < 2 * n; ++i) P.vars.push_back(last.x[last.K - 1] + i);
  return P;
}

/// Stacks the Jacobians of `rows` (the periodicity rows), then of the
/// bindings `ends`, at z, over the variables of all of them.
Eigen::MatrixXd stackedJacobian(const nlp::Problem& problem, const PeriodicityRows& P, const std::vector<int>& ends,
                                const Eigen::VectorXd& z) {
  std::map<int, int> column;  // global variable -> column of the stacked Jacobian
  for (int v : P.vars) column.emplace(v, static_cast<int>(column.size()));
  int num_rows = static_cast<int>(P.A.rows());
  for (int i : ends) {
    for (int v : problem.constraints()[i].vars) column.emplace(v, static_cast<int>(column.size()));
    num_rows += problem.constraints()[i].term->rows();
  }
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(num_rows, column.size());
  W.topLeftCorner(P.A.rows(), P.A.cols()) = P.A;
  int row = static_cast<int>(P.A.rows());
  for (int i : ends) {
    const nlp::Binding& b = problem.constraints()[i];
    Eigen::VectorXd value;
    Eigen::MatrixXd jac;
    b.term->evaluate(problem.gather(b, z), value, &jac);
    for (int c = 0; c < jac.cols(); ++c) W.block(row, column.at(b.vars[c]), jac.rows(), 1) = jac.col(c);
    row += static_cast<int>(jac.rows());
  }
  return W;
}

}  // namespace

void addPeriodicity(Transcription& tr, const MirrorMap& mirror, const std::vector<std::string>& forward) {
  const multibody::Model& model = tr.model();
  mirror.validate(model, "addPeriodicity");
  const int n = model.nq();
  std::set<int> skip;
  for (const auto& c : forward) skip.insert(model.jointIndex(c));
  const ModeLayout& first = tr.layout(0);
  const ModeLayout& last = tr.layout(tr.numModes() - 1);
  PeriodicityRows P = periodicityRows(tr, mirror, skip);

  // Every periodicity row is imposed. The constraints already on x_0 that
  // then follow from periodicity and the same constraints at x_end (where
  // the contact sets at the ends mirror each other: φ's normal rows and ψ)
  // are dropped from x_0 instead, so that the equality Jacobian keeps full
  // row rank. Judged at a periodic pair x_end = (q_nominal of the last mode,
  // 0), x_0 = M x_end: the x_0 rows independent of the periodicity rows and
  // of the end constraints not on x_0 stay.
  nlp::Problem& problem = tr.problem();
  std::set<int> allowed(P.vars.begin(), P.vars.end());
  for (const ModeLayout* L : {&first, &last}) allowed.insert(L->anchor_vars.begin(), L->anchor_vars.end());
  std::vector<int> at_end, at_start;
  for (int i : bindingsWithin(problem, allowed))
    (touches(problem.constraints()[i], first.x[0], 2 * n) ? at_start : at_end).push_back(i);
  std::vector<int> ends = at_end;
  ends.insert(ends.end(), at_start.begin(), at_start.end());
  Eigen::VectorXd z = problem.initialGuess();
  const ModeSpec& last_spec = tr.modeSpec(tr.numModes() - 1);
  Eigen::VectorXd x_end = Eigen::VectorXd::Zero(2 * n);
  x_end.head(n) = last_spec.q_nominal.size() ? last_spec.q_nominal : model.q_home;
  z.segment(last.x[last.K - 1], 2 * n) = x_end;
  z.segment(first.x[0], 2 * n) = mirror.apply(x_end);
  const Eigen::MatrixXd W = stackedJacobian(problem, P, ends, z);

  std::vector<int> base, candidates, owner, local;  // candidates: rows of the x_0 bindings
  int row = 0;
  for (int k = 0; k < P.A.rows(); ++k) base.push_back(row++);
  for (int i : ends) {
    const bool on_start = touches(problem.constraints()[i], first.x[0], 2 * n);
    for (int r = 0; r < problem.constraints()[i].term->rows(); ++r, ++row) {
      (on_start ? candidates : base).push_back(row);
      if (on_start) owner.push_back(i), local.push_back(r);
    }
  }
  std::map<int, std::vector<int>> kept;  // x_0 binding -> its rows that stay
  for (int i : at_start) kept[i];
  for (int k : multibody::independentRowsBeyond(W, base, candidates)) kept[owner[k]].push_back(local[k]);
  for (auto it = kept.rbegin(); it != kept.rend(); ++it)  // from the last: a binding left empty is removed
    problem.keepConstraintRows(it->first, it->second);
  problem.addEquality(std::make_shared<LinearTerm>(P.A, "periodicity"), P.vars, "periodicity");
  tr.setPeriodicity(std::move(P));
}

}  // namespace dircon::transcription
