#pragma once
// The one exception type the library throws at its API boundaries.

#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace handseg {

/// Thrown for bad input (wrong image type, size mismatch, empty data, bad model file).
/// The message names the input and what is wrong with it.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

namespace detail {
template <class... Parts>
[[noreturn]] void fail(Parts&&... parts) {
  std::ostringstream out;
  (out << ... << std::forward<Parts>(parts));
  throw Error(out.str());
}
}  // namespace detail

}  // namespace handseg
