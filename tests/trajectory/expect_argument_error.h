#pragma once
// Expects an ArgumentError whose message contains a fragment.
#include <gtest/gtest.h>

#include <string>

#include "common/error.h"

namespace dircon::trajectory_testing {

template <class F>
void expectArgumentError(F&& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no ArgumentError thrown";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

}  // namespace dircon::trajectory_testing
