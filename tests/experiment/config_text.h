#pragma once
// Editing a config's text in the experiment tests.
#include <gtest/gtest.h>

#include <string>

namespace dircon::experiment::testing {

/// `text` with the first `from` replaced by `to`; a test failure if `from` is not in it.
inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test setup: '" << from << "' not in the config";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

}  // namespace dircon::experiment::testing
