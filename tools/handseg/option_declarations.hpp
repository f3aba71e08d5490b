#pragma once
// A command's options are declared once, in its --help text (usage.hpp): every line that
// starts with two spaces and "--" declares the options before its description, each followed
// by a value placeholder ("--out DIR", "--mirror yes|no") or not (a flag: "--quiet"); "[=V]"
// makes a flag that may carry a value ("--device[=URI]"). Arguments reads the flags and the
// allowed names from there, and a test checks the options the code reads and docs/cli.md
// against the same declarations (tests/tools/check_cli_options.py).

#include <string>
#include <vector>

namespace handseg::cli {

struct OptionDeclaration {
  std::string name;          // without the dashes
  bool takes_value = false;  // "--name VALUE"; false for flags
};

std::vector<OptionDeclaration> options_declared_in(const std::string& usage);

}  // namespace handseg::cli
