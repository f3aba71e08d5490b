#pragma once
// Small helpers shared by the subcommands: argument parsing, terminal logging, progress.

#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "handseg/core/error.hpp"
#include "handseg/core/log.hpp"
#include "closest_name.hpp"
#include "option_declarations.hpp"

namespace handseg::cli {

/// Thrown for a wrong command line: the tool prints the message and the command's usage.
struct UsageError : Error {
  using Error::Error;
};

/// Options as `--name value` or `--flag`; everything else is positional.
class Arguments {
 public:
  /// The options a command's --help text declares (option_declarations.hpp): its flags, and
  /// no option it does not declare.
  Arguments(const std::vector<std::string>& args, const std::string& usage)
      : Arguments(args, flags_of(options_declared_in(usage))) {
    std::vector<std::string> known;
    for (const auto& d : options_declared_in(usage)) known.push_back(d.name);
    allow_only(known);
  }

  Arguments(const std::vector<std::string>& args, const std::vector<std::string>& flags) {
    for (std::size_t i = 0; i < args.size(); ++i) {
      const std::string& a = args[i];
      if (a.size() > 2 && a.compare(0, 2, "--") == 0) {
        std::string name = a.substr(2), value;
        const auto eq = name.find('=');
        bool is_flag = false;
        for (const auto& f : flags) is_flag |= f == name;
        if (eq != std::string::npos) {
          value = name.substr(eq + 1);
          name = name.substr(0, eq);
        } else if (is_flag) {
          value = "1";
        } else {
          if (i + 1 >= args.size()) throw UsageError("option --" + name + " needs a value");
          value = args[++i];
        }
        options_[name] = value;
      } else {
        positional_.push_back(a);
      }
    }
  }

  const std::vector<std::string>& positional() const { return positional_; }
  bool has(const std::string& name) const { return options_.count(name) > 0; }
  std::string get(const std::string& name, const std::string& fallback = "") const {
    auto it = options_.find(name);
    return it == options_.end() ? fallback : it->second;
  }
  long long integer(const std::string& name, long long fallback) const {
    if (!has(name)) return fallback;
    try {
      std::size_t used = 0;
      const long long v = std::stoll(get(name), &used);
      if (used == get(name).size()) return v;
    } catch (const std::exception&) {
    }
    throw UsageError("option --" + name + " needs a whole number, not '" + get(name) + "'");
  }
  double number(const std::string& name, double fallback) const {
    if (!has(name)) return fallback;
    try {
      std::size_t used = 0;
      const double v = std::stod(get(name), &used);
      if (used == get(name).size()) return v;
    } catch (const std::exception&) {
    }
    throw UsageError("option --" + name + " needs a number, not '" + get(name) + "'");
  }
  /// Rejects options the command does not know (a typo must not pass silently).
  void allow_only(const std::vector<std::string>& known) const {
    for (const auto& [name, value] : options_) {
      bool ok = false;
      for (const auto& k : known) ok |= k == name;
      if (ok) continue;
      const std::optional<std::string> near = closest_name(name, known);
      throw UsageError("unknown option --" + name +
                       (near ? " (did you mean --" + *near + "?)" : ""));
    }
  }

 private:
  static std::vector<std::string> flags_of(const std::vector<OptionDeclaration>& declared) {
    std::vector<std::string> flags;
    for (const auto& d : declared)
      if (!d.takes_value) flags.push_back(d.name);
    return flags;
  }

  std::vector<std::string> positional_;
  std::map<std::string, std::string> options_;
};

/// Messages to stderr; progress as one updating line with an ETA.
class Terminal {
 public:
  explicit Terminal(bool quiet = false) : quiet_(quiet) {}

  LogCallback log() {
    return [this](LogLevel level, const std::string& message) {
      if (quiet_ && level != LogLevel::Warning) return;
      if (level == LogLevel::Debug) return;
      std::lock_guard<std::mutex> lock(mutex_);
      end_progress_line();
      std::fprintf(stderr, "%s%s\n", level == LogLevel::Warning ? "warning: " : "",
                   message.c_str());
    };
  }

  ProgressCallback progress() {
    return [this](std::size_t done, std::size_t total, const std::string& label) {
      if (quiet_) return;
      std::lock_guard<std::mutex> lock(mutex_);
      const auto now = std::chrono::steady_clock::now();
      if (label != label_ || done < last_done_) {
        label_ = label;
        start_ = now;
      }
      last_done_ = done;
      const double elapsed = std::chrono::duration<double>(now - start_).count();
      const double eta =
          done > 0 ? elapsed / static_cast<double>(done) * static_cast<double>(total - done) : 0.0;
      std::fprintf(stderr, "\r  %s %zu/%zu  elapsed %.0f s  eta %.0f s   ", label.c_str(), done,
                   total, elapsed, eta);
      open_line_ = true;
      if (done == total) end_progress_line();
      std::fflush(stderr);
    };
  }

 private:
  void end_progress_line() {
    if (open_line_) std::fprintf(stderr, "\n");
    open_line_ = false;
  }
  bool quiet_;
  std::mutex mutex_;
  bool open_line_ = false;
  std::string label_;
  std::size_t last_done_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

/// A subcommand: its name, a one-line summary, its usage text, and its entry point.
struct Command {
  const char* name;
  const char* summary;
  const char* usage;
  int (*run)(const std::vector<std::string>& args);
};

const std::vector<Command>& commands();

int run_features(const std::vector<std::string>& args);
int run_forest(const std::vector<std::string>& args);
int run_inspect(const std::vector<std::string>& args);
int run_register(const std::vector<std::string>& args);
int run_generate(const std::vector<std::string>& args);
int run_label(const std::vector<std::string>& args);
int run_train(const std::vector<std::string>& args);
int run_segment(const std::vector<std::string>& args);
int run_evaluate(const std::vector<std::string>& args);
int run_demo(const std::vector<std::string>& args);
int run_experiment(const std::vector<std::string>& args);
int run_live(const std::vector<std::string>& args);
int run_capture(const std::vector<std::string>& args);

}  // namespace handseg::cli
