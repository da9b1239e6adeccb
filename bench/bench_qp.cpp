// Google Benchmark of the dense QP solver (src/qp) at the QP controller's
// sizes (§III-C, eq. 24: n = 30, 60, 100 variables), cold started, warm
// started from the previous QP's active set, and Ipopt on the same QPs.
//
// The QPs mimic a control loop: one seeded random QP with a known optimum
// (tests/qp/random_qp.h; n/3 equalities, n/5 two-sided rows, bounds on
// every variable, about 30 % of the inequalities active) and a sequence of
// kSequence neighbours whose g and b_eq drift by a random walk (1e-3 per
// step), as from one control step to the next. "warm" solves QP k from the
// active set of QP k−1; "cold" and "ipopt" solve the same QP k from scratch.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <random>

#include "bench_context.h"
#include "../tests/qp/ipopt_oracle.h"
#include "../tests/qp/random_qp.h"
#include "qp/solver.h"

namespace {
using namespace dircon::qp;

constexpr std::uint64_t kSeed = 20261215;
constexpr int kSequence = 16;

struct Sequence {
  std::vector<Problem> qps;
  std::vector<ActiveSet> active;  ///< optimal active set of each QP (cold solve)
  // Per solve: main-loop active-set changes, and changes while installing a
  // warm start (the given one, or in later proximal rounds the previous round's).
  double cold_iterations = 0, cold_install = 0, warm_iterations = 0, warm_install = 0;
};

/// kind: "definite" (H ≻ 0), "semidefinite" (rank n − m_eq/2, made definite by
/// the equalities), or "controller" (testing::controllerQp, the planar eq. 24
/// structure of eq. 24).
const Sequence& sequence(int n, const std::string& kind) {
  static std::map<std::pair<int, std::string>, Sequence> cache;
  auto it = cache.find({n, kind});
  if (it != cache.end()) return it->second;
  testing::RandomQpOptions o;
  o.n = n;
  o.m_eq = n / 3;
  o.m_in = n / 5;
  o.p_active = 0.3;
  o.p_weak = 0.0;
  if (kind == "semidefinite") o.h_rank = n - o.m_eq / 2;
  const std::uint64_t seed = kSeed + n;
  std::printf("bench_qp: n = %d (%s), seed %llu\n", n, kind.c_str(), static_cast<unsigned long long>(seed));
  Sequence s;
  // "controller": 7 velocities, 4 torques and (n − 11)/4 planar contacts (n = 27: 4 contacts, double support).
  Problem p = kind == "controller" ? testing::controllerQp(7, 4, (n - 11) / 4, seed).problem
                                   : testing::randomQp(o, seed).problem;
  std::mt19937_64 rng(seed + 1);
  std::normal_distribution<double> normal;
  for (int k = 0; k < kSequence; ++k) {
    for (int i = 0; i < p.g.size(); ++i) p.g(i) += 1e-3 * normal(rng);
    for (int i = 0; i < p.b_eq.size(); ++i) p.b_eq(i) += 1e-3 * normal(rng);
    const Result r = solve(p);
    if (r.status != Status::kOptimal) {
      std::fprintf(stderr, "bench_qp: QP %d of n = %d is %s: %s\n", k, n, toString(r.status).c_str(),
                   r.message.c_str());
      std::abort();
    }
    s.qps.push_back(p);
    s.active.push_back(r.active_set);
  }
  for (int k = 1; k < kSequence; ++k) {
    const Result c = solve(s.qps[k]);
    s.cold_iterations += c.iterations;
    s.cold_install += c.warm_start_changes;
    const Result w = solve(s.qps[k], {}, &s.active[k - 1]);
    s.warm_iterations += w.iterations;
    s.warm_install += w.warm_start_changes;
  }
  s.cold_iterations /= kSequence - 1;
  s.cold_install /= kSequence - 1;
  s.warm_iterations /= kSequence - 1;
  s.warm_install /= kSequence - 1;
  return cache[{n, kind}] = std::move(s);
}

void BM_QpCold(benchmark::State& state, const std::string& kind) {
  const Sequence& s = sequence(static_cast<int>(state.range(0)), kind);
  Workspace ws;  // kept across solves, as a controller would
  int k = 1;
  for (auto _ : state) {
    Result r = solve(s.qps[k], {}, nullptr, ws);
    benchmark::DoNotOptimize(r.x.data());
    if (r.status != Status::kOptimal) state.SkipWithError(r.message.c_str());
    k = k + 1 < kSequence ? k + 1 : 1;
  }
  state.counters["active_set_changes"] = s.cold_iterations;
  state.counters["warm_start_changes"] = s.cold_install;  // proximal rounds after the first only
}

void BM_QpWarm(benchmark::State& state, const std::string& kind) {
  const Sequence& s = sequence(static_cast<int>(state.range(0)), kind);
  Workspace ws;
  int k = 1;
  for (auto _ : state) {
    Result r = solve(s.qps[k], {}, &s.active[k - 1], ws);
    benchmark::DoNotOptimize(r.x.data());
    if (r.status != Status::kOptimal) state.SkipWithError(r.message.c_str());
    k = k + 1 < kSequence ? k + 1 : 1;
  }
  state.counters["active_set_changes"] = s.warm_iterations;  // after installing the warm start
  state.counters["warm_start_changes"] = s.warm_install;     // adds and releases while installing it
}

void BM_QpIpopt(benchmark::State& state, const std::string& kind) {
  const Sequence& s = sequence(static_cast<int>(state.range(0)), kind);
  auto options = testing::oracleOptions();
  options.tol = 1e-8;  // Ipopt's default tolerance, not the oracle's 1e-12
  options.constr_viol_tol = 1e-8;
  int k = 1;
  double iterations = 0, solves = 0;
  for (auto _ : state) {
    const auto r = testing::solveWithIpopt(s.qps[k], options);
    benchmark::DoNotOptimize(r.z.data());
    if (!dircon::nlp::isSuccess(r.status)) state.SkipWithError(r.message.c_str());
    iterations += r.iterations;
    solves += 1;
    k = k + 1 < kSequence ? k + 1 : 1;
  }
  state.counters["ipopt_iterations"] = iterations / std::max(1.0, solves);
}

BENCHMARK_CAPTURE(BM_QpCold, definite, std::string("definite"))
    ->Arg(30)
    ->Arg(60)
    ->Arg(100)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_QpWarm, definite, std::string("definite"))
    ->Arg(30)
    ->Arg(60)
    ->Arg(100)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_QpIpopt, definite, std::string("definite"))
    ->Arg(30)
    ->Arg(60)
    ->Arg(100)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_QpCold, semidefinite, std::string("semidefinite"))->Arg(60)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_QpWarm, semidefinite, std::string("semidefinite"))->Arg(60)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_QpIpopt, semidefinite, std::string("semidefinite"))->Arg(60)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_QpCold, controller, std::string("controller"))->Arg(27)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_QpWarm, controller, std::string("controller"))->Arg(27)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_QpIpopt, controller, std::string("controller"))->Arg(27)->Unit(benchmark::kMicrosecond);

}  // namespace

DIRCON_BENCHMARK_MAIN()
