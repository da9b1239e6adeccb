#include "trajectory/trajectory.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/error.h"
#include "multibody/constraints.h"

namespace dircon::trajectory {
namespace {

[[noreturn]] void fail(const std::string& where, int j, const std::string& what) {
  std::ostringstream os;
  os << where << ": mode " << j << ": " << what;
  throw ArgumentError(os.str());
}

bool sameTime(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::max(std::abs(a), std::abs(b))); }

}  // namespace

Trajectory::Trajectory(std::string robot, int nq, int nu, std::vector<Mode> modes)
    : robot_(std::move(robot)), nq_(nq), nu_(nu), modes_(std::move(modes)) {
  const std::string where = "Trajectory";
  if (modes_.empty()) throw ArgumentError(where + ": argument 'modes' is empty");
  for (int j = 0; j < numModes(); ++j) {
    const Mode& M = modes_[j];
    std::ostringstream os;
    if (M.state.dim() != 2 * nq) {
      os << "argument 'state' has size " << M.state.dim() << ", expected 2 nq = " << 2 * nq;
      fail(where, j, os.str());
    }
    if (M.input.nu() != nu) {
      os << "argument 'input' has size " << M.input.nu() << ", expected nu = " << nu;
      fail(where, j, os.str());
    }
    if (!sameTime(M.input.startTime(), M.startTime()) || !sameTime(M.input.endTime(), M.endTime()) ||
        !sameTime(M.force.startTime(), M.startTime()) || !sameTime(M.force.endTime(), M.endTime()))
      fail(where, j, "arguments 'input' and 'force' must span the state's times");
    const Eigen::VectorXd& tb = M.state.times();
    for (Eigen::Index k = 1; k < M.knot_times.size(); ++k)
      if (!(M.knot_times(k) > M.knot_times(k - 1))) {
        os << "argument 'knot_times' is not strictly increasing: entry " << k << " = " << M.knot_times(k)
           << " follows " << M.knot_times(k - 1);
        fail(where, j, os.str());
      }
    for (Eigen::Index k = 0; k < M.knot_times.size(); ++k) {
      if (!std::any_of(tb.data(), tb.data() + tb.size(), [&](double t) { return t == M.knot_times(k); })) {
        os << "argument 'knot_times' entry " << k << " = " << M.knot_times(k) << " is not a breakpoint of the state";
        fail(where, j, os.str());
      }
    }
    if (!M.impulse.allFinite()) fail(where, j, "argument 'impulse' has a non-finite entry");
    if (j > 0 && !sameTime(modes_[j - 1].endTime(), M.startTime())) {
      os.precision(17);
      os << "starts at " << M.startTime() << " but mode " << j - 1 << " ends at " << modes_[j - 1].endTime()
         << " (modes must be consecutive)";
      fail(where, j, os.str());
    }
  }
}

const Mode& Trajectory::mode(int j) const {
  if (j < 0 || j >= numModes()) {
    std::ostringstream os;
    os << "Trajectory::mode: argument 'j' = " << j << " is not a mode index (" << numModes() << " modes)";
    throw ArgumentError(os.str());
  }
  return modes_[j];
}

int Trajectory::modeAt(double t) const {
  if (!std::isfinite(t) || t < startTime() || t > endTime()) {
    std::ostringstream os;
    os.precision(17);
    os << "Trajectory::modeAt: argument 't' = " << t << " is outside the plan [" << startTime() << ", " << endTime()
       << "]";
    throw ArgumentError(os.str());
  }
  for (int j = numModes() - 1; j > 0; --j)
    if (t >= modes_[j].startTime()) return j;
  return 0;
}

void Trajectory::checkModel(const char* where, const multibody::Model& model) const {
  std::ostringstream os;
  os << where << ": the trajectory of robot '" << robot_ << "' (nq " << nq_ << ", nu " << nu_ << ")";
  if (model.name != robot_ || model.nq() != nq_ || model.nu() != nu_) {
    os << " does not belong to model '" << model.name << "' (nq " << model.nq() << ", nu " << model.nu() << ")";
    throw ArgumentError(os.str());
  }
  for (int j = 0; j < numModes(); ++j) {
    multibody::ConstraintSet set;
    try {
      set = multibody::makeConstraintSet(model, modes_[j].contacts);
    } catch (const ArgumentError& e) {
      os << ", mode " << j << " '" << modes_[j].name << "': " << e.what();
      throw ArgumentError(os.str());
    }
    const int d = multibody::constraintRows(model, set);
    if (modes_[j].force.nu() != d) {
      os << ", mode " << j << " '" << modes_[j].name << "': force has " << modes_[j].force.nu()
         << " rows, the mode's constraint set has " << d;
      throw ArgumentError(os.str());
    }
    if (modes_[j].impulse.size() != 0 && modes_[j].impulse.size() != d) {
      os << ", mode " << j << " '" << modes_[j].name << "': impulse has " << modes_[j].impulse.size()
         << " rows, the mode's constraint set has " << d;
      throw ArgumentError(os.str());
    }
  }
}

}  // namespace dircon::trajectory
