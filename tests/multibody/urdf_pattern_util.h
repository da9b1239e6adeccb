#pragma once
// Helpers of the URDF pattern tests (test_urdf_patterns.cpp,
// test_public_urdfs.cpp): the pattern files and the loader's error text.
#include <gtest/gtest.h>

#include <iostream>
#include <string>
#include <vector>

#include "common/error.h"
#include "multibody/model.h"

namespace dircon::multibody::pattern_test {

/// tests/multibody/urdf_patterns/<name>.
inline std::string pattern(const std::string& name) {
  return std::string(DIRCON_SOURCE_DIR) + "/tests/multibody/urdf_patterns/" + name;
}

/// The InputError text of loading `model_file` ("" if it loads).
inline std::string loadError(const std::string& model_file) {
  try {
    loadModel(model_file);
  } catch (const InputError& e) {
    std::cout << "  [message] " << e.what() << "\n";
    return e.what();
  }
  return "";
}

/// `msg` is not empty and contains every needle.
inline void expectContains(const std::string& msg, const std::vector<std::string>& needles) {
  EXPECT_FALSE(msg.empty()) << "did not throw";
  for (const auto& n : needles) EXPECT_NE(msg.find(n), std::string::npos) << "\"" << msg << "\" lacks \"" << n << "\"";
}

}  // namespace dircon::multibody::pattern_test
