#pragma once
// What the CLI tests share: the program, the sample, a fresh scratch folder per test and
// the check of a one-line user-facing error.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "support/process.hpp"

namespace ossa::test {

inline const std::string kExe = OSSA_EXE;
inline const std::string kSample = std::string(OSSA_SOURCE_DIR) + "/assets/character.dae";

/// An empty folder OUT/cli/NAME ($OSSA_TEST_OUT, else ./test_out).
inline std::filesystem::path scratch(const std::string& name) {
  const char* env = std::getenv("OSSA_TEST_OUT");
  std::filesystem::path p = std::filesystem::path(env ? env : "test_out") / "cli" / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

/// Exit status 1 and exactly one stderr line "ossa: error: ..." containing `contains`.
inline void expectOneErrorLine(const ProcessResult& r, const std::string& contains) {
  EXPECT_TRUE(r.exited) << "killed by signal " << r.status;
  EXPECT_EQ(r.status, 1);
  auto lines = r.errLines();
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_EQ(lines[0].rfind("ossa: error: ", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find(contains), std::string::npos) << lines[0];
}

}  // namespace ossa::test
