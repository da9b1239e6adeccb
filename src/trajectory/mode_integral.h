#pragma once
// ∫ f(t) dt over one mode of a plan by composite Simpson on `subintervals`
// (even, ≥ 2) pieces of every interval between consecutive breakpoints of
// the state spline and the input hold, so the integrand of the state and
// input is smooth on each piece (cost_of_transport.h, gait_metrics.h).
#include <algorithm>
#include <vector>

#include "trajectory/trajectory.h"

namespace dircon::trajectory {

template <class F>
double integrateOverMode(const Mode& m, F&& f, int subintervals) {
  std::vector<double> breaks(m.state.times().data(), m.state.times().data() + m.state.times().size());
  for (int k = 0; k < m.input.times().size(); ++k) breaks.push_back(m.input.times()(k));
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  double integral = 0.0;
  for (size_t b = 0; b + 1 < breaks.size(); ++b) {
    const double a = breaks[b], h = (breaks[b + 1] - a) / subintervals;
    double sum = f(a) + f(breaks[b + 1]);
    for (int i = 1; i < subintervals; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
    integral += sum * h / 3.0;
  }
  return integral;
}

}  // namespace dircon::trajectory
