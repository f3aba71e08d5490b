#pragma once
// The message of the handseg::Error a call throws, or "" when it throws none.

#include <functional>
#include <string>

#include "handseg/core/error.hpp"

namespace handseg::testing {

inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace handseg::testing
