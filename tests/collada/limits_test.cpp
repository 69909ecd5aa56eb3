// ImportLimits in the library: the registry refuses a file over
// max_file_bytes before reading it and checks every count after any plugin;
// the COLLADA importer stops at vertices/triangles as soon as it knows, and
// checks its Deadline. The CLI side is tests/cli/limits_test.cpp.
#include <filesystem>

#include "collada/collada_test_support.hpp"

namespace ossa::test {
namespace {

const std::filesystem::path kSample = std::filesystem::path(OSSA_SOURCE_DIR) / "assets" / "character.dae";

ImporterRegistry registry() {
  ImporterRegistry r;
  r.add(makeColladaImporter());
  return r;
}

TEST(ImportLimits, FileSizeAtTheLimitAndOnePast) {
  ImportOptions o;
  o.load_images = false;
  o.limits.max_file_bytes = std::filesystem::file_size(kSample);
  EXPECT_TRUE(registry().import(kSample, o).ok());
  o.limits.max_file_bytes -= 1;
  auto r = registry().import(kSample, o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::limit);
  EXPECT_EQ(r.error().file, kSample.string());
  EXPECT_NE(r.error().message.find("max_file_bytes = " + std::to_string(o.limits.max_file_bytes)), std::string::npos)
      << r.error().message;
}

TEST(ImportLimits, TheImporterAloneStopsAtVerticesAndTriangles) {
  ImportOptions o;
  o.load_images = false;
  o.limits.max_vertices = 3406;  // the sample's
  EXPECT_TRUE(importFile(kSample, o).ok());
  o.limits.max_vertices = 3405;
  auto v = importFile(kSample, o);
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.error().code, Errc::limit);
  EXPECT_NE(v.error().message.find("max_vertices = 3405"), std::string::npos) << v.error().message;
  o.limits.max_vertices = 0;
  o.limits.max_triangles = 5567;
  auto t = importFile(kSample, o);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.error().message.find("5568 triangles"), std::string::npos) << t.error().message;
}

TEST(ImportLimits, CheckImportLimitsCountsEverything) {
  ImportOptions o;
  o.load_images = false;
  auto a = importFile(kSample, o);
  ASSERT_TRUE(a.ok());
  ImportLimits l{0, 0, 0, 0, 0, 0, 0.0};
  EXPECT_TRUE(checkImportLimits(*a, l).ok());
  l.max_joints = 14;
  EXPECT_TRUE(checkImportLimits(*a, l).ok());
  l.max_joints = 13;
  auto j = checkImportLimits(*a, l);
  ASSERT_FALSE(j.ok());
  EXPECT_EQ(j.error().message, "the model has 14 joints, over the limit max_joints = 13");
  l.max_joints = 0;
  l.max_clips = 2;
  EXPECT_FALSE(checkImportLimits(*a, l).ok());
}

TEST(ImportLimits, ImportDeadline) {
  ImportOptions o;
  o.load_images = false;
  o.limits.import_seconds = 1e-9;
  auto r = registry().import(kSample, o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::limit);
  EXPECT_NE(r.error().message.find("import_seconds = 1e-09 s"), std::string::npos) << r.error().message;
  o.limits.import_seconds = 600;
  EXPECT_TRUE(registry().import(kSample, o).ok());
  EXPECT_FALSE(Deadline().expired());
  EXPECT_FALSE(Deadline::after(0.0).limited());
}

}  // namespace
}  // namespace ossa::test
