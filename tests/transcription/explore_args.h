#pragma once
// Command-line arguments key=value of the exploration drivers
// (climb_explore): each key must be one of `args`, whose
// values are the defaults and receive the given ones.
#include <iostream>
#include <map>
#include <string>

#include "nlp/ipopt_solver.h"
#include "transcription/manifold_check.h"
#include "transcription/transcription.h"

namespace dircon::testing {

/// false (after printing the argument to stderr) on an argument that is not
/// key=value with a known key.
inline bool parseExploreArgs(int argc, char** argv, std::map<std::string, std::string>& args) {
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    const auto eq = s.find('=');
    if (eq == std::string::npos || !args.count(s.substr(0, eq))) {
      std::cerr << "bad argument " << s << " (known: ";
      for (const auto& [k, v] : args) std::cerr << k << " ";
      std::cerr << ")\n";
      return false;
    }
    args[s.substr(0, eq)] = s.substr(eq + 1);
  }
  return true;
}

/// Solves `tr` single-threaded with `ip` (the driver's own settings) plus the
/// shared keys hess, iter, cpu, print, mem, tol, fscale, uscale (forces ×fscale,
/// torques ×uscale; both 1: no variable scaling), runs the manifold check and
/// prints the status line and the check.
inline nlp::SolveResult exploreSolve(transcription::Transcription& tr,
                                     std::map<std::string, std::string>& a,
                                               nlp::IpoptOptions ip) {
  ip.hessian_approximation = a["hess"];
  ip.max_iter = std::stoi(a["iter"]);
  ip.max_cpu_time = std::stod(a["cpu"]);
  ip.print_level = std::stoi(a["print"]);
  ip.limited_memory_max_history = std::stoi(a["mem"]);
  ip.tol = std::stod(a["tol"]);
  if (std::stod(a["fscale"]) != 1.0 || std::stod(a["uscale"]) != 1.0)
    ip.variable_scaling = tr.variableScaling(std::stod(a["fscale"]), std::stod(a["uscale"]));
  transcription::ManifoldCheck check;
  const nlp::SolveResult r = transcription::solveAndCheck(tr, ip, {}, &check);
  std::cout << "status " << nlp::toString(r.status) << " iterations " << r.iterations << " cpu "
            << r.cpu_total << " s (callbacks " << r.cpu_callbacks << ") violation " << r.max_violation
            << " at " << r.worst_constraint << " cost " << r.cost << "\n"
            << "check: " << check.summary() << "\n";
  return r;
}

}  // namespace dircon::testing
