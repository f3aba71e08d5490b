// Reading the option declarations of a --help text.

#include "option_declarations.hpp"

#include <sstream>

namespace handseg::cli {

std::vector<OptionDeclaration> options_declared_in(const std::string& usage) {
  std::vector<OptionDeclaration> out;
  std::istringstream lines(usage);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("  --", 0) != 0) continue;
    // The declaration ends where the description begins: at two spaces.
    const std::string declaration = line.substr(2, line.find("  ", 2) - 2);
    std::istringstream tokens(declaration);
    std::vector<std::string> words;
    for (std::string w; tokens >> w;) words.push_back(w);
    for (std::size_t i = 0; i < words.size(); ++i) {
      std::string w = words[i];
      if (w.rfind("--", 0) != 0) continue;
      w = w.substr(2);
      OptionDeclaration d;
      const auto bracket = w.find('[');
      const auto equals = w.find('=');
      if (bracket != std::string::npos) {
        w = w.substr(0, bracket);  // "--device[=URI]": a flag that may carry a value
      } else if (equals != std::string::npos) {
        w = w.substr(0, equals);
        d.takes_value = true;
      } else {
        d.takes_value =
            i + 1 < words.size() && words[i + 1].rfind("--", 0) != 0 && words[i + 1] != "|";
      }
      d.name = w;
      out.push_back(d);
    }
  }
  return out;
}

}  // namespace handseg::cli
