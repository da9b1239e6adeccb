#include "multibody/constraints.h"

#include "common/error.h"

namespace dircon::multibody {

ConstraintSet makeConstraintSet(const Model& model, const std::vector<std::string>& contact_names, bool loops) {
  ConstraintSet set;
  set.loops = loops;
  for (const auto& name : contact_names) {
    const int c = model.contactIndex(name);
    for (int k : set.contacts)
      if (k == c) throw ArgumentError(model.name + ": contact '" + name + "' is listed twice in a constraint set");
    set.contacts.push_back(c);
  }
  return set;
}

int constraintRows(const Model& model, const ConstraintSet& set) {
  int d = 0;
  if (set.loops)
    for (const auto& L : model.loops)
      d += L.kind == LoopConstraint::Kind::kDistance || L.kind == LoopConstraint::Kind::kJointCoupling
               ? 1
               : model.pointDim();
  for (int c : set.contacts) {
    if (c < 0 || c >= static_cast<int>(model.contacts.size()))
      throw ArgumentError(model.name + ": constraint set names contact index " + std::to_string(c) +
                          ", but the model has " + std::to_string(model.contacts.size()));
    d += model.pointDim();
  }
  return d;
}

int contactRowOffset(const Model& model, const ConstraintSet& set, int k) {
  ConstraintSet head = set;
  head.contacts.resize(k);
  return constraintRows(model, head);
}

}  // namespace dircon::multibody
