#include "trajectory/gait_metrics.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "multibody/data.h"
#include "multibody/dynamics.h"
#include "multibody/kinematics.h"
#include "trajectory/audit.h"
#include "trajectory/cost_of_transport.h"
#include "trajectory/mode_integral.h"

namespace dircon::trajectory {
namespace {

using multibody::Model;

std::vector<int> ankleCoordinates(const Model& model, const GaitOptions& o) {
  std::vector<int> out;
  if (!o.ankle_joints.empty()) {
    for (const std::string& j : o.ankle_joints) out.push_back(model.jointIndex(j));
    return out;
  }
  const std::vector<std::string> names = model.coordinateNames();
  for (int i = 0; i < model.nq(); ++i)
    if (names[i].find("ankle") != std::string::npos) out.push_back(i);
  return out;
}

/// The model contacts active in mode M (indices).
std::set<int> activeContacts(const Model& model, const Mode& M) {
  std::set<int> out;
  for (const std::string& c : M.contacts) out.insert(model.contactIndex(c));
  return out;
}

bool footInContact(const std::vector<int>& contacts, const std::set<int>& active) {
  return std::any_of(contacts.begin(), contacts.end(), [&](int c) { return active.count(c) > 0; });
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) s += x, ++n;
  return n ? s / n : GaitMetrics::kNaN;
}

class GaitMeter {
 public:
  GaitMeter(const Model& model, const Trajectory& plan, const GaitOptions& o)
      : model_(model), plan_(plan), o_(o), feet_(footBodies(model, o.feet)), ankles_(ankleCoordinates(model, o)), data_(model) {
    for (const Mode& M : plan.modes()) active_.push_back(activeContacts(model, M));
  }

  GaitMetrics measure() {
    GaitMetrics g;
    g.duration = plan_.endTime() - plan_.startTime();
    for (int j = 1; j < plan_.numModes(); ++j) jump(j, g);
    for (const auto& [body, contacts] : feet_) swings(body, contacts, g);
    for (int j = 0; j < plan_.numModes(); ++j) ankleWork(j, g);
    summarise(g);
    if (o_.forward_coordinate >= 0 && !g.steps.empty())
      g.advance_per_step = distanceTravelled(plan_, o_.forward_coordinate) / static_cast<double>(g.steps.size());
    return g;
  }

 private:
  /// x = (q, v) with forward kinematics at it.
  void at(const Eigen::VectorXd& x) {
    const int n = model_.nq();
    multibody::forwardKinematics(model_, data_, Eigen::VectorXd(x.head(n)), Eigen::VectorXd(x.tail(n)));
  }

  /// Touchdowns, the impact and the steps of the jump into mode j.
  void jump(int j, GaitMetrics& g) {
    const Mode& before = plan_.mode(j - 1);
    const Mode& after = plan_.mode(j);
    const double t = after.startTime();
    const Eigen::VectorXd x_minus = before.state.value(before.endTime()), x_plus = after.state.value(t);
    at(x_plus);
    const double T_plus = multibody::kineticEnergy(model_, data_);
    at(x_minus);
    const double T_minus = multibody::kineticEnergy(model_, data_);
    if (after.impulse.size() > 0) g.impacts.push_back({after.name, t, T_minus, T_plus});
    const Eigen::VectorXd v = x_minus.tail(model_.nq());
    for (int c : active_[j]) {
      if (active_[j - 1].count(c)) continue;
      const multibody::PointOnBody& C = model_.contacts[c];
      Eigen::Matrix3Xd J_WC;
      multibody::pointJacobian(model_, data_, C, J_WC);
      const Eigen::Vector3d pdot = J_WC * v;
      const Eigen::Vector3d p = multibody::pointPosition(data_, C);
      const Eigen::Vector3d n = o_.terrain.normal(p.x(), p.y());
      const double pn = n.dot(pdot);
      g.touchdowns.push_back({C.name, after.name, t, -pn, (pdot - pn * n).norm()});
    }
    for (const auto& [jj, body] : footTouchdowns(feet_, active_)) {
      if (jj != j) continue;
      Eigen::Vector3d stance = Eigen::Vector3d::Zero();
      int others = 0;
      for (const auto& [other, oc] : feet_)
        if (other != body && footInContact(oc, active_[j - 1])) stance += data_.p_WB[other], ++others;
      GaitStep s{model_.bodies[body].name, after.name, t, GaitMetrics::kNaN, GaitMetrics::kNaN};
      if (others > 0) {
        const Eigen::Vector3d d = data_.p_WB[body] - stance / others;
        s.length = d.x();
        s.width = model_.planar() ? GaitMetrics::kNaN : std::abs(d.y());
      }
      g.steps.push_back(s);
    }
  }

  /// Lowest terrain gap of the foot's contact points at time t of mode M.
  double footHeight(const Mode& M, const std::vector<int>& contacts, double t) {
    const int n = model_.nq();
    multibody::forwardKinematics(model_, data_, Eigen::VectorXd(M.state.value(t).head(n)));
    double h = INFINITY;
    for (int c : contacts) h = std::min(h, o_.terrain.gap<double>(multibody::pointPosition(data_, model_.contacts[c])));
    return h;
  }

  /// Every maximal run of modes j0..j1 without the foot in contact.
  void swings(int body, const std::vector<int>& contacts, GaitMetrics& g) {
    for (int j0 = 0; j0 < plan_.numModes(); ++j0) {
      if (footInContact(contacts, active_[j0])) continue;
      int j1 = j0;
      while (j1 + 1 < plan_.numModes() && !footInContact(contacts, active_[j1 + 1])) ++j1;
      GaitSwing s{model_.bodies[body].name, plan_.mode(j0).startTime(), plan_.mode(j1).endTime(), -INFINITY, 0.0};
      for (int j = j0; j <= j1; ++j) {
        const Mode& M = plan_.mode(j);
        for (int k = 0; k + 1 < M.knot_times.size(); ++k)
          for (double t : auditSampleTimes(M, k, o_.samples_per_segment))
            s.apex_clearance = std::max(s.apex_clearance, footHeight(M, contacts, t));
      }
      const double t_mid = 0.5 * (s.t_start + s.t_end);
      s.midswing_clearance = footHeight(plan_.mode(plan_.modeAt(t_mid)), contacts, t_mid);
      g.swings.push_back(s);
      j0 = j1;
    }
  }

  /// The foot in contact in mode j whose origin is furthest back at the mode's start.
  int trailingFoot(int j) {
    const Mode& M = plan_.mode(j);
    multibody::forwardKinematics(model_, data_, Eigen::VectorXd(M.state.value(M.startTime()).head(model_.nq())));
    int trailing = -1;
    for (const auto& [body, contacts] : feet_)
      if (footInContact(contacts, active_[j]) && (trailing < 0 || data_.p_WB[body].x() < data_.p_WB[trailing].x()))
        trailing = body;
    return trailing;
  }

  /// Coordinate i is on the chain of body b: joint i moves body i + 1, an ancestor of b or b itself.
  bool onChain(int i, int b) const {
    for (; b > 0; b = model_.bodies[b].parent)
      if (b == i + 1) return true;
    return false;
  }

  /// Ankle work of mode j if it is a double support (≥ 2 feet in contact).
  void ankleWork(int j, GaitMetrics& g) {
    int in_contact = 0;
    for (const auto& [body, contacts] : feet_) in_contact += footInContact(contacts, active_[j]);
    if (in_contact < 2) return;
    g.double_support_time += plan_.mode(j).endTime() - plan_.mode(j).startTime();
    if (ankles_.empty()) return;
    const Mode& M = plan_.mode(j);
    const int n = model_.nq(), trailing = trailingFoot(j);
    const auto power = [&](double t, bool passive, bool trailing_only) {
      const Eigen::VectorXd x = M.state.value(t);
      Eigen::VectorXd tau = model_.B * M.input.value(t);
      if (passive) tau += multibody::passiveForces<double>(model_, x.head(n), x.tail(n));
      double p = 0.0;
      for (int i : ankles_)
        if (!trailing_only || onChain(i, trailing)) p += tau(i) * x(n + i);
      return p;
    };
    const auto work = [&](bool passive, bool trailing_only) {
      return integrateOverMode(M, [&](double t) { return power(t, passive, trailing_only); }, o_.subintervals);
    };
    g.ankle_work_double_support += work(true, false);
    g.ankle_actuator_work_double_support += work(false, false);
    g.push_off_work += work(true, true);
  }

  static void summarise(GaitMetrics& g) {
    if (!g.steps.empty()) {
      g.cadence = 60.0 * static_cast<double>(g.steps.size()) / g.duration;
      std::vector<double> length, width;
      for (const GaitStep& s : g.steps) length.push_back(s.length), width.push_back(s.width);
      g.step_length = mean(length);
      g.step_width = mean(width);
    }
    for (const GaitSwing& s : g.swings) {
      g.swing_apex_clearance = std::isnan(g.swing_apex_clearance) ? s.apex_clearance
                                                                   : std::min(g.swing_apex_clearance, s.apex_clearance);
      g.midswing_clearance = std::isnan(g.midswing_clearance) ? s.midswing_clearance
                                                               : std::min(g.midswing_clearance, s.midswing_clearance);
    }
    for (const GaitTouchdown& d : g.touchdowns) {
      g.touchdown_normal_speed = std::fmax(g.touchdown_normal_speed, d.normal_speed);  // fmax ignores the NaN
      g.touchdown_tangential_speed = std::fmax(g.touchdown_tangential_speed, d.tangential_speed);
    }
    for (const GaitImpact& i : g.impacts) {
      g.impact_energy_loss = std::fmax(g.impact_energy_loss, i.energyLost());
      g.impact_energy_fraction = std::fmax(g.impact_energy_fraction, i.fractionLost());
    }
  }

  const Model& model_;
  const Trajectory& plan_;
  const GaitOptions& o_;
  std::map<int, std::vector<int>> feet_;
  std::vector<int> ankles_;
  multibody::Data<double> data_;
  std::vector<std::set<int>> active_;
};

}  // namespace

std::map<int, std::vector<int>> footBodies(const Model& model, const std::vector<std::string>& feet) {
  std::map<int, std::vector<int>> by_body;
  for (int c = 0; c < static_cast<int>(model.contacts.size()); ++c) by_body[model.contacts[c].body].push_back(c);
  std::map<int, std::vector<int>> out;
  if (feet.empty()) {
    for (const auto& [body, cs] : by_body)
      if (cs.size() >= 2) out[body] = cs;
    return out;
  }
  for (const std::string& name : feet) {
    const int body = model.bodyIndex(name);
    if (!by_body.count(body)) throw ArgumentError("footBodies: foot '" + name + "' carries no contact point");
    out[body] = by_body[body];
  }
  return out;
}

std::vector<std::pair<int, int>> footTouchdowns(const std::map<int, std::vector<int>>& feet,
                                                const std::vector<std::set<int>>& active) {
  std::vector<std::pair<int, int>> out;
  for (size_t j = 1; j < active.size(); ++j)
    for (const auto& [body, contacts] : feet)
      if (!footInContact(contacts, active[j - 1]) && footInContact(contacts, active[j]))
        out.emplace_back(static_cast<int>(j), body);
  return out;
}

GaitMetrics gaitMetrics(const Model& model, const Trajectory& plan, const GaitOptions& options) {
  plan.checkModel("gaitMetrics", model);
  if (options.samples_per_segment < 1 || options.samples_per_segment > 10000)
    throw ArgumentError("gaitMetrics: samples_per_segment " + std::to_string(options.samples_per_segment) +
                        " is outside [1, 10000]");
  if (options.subintervals < 2 || options.subintervals % 2 != 0)
    throw ArgumentError("gaitMetrics: subintervals must be even and >= 2, got " + std::to_string(options.subintervals));
  if (options.forward_coordinate < -1 || options.forward_coordinate >= model.nq())
    throw ArgumentError("gaitMetrics: forward_coordinate " + std::to_string(options.forward_coordinate) +
                        " is outside [-1, nq)");
  return GaitMeter(model, plan, options).measure();
}

std::vector<std::pair<std::string, double>> gaitSummary(const GaitMetrics& g) {
  const std::vector<std::pair<std::string, double>> all = {
      {"cadence", g.cadence},
      {"step_length", g.step_length},
      {"step_width", g.step_width},
      {"advance_per_step", g.advance_per_step},
      {"swing_apex_clearance", g.swing_apex_clearance},
      {"midswing_clearance", g.midswing_clearance},
      {"touchdown_normal_speed", g.touchdown_normal_speed},
      {"touchdown_tangential_speed", g.touchdown_tangential_speed},
      {"impact_energy_loss", g.impact_energy_loss},
      {"impact_energy_fraction", g.impact_energy_fraction},
      {"ankle_work_double_support", g.ankle_work_double_support},
      {"ankle_actuator_work_double_support", g.ankle_actuator_work_double_support},
      {"push_off_work", g.push_off_work},
      {"double_support_time", g.double_support_time}};
  std::vector<std::pair<std::string, double>> out;
  for (const auto& [name, value] : all)
    if (!std::isnan(value)) out.emplace_back(name, value);
  return out;
}

}  // namespace dircon::trajectory
