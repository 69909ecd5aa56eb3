// docs/cli.md against the program: every flag that `ossa --help` and each
// subcommand's --help print is documented, and every flag the page names exists.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <cctype>
#include <set>
#include <string>

#include "support/process.hpp"

namespace ossa {
namespace {

/// The long flags (--name) in `text`: "--", a lowercase letter, then letters, digits and
/// dashes, not preceded by a word character or a dash. (A scanner, not std::regex: GCC 12's
/// <regex> trips -Wmaybe-uninitialized under the sanitizers.)
std::set<std::string> longFlags(const std::string& text) {
  auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; };
  auto flagChar = [](char c) { return std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '-'; };
  std::set<std::string> out;
  for (std::size_t i = 0; i + 2 < text.size(); ++i) {
    if (text[i] != '-' || text[i + 1] != '-' || !std::islower(static_cast<unsigned char>(text[i + 2]))) continue;
    if (i > 0 && word(text[i - 1])) continue;
    std::size_t end = i + 2;
    while (end < text.size() && flagChar(text[end])) ++end;
    out.insert(text.substr(i, end - i));
    i = end - 1;
  }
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
