#pragma once
// The `dircon` command line (see usage()).
#include <iosfwd>
#include <string>
#include <vector>

#include "experiment/registry.h"

namespace dircon::experiment {

std::string usage();

/// Runs one command; `args` excludes the program name. Returns the exit
/// status: 0 success, 1 failed check / failed run / bad input, 2 usage error.
int runCli(const std::vector<std::string>& args, const Registry& registry, std::ostream& out, std::ostream& err);

}  // namespace dircon::experiment
