#include "experiment/tracking_metrics.h"

#include <algorithm>
#include <cmath>

#include "trajectory/cost_of_transport.h"

namespace dircon::experiment {

namespace {

/// ‖q̃‖∞ and ‖ṽ‖∞ over the tracked coordinates at every sample.
struct ErrorSeries {
  std::vector<double> t, q, v;
};

ErrorSeries errorSeries(const MirroredGait& gait, const sim::SimResult& run, const std::vector<int>& tracked, int n) {
  ErrorSeries e;
  for (Eigen::Index k = 0; k < run.t.size(); ++k) {
    const Eigen::VectorXd d = run.x.col(k) - gait.nominalState(run.t(k));
    double q = 0.0, v = 0.0;
    for (int i : tracked) {
      q = std::max(q, std::abs(d(i)));
      v = std::max(v, std::abs(d(n + i)));
    }
    e.t.push_back(run.t(k));
    e.q.push_back(q);
    e.v.push_back(v);
  }
  return e;
}

double maxOver(const ErrorSeries& e, double a, double b) {
  double m = 0.0;
  for (size_t k = 0; k < e.t.size(); ++k)
    if (e.t[k] >= a && e.t[k] < b) m = std::max(m, e.q[k]);
  return m;
}

double executedWork(const multibody::Model& model, const sim::SimResult& run) {
  const int n = model.nv();
  double work = 0.0;
  for (Eigen::Index k = 0; k + 1 < run.t.size(); ++k) {
    const double h = run.t(k + 1) - run.t(k);
    const Eigen::VectorXd qd0 = model.B.transpose() * run.x.col(k).tail(n);
    const Eigen::VectorXd qd1 = model.B.transpose() * run.x.col(k + 1).tail(n);
    // u held on [t_k, t_k+1): |u_i| ∫|q̇_i| dt by the trapezoid.
    work += h * 0.5 * (run.u.col(k).cwiseAbs().dot(qd0.cwiseAbs() + qd1.cwiseAbs()));
  }
  return work;
}

std::vector<double> plannedImpacts(const trajectory::Trajectory& plan) {
  std::vector<double> t;
  for (int j = 1; j < plan.numModes(); ++j)
    for (const std::string& c : plan.mode(j).contacts)
      if (std::find(plan.mode(j - 1).contacts.begin(), plan.mode(j - 1).contacts.end(), c) ==
          plan.mode(j - 1).contacts.end()) {
        t.push_back(plan.mode(j).startTime() - plan.startTime());
        break;
      }
  return t;
}

}  // namespace

TrackingMetrics trackingMetrics(const multibody::Model& model, const MirroredGait& gait, const sim::SimResult& run,
                                const std::vector<int>& tracked, double window, double recovery_floor) {
  TrackingMetrics m;
  const int n = model.nv();
  const ErrorSeries e = errorSeries(gait, run, tracked, n);
  const double t_last = run.t.size() ? run.t(run.t.size() - 1) : gait.startTime();
  m.simulated_time = t_last - gait.startTime();
  m.steps.assign(std::min(gait.steps(), gait.stepAt(t_last) + 1), StepError{});
  for (size_t k = 0; k < e.t.size(); ++k) {
    StepError& s = m.steps[gait.stepAt(e.t[k])];
    s.q_max = std::max(s.q_max, e.q[k]);
    s.v_max = std::max(s.v_max, e.v[k]);
    s.q_rms += e.q[k] * e.q[k];
    s.v_rms += e.v[k] * e.v[k];
    ++s.samples;
  }
  for (StepError& s : m.steps) {
    s.q_rms = s.samples ? std::sqrt(s.q_rms / s.samples) : 0.0;
    s.v_rms = s.samples ? std::sqrt(s.v_rms / s.samples) : 0.0;
  }
  const double T = gait.stepDuration();
  for (int k = 0; k < gait.steps(); ++k)
    for (double t_rel : plannedImpacts(gait.plan())) {
      ImpactError i;
      i.step = k;
      i.t_planned = gait.startTime() + k * T + t_rel;
      if (i.t_planned + window > t_last) continue;
      for (const sim::SimEvent& ev : run.events)
        if (ev.kind == sim::EventKind::kTouchdown && std::abs(ev.t - i.t_planned) <= window && i.touchdown < 0)
          i.touchdown = ev.t;
      i.q_before = maxOver(e, i.t_planned - window, i.t_planned);
      i.q_after = maxOver(e, i.t_planned, i.t_planned + window + 1e-12);
      i.q_step_end = maxOver(e, i.t_planned + T - window, i.t_planned + T);
      i.recovered = i.t_planned + T <= t_last && i.q_step_end <= std::max(i.q_before * (1 + 1e-9), recovery_floor);
      m.impacts.push_back(i);
    }
  m.executed_work = executedWork(model, run);
  m.executed_distance = run.t.size() ? run.x(gait.forwardIndex(), run.t.size() - 1) - run.x(gait.forwardIndex(), 0) : 0.0;
  const double weight = model.totalMass() * model.gravity_W.norm();
  m.executed_cot = std::abs(m.executed_distance) > 1e-3 ? m.executed_work / (weight * std::abs(m.executed_distance)) : 0.0;
  m.nominal_cot = trajectory::costOfTransport(gait.plan(), model, gait.forwardIndex());
  return m;
}

}  // namespace dircon::experiment
