#include "dircon/periodic.h"

#include <set>

#include "common/error.h"
#include "dircon/costs.h"

namespace dircon::transcription {

MirrorMap MirrorMap::fromNames(const multibody::Model& model, const std::map<std::string, std::string>& swap,
                               const std::vector<std::string>& flip) {
  const int n = model.nq();
  MirrorMap M;
  M.permutation.resize(n);
  for (int i = 0; i < n; ++i) M.permutation[i] = i;
  M.sign = Eigen::VectorXd::Ones(n);
  std::set<int> swapped;
  for (const auto& [a, b] : swap) {
    const int i = model.jointIndex(a), j = model.jointIndex(b);
    if (i == j || !swapped.insert(i).second || !swapped.insert(j).second)
      throw ArgumentError("mirror map: coordinate '" + a + "' or '" + b + "' is swapped twice or with itself");
    M.permutation[i] = j;
    M.permutation[j] = i;
  }
  for (const auto& f : flip) M.sign(model.jointIndex(f)) = -1.0;
  M.validate(model, "mirror map");
  return M;
}

void MirrorMap::validate(const multibody::Model& model, const std::string& where) const {
  const int n = model.nq();
  if (static_cast<int>(permutation.size()) != n || sign.size() != n)
    throw ArgumentError(where + ": has " + std::to_string(permutation.size()) + " entries and " +
                        std::to_string(sign.size()) + " signs, the model '" + model.name + "' has " +
                        std::to_string(n) + " coordinates");
  for (int i = 0; i < n; ++i) {
    const int j = permutation[i];
    if (j < 0 || j >= n) throw ArgumentError(where + ": entry " + std::to_string(i) + " maps outside the coordinates");
    if (sign(i) != 1.0 && sign(i) != -1.0)
      throw ArgumentError(where + ": sign of coordinate " + std::to_string(i) + " must be +1 or -1");
    if (permutation[j] != i || sign(i) * sign(j) != 1.0)
      throw ArgumentError(where + ": not an involution (mirroring twice must give the identity) at coordinate " +
                          std::to_string(i) + " <-> " + std::to_string(j));
  }
}

Eigen::VectorXd MirrorMap::apply(const Eigen::VectorXd& x) const {
  const int n = static_cast<int>(permutation.size());
  if (x.size() != n && x.size() != 2 * n)
    throw ArgumentError("MirrorMap::apply: x has size " + std::to_string(x.size()) + ", expected " +
                        std::to_string(n) + " or " + std::to_string(2 * n));
  Eigen::VectorXd y(x.size());
  for (Eigen::Index b = 0; b < x.size(); b += n)
    for (int i = 0; i < n; ++i) y(b + i) = sign(i) * x(b + permutation[i]);
  return y;
}

void addPeriodicity(Transcription& tr, const MirrorMap& mirror, const std::vector<std::string>& forward) {
  const multibody::Model& model = tr.model();
  mirror.validate(model, "addPeriodicity");
  const int n = model.nq();
  std::set<int> skip;
  for (const auto& c : forward) skip.insert(model.jointIndex(c));
  const ModeLayout& first = tr.layout(0);
  const ModeLayout& last = tr.layout(tr.numModes() - 1);
  // Rows: x_0,r − s_r x_end,π(r) for r over the kept position rows and all velocity rows.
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
  tr.problem().addEquality(std::make_shared<LinearTerm>(A, "periodicity"), vars, "periodicity");
}

}  // namespace dircon::transcription
