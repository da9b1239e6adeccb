#include "multibody/mirror.h"

#include <cmath>
#include <map>
#include <sstream>

#include "common/error.h"
#include "multibody/model.h"

namespace dircon::multibody {

MirrorMap MirrorMap::identity(int nq) {
  MirrorMap M;
  M.permutation.resize(nq);
  for (int i = 0; i < nq; ++i) M.permutation[i] = i;
  M.sign = Eigen::VectorXd::Ones(nq);
  return M;
}

MirrorMap MirrorMap::fromNames(const Model& model, const std::vector<std::pair<std::string, std::string>>& swap,
                               const std::vector<std::string>& flip, const std::string& where) {
  MirrorMap M = identity(model.nq());
  auto index = [&](const std::string& joint, const std::string& key) {
    try {
      return model.jointIndex(joint);
    } catch (const ArgumentError&) {
      throw ArgumentError(key + ": unknown joint '" + joint + "'");
    }
  };
  std::map<int, std::string> swapped_by;  // coordinate -> the entry that swaps it
  for (size_t k = 0; k < swap.size(); ++k) {
    const std::string key = where + ".swap[" + std::to_string(k) + "]";
    const int i = index(swap[k].first, key + "[0]"), j = index(swap[k].second, key + "[1]");
    if (i == j) throw ArgumentError(key + ": '" + swap[k].first + "' is swapped with itself");
    for (const auto& [c, name] : {std::make_pair(i, swap[k].first), std::make_pair(j, swap[k].second)}) {
      auto it = swapped_by.find(c);
      if (it != swapped_by.end())
        throw ArgumentError(key + ": '" + name + "' is already swapped by " + it->second +
                            " (a coordinate swapped twice: the map would not be an involution)");
      swapped_by[c] = key;
    }
    M.permutation[i] = j;
    M.permutation[j] = i;
  }
  for (size_t k = 0; k < flip.size(); ++k) M.sign(index(flip[k], where + ".flip[" + std::to_string(k) + "]")) = -1.0;
  for (int i = 0; i < model.nq(); ++i) {
    const int j = M.permutation[i];
    if (M.sign(i) != M.sign(j)) {
      const std::string a = model.bodies[(M.sign(i) < 0 ? i : j) + 1].joint_name;
      const std::string b = model.bodies[(M.sign(i) < 0 ? j : i) + 1].joint_name;
      throw ArgumentError(where + ".flip: '" + a + "' flips but its mirror '" + b +
                          "' does not (mirroring twice would flip it: not an involution)");
    }
  }
  M.validate(model, where);
  return M;
}

namespace {

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string range(const Model& m, int i) { return "[" + num(m.q_lower(i)) + ", " + num(m.q_upper(i)) + "]"; }

/// q_i = s q_j maps joint j onto joint i: the two must be of one kind (type,
/// axis in the parent's frame up to its sign) and s q_j must cover exactly
/// joint i's limits whenever q_j covers joint j's (else a mirrored state
/// breaks a limit the original meets).
void checkMirroredJoint(const Model& model, int i, int j, double s, const std::string& where) {
  const Body& a = model.bodies[i + 1];
  const Body& b = model.bodies[j + 1];
  const std::string pair = "'" + a.joint_name + "' <-> '" + b.joint_name + "'";
  const Eigen::Vector3d axis_a = a.R_PJ * a.axis_J, axis_b = b.R_PJ * b.axis_J;
  if (a.joint_type != b.joint_type || std::abs(axis_a.dot(axis_b)) < 1.0 - 1e-9) {
    const auto kind = [](const Body& body, const Eigen::Vector3d& axis) {
      return std::string(body.joint_type == JointType::kRevolute ? "revolute about (" : "prismatic along (") +
             num(axis.x()) + ", " + num(axis.y()) + ", " + num(axis.z()) + ")";
    };
    throw ArgumentError(where + ": swaps " + pair + ", joints of different kinds (" + kind(a, axis_a) + " vs " +
                        kind(b, axis_b) + " in their parents' frames)");
  }
  const double lo = s > 0 ? model.q_lower(j) : -model.q_upper(j), hi = s > 0 ? model.q_upper(j) : -model.q_lower(j);
  const auto same = [](double x, double y) { return x == y || std::abs(x - y) <= 1e-9 * std::max(1.0, std::abs(x)); };
  if (!same(lo, model.q_lower(i)) || !same(hi, model.q_upper(i)))
    throw ArgumentError(where + ": maps " + pair + (s > 0 ? "" : " with a sign flip") + ", but their limits " +
                        range(model, i) + " and " + range(model, j) + " do not match" +
                        (s > 0 ? "" : " (a flipped joint needs [lower, upper] = [-upper', -lower'] of its mirror)"));
}

}  // namespace

void MirrorMap::validate(const Model& model, const std::string& where) const {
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
  for (int i = 0; i < n; ++i) checkMirroredJoint(model, i, permutation[i], sign(i), where);
}

bool MirrorMap::isIdentity() const {
  for (size_t i = 0; i < permutation.size(); ++i)
    if (permutation[i] != static_cast<int>(i) || sign(i) != 1.0) return false;
  return true;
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

}  // namespace dircon::multibody
