#pragma once
// Helpers for the COLLADA importer tests: inline fixtures written to temp files.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "ossa/collada/collada_importer.hpp"

namespace ossa::test {

/// A scratch folder for this test binary (under OSSA_TEST_OUT when set).
inline std::filesystem::path scratchDir() {
  const char* out = std::getenv("OSSA_TEST_OUT");
  std::filesystem::path base = out && *out ? std::filesystem::path(out) : std::filesystem::temp_directory_path();
  std::filesystem::path dir = base / "collada_fixtures";
  std::filesystem::create_directories(dir);
  return dir;
}

/// Writes `text` to a fresh file named `name` (unique per call) and returns its path.
inline std::filesystem::path writeFixture(const std::string& text, const std::string& name = "fixture.dae") {
  static std::atomic<int> counter{0};
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string stem = info ? std::string(info->test_suite_name()) + "_" + info->name() : "fixture";
  std::filesystem::path dir = scratchDir() / (stem + "_" + std::to_string(counter++));
  std::filesystem::create_directories(dir);
  std::filesystem::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

inline Result<ModelAsset> importFile(const std::filesystem::path& p, const ImportOptions& o = {}) {
  return ColladaImporter().import(p, o);
}

/// Imports an inline document.
inline Result<ModelAsset> importText(const std::string& text, const ImportOptions& o = {}) {
  return importFile(writeFixture(text), o);
}

/// A complete document around `libraries` (everything inside <COLLADA>), with an asset block.
inline std::string doc(const std::string& libraries, const std::string& asset = "<up_axis>Y_UP</up_axis>") {
  return "<?xml version=\"1.0\"?>\n<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
         "<asset>" + asset + "</asset>\n" + libraries + "\n</COLLADA>\n";
}

inline std::string corpusDir() { return OSSA_CORPUS_DIR; }

inline bool hasWarning(const ModelAsset& a, const std::string& needle) {
  for (const std::string& w : a.warnings)
    if (w.find(needle) != std::string::npos) return true;
  return false;
}

}  // namespace ossa::test
