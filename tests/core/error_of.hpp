#pragma once
// Test helper: the message of the core::InputError that f() throws, "" when it throws none
// (any other exception propagates to the test).
#include <string>

#include "core/error.hpp"

namespace aerorom::test {

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace aerorom::test
