#pragma once
// The library never prints: progress and messages go through this callback, which the
// command-line tool wires to the terminal. An empty callback means silence.

#include <functional>
#include <string>

namespace handseg {

enum class LogLevel { Debug, Info, Warning };

/// Receives a message. May be called from several threads at once: make it thread-safe.
using LogCallback = std::function<void(LogLevel, const std::string&)>;

/// Progress of long work: `done` of `total` steps finished, with a short label.
/// May be called from several threads at once.
using ProgressCallback =
    std::function<void(std::size_t done, std::size_t total, const std::string& label)>;

namespace detail {
inline void log(const LogCallback& callback, LogLevel level, const std::string& message) {
  if (callback) callback(level, message);
}
}  // namespace detail

}  // namespace handseg
