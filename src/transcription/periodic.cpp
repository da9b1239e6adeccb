#include "transcription/periodic.h"

#include <map>
#include <set>

#include "common/error.h"
#include "transcription/costs.h"
#include "multibody/kkt.h"

namespace dircon::transcription {

namespace {

/// The equality bindings of tr that constrain nothing but the variables in
/// `allowed` (at the cycle's two ends: φ and ψ at x_0 and x_end, with their
/// anchors).
std::vector<const nlp::Binding*> bindingsWithin(const nlp::Problem& p, const std::set<int>& allowed) {
  std::vector<const nlp::Binding*> out;
  for (const nlp::Binding& b : p.constraints()) {
    if (b.lower != b.upper) continue;
    bool inside = true;
    for (int v : b.vars) inside = inside && allowed.count(v);
    if (inside) out.push_back(&b);
  }
  return out;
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
  // Candidate rows: x_0,r − s_r x_end,π(r) for r over the kept position rows
  // and all velocity rows, on the local variables (x_0, x_end).
  std::vector<int> rows;
  for (int r = 0; r < 2 * n; ++r)
    if (r >= n || !skip.count(r)) rows.push_back(r);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(rows.size(), 4 * n);
  for (size_t k = 0; k < rows.size(); ++k) {
    const int r = rows[k], i = r % n, base = r - i;
    A(k, r) = 1.0;
    A(k, 2 * n + base + mirror.permutation[i]) = -mirror.sign(i);
  }
  std::vector<int> vars;
  for (int i = 0; i < 2 * n; ++i) vars.push_back(first.x[0] + i);
  for (int i = 0; i < 2 * n; ++i) vars.push_back(last.x[last.K - 1] + i);

  // Rows implied by the constraints already on the two end states: where the
  // contact sets at the ends mirror each other, φ (normal rows) and ψ at x_0
  // follow from periodicity and φ, ψ at x_end. Imposing them again makes the
  // equality Jacobian rank-deficient (double support at both ends: 4 normal
  // rows and 6 rows of J v). Keep only the periodicity rows independent of
  // those constraints, judged at a periodic pair: x_end = (q_nominal of the
  // last mode, 0), x_0 = M x_end.
  nlp::Problem& problem = tr.problem();
  std::set<int> allowed(vars.begin(), vars.end());
  for (const ModeLayout* L : {&first, &last}) allowed.insert(L->anchor_vars.begin(), L->anchor_vars.end());
  const std::vector<const nlp::Binding*> ends = bindingsWithin(problem, allowed);
  std::map<int, int> column;  // global variable -> column of the stacked Jacobian
  for (int v : vars) column.emplace(v, static_cast<int>(column.size()));
  for (const nlp::Binding* b : ends)
    for (int v : b->vars) column.emplace(v, static_cast<int>(column.size()));
  Eigen::VectorXd z = problem.initialGuess();
  const ModeSpec& last_spec = tr.modeSpec(tr.numModes() - 1);
  Eigen::VectorXd x_end = Eigen::VectorXd::Zero(2 * n);
  x_end.head(n) = last_spec.q_nominal.size() ? last_spec.q_nominal : model.q_home;
  z.segment(last.x[last.K - 1], 2 * n) = x_end;
  z.segment(first.x[0], 2 * n) = mirror.apply(x_end);
  int num_end_rows = 0;
  for (const nlp::Binding* b : ends) num_end_rows += b->term->rows();
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(num_end_rows + A.rows(), column.size());
  int row = 0;
  for (const nlp::Binding* b : ends) {
    Eigen::VectorXd value;
    Eigen::MatrixXd jac;
    b->term->evaluate(problem.gather(*b, z), value, &jac);
    for (int c = 0; c < jac.cols(); ++c) W.block(row, column.at(b->vars[c]), jac.rows(), 1) = jac.col(c);
    row += jac.rows();
  }
  W.bottomLeftCorner(A.rows(), A.cols()) = A;
  std::vector<int> end_rows(num_end_rows), candidates(A.rows());
  for (int i = 0; i < num_end_rows; ++i) end_rows[i] = i;
  for (int i = 0; i < A.rows(); ++i) candidates[i] = num_end_rows + i;
  const std::vector<int> keep = multibody::independentRowsBeyond(W, end_rows, candidates);
  Eigen::MatrixXd A_kept(keep.size(), A.cols());
  for (size_t k = 0; k < keep.size(); ++k) A_kept.row(k) = A.row(keep[k]);
  problem.addEquality(std::make_shared<LinearTerm>(A_kept, "periodicity"), vars, "periodicity");
}

}  // namespace dircon::transcription
