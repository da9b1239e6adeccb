#include "transcription/gait_bounds.h"

#include <cmath>
#include <limits>
#include <set>

#include "common/error.h"
#include "trajectory/gait_metrics.h"

namespace dircon::transcription {
namespace {

std::vector<std::set<int>> activeSets(const Transcription& tr) {
  std::vector<std::set<int>> active;
  for (int j = 0; j < tr.numModes(); ++j) {
    std::set<int> a;
    for (const std::string& c : tr.modeSpec(j).contacts) a.insert(tr.model().contactIndex(c));
    active.push_back(a);
  }
  return active;
}

/// The variables x_{K−1} (2n) of the last knot of mode j.
std::vector<int> lastKnotState(const Transcription& tr, int j) {
  const ModeLayout& L = tr.layout(j);
  std::vector<int> vars;
  for (int i = 0; i < 2 * L.n; ++i) vars.push_back(L.x[L.K - 1] + i);
  return vars;
}

void checkPositive(const char* what, const std::optional<double>& b) {
  if (b && !(*b > 0.0 && std::isfinite(*b)))
    throw ArgumentError(std::string("addGaitBounds: ") + what + " must be positive and finite, got " +
                        std::to_string(*b));
}

void checkRange(const char* what, const std::optional<std::pair<double, double>>& b, double least) {
  if (b && !(std::isfinite(b->first) && std::isfinite(b->second) && b->first <= b->second && b->first >= least))
    throw ArgumentError(std::string("addGaitBounds: ") + what + " needs finite " + (least > -1e300 ? "0 < " : "") +
                        "min <= max, got [" + std::to_string(b->first) + ", " + std::to_string(b->second) + "]");
}

void addTouchdownBounds(Transcription& tr, const GaitBounds& b) {
  const double inf = std::numeric_limits<double>::infinity();
  const double bn = b.touchdown_normal_speed.value_or(inf), bt = b.touchdown_tangential_speed.value_or(inf);
  for (int i = 0; i < tr.numJumps(); ++i) {
    const JumpLayout& J = tr.jump(i);
    if (J.new_contacts.empty()) continue;
    std::vector<int> contacts;
    for (const std::string& c : J.new_contacts) contacts.push_back(tr.model().contactIndex(c));
    auto term = std::make_shared<TouchdownVelocity>(tr.model(), contacts);
    Eigen::VectorXd lo(term->rows()), hi(term->rows());
    for (size_t k = 0; k < contacts.size(); ++k) {
      lo.segment<2>(2 * k) << -bn, -inf;
      hi.segment<2>(2 * k) << bn, bt * bt;
    }
    tr.problem().addConstraint(term, lastKnotState(tr, J.to - 1), lo, hi,
                               tr.modeSpec(J.to).name + ".touchdown_velocity");
  }
}

}  // namespace

int countSteps(const Transcription& tr, const std::vector<std::string>& feet) {
  return static_cast<int>(trajectory::footTouchdowns(trajectory::footBodies(tr.model(), feet), activeSets(tr)).size());
}

void addGaitBounds(Transcription& tr, const GaitBounds& b) {
  checkPositive("touchdown_normal_speed", b.touchdown_normal_speed);
  checkPositive("touchdown_tangential_speed", b.touchdown_tangential_speed);
  checkRange("step_length", b.step_length, -std::numeric_limits<double>::infinity());
  checkRange("cadence", b.cadence, std::numeric_limits<double>::min());
  if (b.touchdown_normal_speed || b.touchdown_tangential_speed) addTouchdownBounds(tr, b);
  if (!b.step_length && !b.cadence) return;
  const auto feet = trajectory::footBodies(tr.model(), b.feet);
  const auto active = activeSets(tr);
  const auto steps = trajectory::footTouchdowns(feet, active);
  if (steps.empty())
    throw ArgumentError(std::string("addGaitBounds: ") + (b.cadence ? "cadence" : "step_length") +
                        ": the mode sequence has no step (no foot touches down)");
  if (b.cadence)
    tr.addDurationBound(60.0 * steps.size() / b.cadence->second, 60.0 * steps.size() / b.cadence->first);
  if (!b.step_length) return;
  int bounded = 0;
  for (const auto& [j, foot] : steps) {
    std::vector<int> stance;
    for (const auto& [other, contacts] : feet)
      for (int c : contacts)
        if (other != foot && active[j - 1].count(c) && (stance.empty() || stance.back() != other))
          stance.push_back(other);
    if (stance.empty()) continue;
    tr.problem().addConstraint(std::make_shared<StepLength>(tr.model(), foot, stance), lastKnotState(tr, j - 1),
                               Eigen::VectorXd::Constant(1, b.step_length->first),
                               Eigen::VectorXd::Constant(1, b.step_length->second),
                               tr.modeSpec(j).name + ".step_length");
    ++bounded;
  }
  if (bounded == 0)
    throw ArgumentError("addGaitBounds: step_length: no step has another foot in contact before it");
}

}  // namespace dircon::transcription
