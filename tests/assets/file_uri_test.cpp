// The path policy both importers share (ossa/assets/file_uri.hpp).
#include "ossa/assets/file_uri.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

TEST(FileUri, PercentEscapesDecodeAndInvalidOnesStay) {
  EXPECT_EQ(ossa::percentDecode("my%20tex%2Epng"), "my tex.png");
  EXPECT_EQ(ossa::percentDecode("a%2fb%2F"), "a/b/");
  EXPECT_EQ(ossa::percentDecode("100%zz%4"), "100%zz%4");  // not hex, and cut short
  EXPECT_EQ(ossa::percentDecode(""), "");
}

TEST(FileUri, RealPathInsideFollowsSymbolicLinks) {
  const fs::path root = fs::temp_directory_path() / "ossa_file_uri_test";
  fs::remove_all(root);
  fs::create_directories(root / "model" / "tex");
  std::ofstream(root / "model" / "tex" / "a.png") << "x";
  std::ofstream(root / "secret.png") << "y";
  fs::create_symlink(root / "secret.png", root / "model" / "escape.png");
  fs::create_symlink(root / "model" / "tex" / "a.png", root / "model" / "inside.png");
  const fs::path dir = root / "model";
  EXPECT_TRUE(ossa::realPathInside(dir, dir / "tex" / "a.png"));
  EXPECT_TRUE(ossa::realPathInside(dir, dir / "inside.png"));
  EXPECT_FALSE(ossa::realPathInside(dir, dir / "escape.png")) << "a link out of the folder is outside";
  EXPECT_FALSE(ossa::realPathInside(dir, dir / ".." / "secret.png"));
  fs::remove_all(root);
}
