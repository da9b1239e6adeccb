#pragma once
// Context lines every benchmark program prints in its header (and in its
// JSON output): the BLAS, LAPACK and MUMPS libraries actually loaded, which
// decide Ipopt's linear-algebra speed (bench/README.md).
#include <string>

#include <benchmark/benchmark.h>

#include "experiment/provenance.h"

namespace dircon::bench {

inline void addLinearAlgebraContext() {
  const nlohmann::json libs = experiment::linearAlgebraLibraries();
  for (const char* kind : {"blas", "lapack", "mumps"}) {
    std::string paths;
    for (const auto& p : libs[kind]) paths += (paths.empty() ? "" : " ") + p.get<std::string>();
    benchmark::AddCustomContext(kind, paths.empty() ? "(not loaded)" : paths);
  }
}

}  // namespace dircon::bench

/// BENCHMARK_MAIN with the linear-algebra context added.
#define DIRCON_BENCHMARK_MAIN()                                        \
  int main(int argc, char** argv) {                                    \
    dircon::bench::addLinearAlgebraContext();                          \
    benchmark::Initialize(&argc, argv);                                \
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;  \
    benchmark::RunSpecifiedBenchmarks();                               \
    benchmark::Shutdown();                                             \
    return 0;                                                          \
  }
