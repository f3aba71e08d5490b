// Each command's options are declared once, in its --help text (tools/handseg/usage.hpp): the
// options the tool's code reads must be declared there, and docs/cli-reference.md, made from
// the same texts, must be up to date.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "option_declarations.hpp"
#include "support/run_cli.hpp"
#include "usage.hpp"

namespace handseg::cli {
namespace {

const std::filesystem::path kSource = HANDSEG_SOURCE_DIR;

std::string read(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

const std::vector<std::pair<std::string, const char*>>& commands() {
  static const std::vector<std::pair<std::string, const char*>> list = {
      {"features", usage::features},
      {"forest", usage::forest},
      {"live", usage::live},
      {"capture", usage::capture},
      {"inspect", usage::inspect},
      {"generate", usage::generate},
      {"train", usage::train},
      {"segment", usage::segment},
      {"evaluate", usage::evaluate},
      {"label", usage::label},
      {"experiment", usage::experiment},
      {"demo", usage::demo}};
  return list;
}

TEST(CliOptions, DeclarationsReadFlagsValuesAndOptionalValues) {
  const auto d = options_declared_in(
      "Options:\n  --out DIR   x\n  --quiet     y\n  --device[=URI]  z\n"
      "  --a N --b --c yes|no   w\n  --display | --no-display   v\n   --not-an-option\n");
  std::vector<std::string> got;
  for (const auto& o : d) got.push_back(o.name + (o.takes_value ? "=" : ""));
  EXPECT_EQ(got, (std::vector<std::string>{"out=", "quiet", "device", "a=", "b", "c=", "display",
                                           "no-display"}));
}

TEST(CliOptions, EveryCommandDeclaresEachOptionWithOneKind) {
  for (const auto& [command, usage] : commands()) {
    std::map<std::string, bool> kinds;
    const auto declared = options_declared_in(usage);
    EXPECT_FALSE(declared.empty()) << command;
    for (const auto& d : declared) {
      const auto [it, fresh] = kinds.emplace(d.name, d.takes_value);
      EXPECT_TRUE(fresh || it->second == d.takes_value)
          << command << " --" << d.name << " is declared as a flag and with a value";
    }
  }
}

TEST(CliOptions, TheToolReadsOnlyDeclaredOptions) {
  std::set<std::string> declared;
  for (const auto& [command, usage] : commands())
    for (const auto& d : options_declared_in(usage)) declared.insert(d.name);
  const std::regex read_option(R"re(\ba\.(?:has|get|integer|number)\("([a-z0-9-]+)")re");
  std::size_t reads = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSource / "tools" / "handseg")) {
    const std::string text = read(entry.path());
    for (std::sregex_iterator m(text.begin(), text.end(), read_option), end; m != end; ++m, ++reads)
      EXPECT_TRUE(declared.count((*m)[1])) << entry.path().filename() << " reads --" << (*m)[1]
                                           << ", which no command's --help declares";
  }
  EXPECT_GT(reads, 50u) << "a test that can fail: the tool's sources were found and read";
}

TEST(CliOptions, TheCommandReferenceIsMadeFromTheHelpTexts) {
  const testing::Outcome made = testing::run("help --markdown");
  ASSERT_EQ(made.status, 0) << made.output;
  const std::string file = read(kSource / "docs" / "cli-reference.md");
  EXPECT_TRUE(file == made.output)
      << "docs/cli-reference.md is out of date: run scripts/cli-reference.sh";
  for (const auto& [command, usage] : commands()) {
    EXPECT_NE(file.find("## handseg " + command), std::string::npos) << command;
    for (const auto& d : options_declared_in(usage))
      EXPECT_NE(file.find("--" + d.name), std::string::npos)
          << "docs/cli-reference.md does not show --" << d.name;
  }
}

}  // namespace
}  // namespace handseg::cli
