#pragma once
// Project-wide error types. Every error names what was wrong: the file and
// element for input files, the argument for API calls.
#include <stdexcept>
#include <string>

namespace dircon {

/// Malformed or physically invalid input file (URDF, model file, config).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A function was called with an argument of the wrong size, a NaN, an
/// unknown name or an inconsistent value.
class ArgumentError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace dircon
