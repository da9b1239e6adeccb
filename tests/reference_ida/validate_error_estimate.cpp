// Validation driver (not a test): the a-posteriori segment error estimate
// (transcription/error_estimate.h) against the IDA segment replay
// (reference/open_loop_check.h) on stored plans; the table of
// src/transcription/README.md ("A-posteriori error estimate") comes from it.
//
//   validate_error_estimate RTOL MIN_SUBSTEPS MAX_SUBSTEP NAME MODEL PLAN [NAME MODEL PLAN ...]
//
// Prints one line per segment (IDA and estimate, position and velocity) and
// per plan: the Spearman rank correlation over the segments and the ratio
// estimate / replay (median, min, max) of each part, and the CPU seconds of
// the IDA replay and of the estimate.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>
#include <vector>

#include "common/cpu_time.h"
#include "transcription/error_estimate.h"
#include "multibody/constraints.h"
#include "multibody/dynamics.h"
#include "multibody/model.h"
#include "reference/open_loop_check.h"
#include "trajectory/trajectory_file.h"

namespace {

using namespace dircon;

std::vector<double> ranks(const std::vector<double>& v) {
  std::vector<size_t> idx(v.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (size_t i = 0; i < idx.size();) {
    size_t j = i;
    while (j + 1 < idx.size() && v[idx[j + 1]] == v[idx[i]]) ++j;
    for (size_t k = i; k <= j; ++k) r[idx[k]] = 0.5 * (i + j);
    i = j + 1;
  }
  return r;
}

double spearman(const std::vector<double>& a, const std::vector<double>& b) {
  const std::vector<double> ra = ranks(a), rb = ranks(b);
  const double n = static_cast<double>(a.size()), mean = 0.5 * (n - 1);
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    sab += (ra[i] - mean) * (rb[i] - mean), saa += (ra[i] - mean) * (ra[i] - mean), sbb += (rb[i] - mean) * (rb[i] - mean);
  }
  return sab / std::sqrt(saa * sbb);
}

void ratios(const char* what, const std::vector<double>& est, const std::vector<double>& ida) {
  std::vector<double> r;
  for (size_t i = 0; i < est.size(); ++i) r.push_back(est[i] / ida[i]);
  std::sort(r.begin(), r.end());
  const double med = r.size() % 2 ? r[r.size() / 2] : 0.5 * (r[r.size() / 2 - 1] + r[r.size() / 2]);
  std::printf("  %s: spearman %.3f  ratio est/ida median %.3g  range [%.3g, %.3g]\n", what, spearman(est, ida), med,
              r.front(), r.back());
}

/// The alternative measured against RK4: the integral over the segment of
/// the state spline's residual r(t) = ẋ_s(t) − (v_s, v̇(x_s, u)) (3-point
/// Gauss–Legendre on every piece between state and input breakpoints),
/// split by unit; to first order the one-step error when the dynamics do
/// not amplify it over the segment.
trajectory::PlanSegmentErrors residualEstimate(const multibody::Model& model, const trajectory::Trajectory& plan) {
  const int n = model.nq();
  multibody::Data<double> data(model);
  const double gx[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)}, gw[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
  trajectory::PlanSegmentErrors out;
  for (const trajectory::Mode& M : plan.modes()) {
    const multibody::ConstraintSet set = multibody::makeConstraintSet(model, M.contacts);
    trajectory::ModeSegmentErrors mode{M.name, {}};
    for (int k = 0; k + 1 < M.knot_times.size(); ++k) {
      const double t0 = M.knot_times(k), t1 = M.knot_times(k + 1);
      std::vector<double> t{t0, t1};
      for (const Eigen::VectorXd* b : {&M.state.times(), &M.input.times()})
        for (Eigen::Index i = 0; i < b->size(); ++i)
          if ((*b)(i) > t0 && (*b)(i) < t1) t.push_back((*b)(i));
      std::sort(t.begin(), t.end());
      Eigen::VectorXd integral = Eigen::VectorXd::Zero(2 * n);
      for (size_t p = 0; p + 1 < t.size(); ++p) {
        const double mid = 0.5 * (t[p] + t[p + 1]), half = 0.5 * (t[p + 1] - t[p]);
        for (int g = 0; g < 3; ++g) {
          const double tg = mid + half * gx[g];
          const Eigen::VectorXd x = M.state.value(tg), xdot = M.state.derivative(tg);
          Eigen::VectorXd f(2 * n);
          f << x.tail(n),
              multibody::constrainedForwardDynamics<double>(model, data, set, x.head(n), x.tail(n), M.input.value(tg)).vdot;
          integral += half * gw[g] * (xdot - f);
        }
      }
      mode.segments.push_back({integral.head(n).cwiseAbs().maxCoeff(), integral.tail(n).cwiseAbs().maxCoeff()});
    }
    out.push_back(std::move(mode));
  }
  return out;
}

void validate(const std::string& name, const std::string& model_file, const std::string& plan_file,
              const reference::IdaOptions& ida, const transcription::ErrorEstimateOptions& eo) {
  const multibody::Model model = multibody::loadModel(model_file);
  const trajectory::Trajectory plan = trajectory::loadTrajectory(plan_file, model_file);
  double c0 = threadCpuSeconds();
  const reference::OpenLoopCheck check = reference::checkOpenLoop(model, plan, ida);
  const double ida_cpu = threadCpuSeconds() - c0;
  c0 = threadCpuSeconds();
  for (int j = 0; j < plan.numModes(); ++j) reference::replayMode(model, plan, j, plan.mode(j).knot_times, ida);
  const double mode_cpu = threadCpuSeconds() - c0;
  c0 = threadCpuSeconds();
  const trajectory::PlanSegmentErrors est = transcription::estimateSegmentErrors(model, plan, eo);
  const double est_cpu = threadCpuSeconds() - c0;
  c0 = threadCpuSeconds();
  const trajectory::PlanSegmentErrors res = residualEstimate(model, plan);
  const double res_cpu = threadCpuSeconds() - c0;
  std::vector<double> ip, iv, ep, ev, rp, rv;
  int segments = 0;
  for (size_t j = 0; j < est.size(); ++j) {
    const auto& rep = check.modes[j];
    if (!rep.failure.empty()) std::printf("%s %s: IDA failed: %s\n", name.c_str(), rep.mode.c_str(), rep.failure.c_str());
    for (size_t k = 0; k < est[j].segments.size(); ++k, ++segments) {
      if (k >= rep.segment_errors.segments.size()) continue;
      const auto& a = rep.segment_errors.segments[k];
      const auto& b = est[j].segments[k];
      std::printf("%s,%s,%zu,%.4f,%.3e,%.3e,%.3e,%.3e\n", name.c_str(), rep.mode.c_str(), k,
                  plan.mode(static_cast<int>(j)).knot_times(k + 1), a.position, a.velocity, b.position, b.velocity);
      ip.push_back(a.position), iv.push_back(a.velocity), ep.push_back(b.position), ev.push_back(b.velocity);
      rp.push_back(res[j].segments[k].position), rv.push_back(res[j].segments[k].velocity);
    }
  }
  std::printf("%s: %d segments (%zu replayed); CPU: IDA check %.3f s (mode replays %.3f s, segment replays %.2f "
              "ms/segment), estimate %.4f s (%.3f ms/segment)\n",
              name.c_str(), segments, ip.size(), ida_cpu, mode_cpu, 1e3 * (ida_cpu - mode_cpu) / segments, est_cpu,
              1e3 * est_cpu / segments);
  if (ip.size() < 2) return;
  ratios("position", ep, ip);
  ratios("velocity", ev, iv);
  std::printf("  spline residual integral (%.3f ms/segment):\n", 1e3 * res_cpu / segments);
  ratios("position", rp, ip);
  ratios("velocity", rv, iv);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 7 || (argc - 4) % 3 != 0) {
    std::fprintf(stderr, "usage: %s RTOL MIN_SUBSTEPS MAX_SUBSTEP NAME MODEL PLAN [NAME MODEL PLAN ...]\n", argv[0]);
    return 2;
  }
  reference::IdaOptions ida;
  ida.rtol = ida.atol = std::stod(argv[1]);
  ida.manifold_tolerance = 1e-6;
  transcription::ErrorEstimateOptions eo;
  eo.min_substeps = std::stoi(argv[2]);
  eo.max_substep = std::stod(argv[3]);
  for (int i = 4; i + 2 < argc; i += 3) validate(argv[i], argv[i + 1], argv[i + 2], ida, eo);
  return 0;
}
