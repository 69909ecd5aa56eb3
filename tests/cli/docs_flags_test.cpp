// docs/cli.md against the program: every flag that `ossa --help` and each
// subcommand's --help print is documented, and every flag the page names exists.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <regex>
#include <set>
#include <string>

#include "support/process.hpp"

namespace ossa {
namespace {

/// The long flags (--name) in `text`.
std::set<std::string> longFlags(const std::string& text) {
  static const std::regex flag(R"((^|[^A-Za-z0-9_-])(--[a-z][a-z0-9-]*))");
  std::set<std::string> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), flag); it != std::sregex_iterator(); ++it)
    out.insert((*it)[2].str());
  return out;
}

/// The flags of the program and of every subcommand, from their --help.
std::set<std::string> helpFlags() {
  std::set<std::string> all;
  for (const char* sub : {"", "view", "render", "inspect", "pose"}) {
    std::vector<std::string> argv = {OSSA_EXE};
    if (*sub) argv.push_back(sub);
    argv.push_back("--help");
    const test::ProcessResult r = test::run(argv);
    EXPECT_EQ(r.status, 0) << sub << ": " << r.err;
    const std::set<std::string> f = longFlags(r.out);
    EXPECT_GT(f.size(), 1u) << sub << " --help lists no flags: " << r.out;
    all.insert(f.begin(), f.end());
  }
  return all;
}

TEST(DocsCli, EveryHelpFlagIsDocumentedAndEveryDocumentedFlagExists) {
  std::ifstream in(std::string(OSSA_SOURCE_DIR) + "/docs/cli.md");
  ASSERT_TRUE(in) << "docs/cli.md is missing";
  const std::string page{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const std::set<std::string> documented = longFlags(page);
  const std::set<std::string> real = helpFlags();
  ASSERT_TRUE(real.count("--help") && real.count("--clips") && real.count("--lod")) << "the help output changed shape";
  for (const std::string& f : real) EXPECT_TRUE(documented.count(f)) << f << " is in --help but not in docs/cli.md";
  for (const std::string& f : documented) EXPECT_TRUE(real.count(f)) << f << " is in docs/cli.md but no command has it";
}

TEST(DocsCli, FlagScanFindsFlagsAndSkipsLookalikes) {
  const std::set<std::string> f = longFlags("use --lod off, or `--cache DIR`; not a--b, x--y or ---");
  EXPECT_EQ(f, (std::set<std::string>{"--lod", "--cache"}));
}

}  // namespace
}  // namespace ossa
