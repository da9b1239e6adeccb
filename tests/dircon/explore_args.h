#pragma once
// Command-line arguments key=value of the exploration drivers
// (biped3d_explore, climb_explore): each key must be one of `args`, whose
// values are the defaults and receive the given ones.
#include <iostream>
#include <map>
#include <string>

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

}  // namespace dircon::testing
