#pragma once
// CPU time of the calling thread, for the measured splits of a solve
// (nlp/ipopt_solver.cpp, bench/bench_dircon.cpp).
#include <ctime>

namespace dircon {

/// CPU time (user + system) consumed by the calling thread so far, in seconds.
inline double threadCpuSeconds() {
  timespec t{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace dircon
