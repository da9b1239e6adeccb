// Google Benchmark of the hybrid simulator (src/sim, issue 19): the
// real-time factor of simulating planar_biped and biped3d standing on every
// foot contact under the joint PD law sim::StandingPd (gains on the
// effective joint inertia, ω = 40 rad/s, ζ = 1, plus the holding torques)
// sampled at 1 kHz with zero-order hold, plus a disturbance torque
// 2 sin(2π · 2 t + i) N·m on input i, so the input changes at every sample
// and IDA restarts there, as in a closed loop. Each iteration simulates
// kSimulated seconds from the home pose at rest; the IDA Jacobian is the
// default forward autodiff or IDA's difference quotients (second argument).
// Counters: RTF = simulated seconds per wall second (> 1: faster than real
// time), ida_steps and phase_starts per run, and the end reason checked
// (a run that does not reach its end time is reported as an error).
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "bench_context.h"
#include "sim/simulator.h"
#include "sim/standing_pd.h"

namespace {

using namespace dircon;

constexpr double kSimulated = 0.2;  // s per iteration
const char* const kRobots[] = {"planar_biped", "biped3d"};

struct Standing {
  multibody::Model model;
  std::unique_ptr<sim::StandingPd> pd;
  Eigen::VectorXd x0;
};

const Standing& standing(const std::string& robot) {
  static std::map<std::string, std::unique_ptr<Standing>> cache;
  auto& slot = cache[robot];
  if (slot) return *slot;
  slot = std::make_unique<Standing>();
  slot->model = multibody::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/" + robot + "/model.yaml");
  const multibody::Model& m = slot->model;
  std::vector<std::string> contacts;
  for (const auto& c : m.contacts) contacts.push_back(c.name);
  slot->pd = std::make_unique<sim::StandingPd>(m, m.q_home, contacts);
  slot->x0 = Eigen::VectorXd::Zero(m.nx());
  slot->x0.head(m.nq()) = m.q_home;
  return *slot;
}

void BM_SimStanding(benchmark::State& state) {
  const std::string robot = kRobots[state.range(0)];
  const bool dq = state.range(1) != 0;
  state.SetLabel(robot + (dq ? " ida_dq" : " ida_autodiff"));
  const Standing& s = standing(robot);
  sim::SimOptions options;
  options.control_rate = 1000.0;
  if (dq) options.ida.jacobian = integration::IdaJacobian::kDifferenceQuotient;
  const sim::Simulator simulator(s.model, options);
  const sim::StandingPd& pd = *s.pd;
  const sim::Controller controller = [&pd](double t, const Eigen::VectorXd& x) {
    Eigen::VectorXd u = pd(t, x);
    for (Eigen::Index i = 0; i < u.size(); ++i) u(i) += 2.0 * std::sin(2.0 * M_PI * 2.0 * t + static_cast<double>(i));
    return u;
  };
  long steps = 0, starts = 0;
  for (auto _ : state) {
    const sim::SimResult r = simulator.run(s.x0, 0.0, kSimulated, controller);
    if (!r.ok() || r.end_reason != sim::EndReason::kTimeReached) {
      state.SkipWithError(("run ended: " + r.endDescription()).c_str());
      return;
    }
    steps += r.steps;
    starts += r.phase_starts;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["RTF"] = benchmark::Counter(kSimulated, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["ida_steps"] = static_cast<double>(steps) / n;
  state.counters["phase_starts"] = static_cast<double>(starts) / n;
}
BENCHMARK(BM_SimStanding)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->ArgNames({"robot", "dq"})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);

}  // namespace

DIRCON_BENCHMARK_MAIN();
