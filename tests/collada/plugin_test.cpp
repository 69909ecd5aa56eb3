// The plugin surface: name, extensions, sniff, and use through the registry.
#include "collada/collada_fixtures.hpp"
#include "collada/collada_test_support.hpp"

namespace ossa::test {
namespace {

TEST(ColladaPlugin, NameExtensionsSniff) {
  auto imp = makeColladaImporter();
  EXPECT_EQ(imp->name(), "collada");
  EXPECT_EQ(imp->extensions(), (std::vector<std::string>{".dae"}));
  EXPECT_TRUE(imp->sniff("<?xml version=\"1.0\"?>\n<COLLADA xmlns=\"...\">"));
  EXPECT_FALSE(imp->sniff("<?xml version=\"1.0\"?>\n<svg>"));
  EXPECT_FALSE(imp->sniff(""));
}

TEST(ColladaPlugin, ImportsThroughTheRegistry) {
  ImporterRegistry reg;
  reg.add(makeColladaImporter());
  auto path = writeFixture(kBase, "model.DAE");
  auto r = reg.import(path);
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_EQ(r->format, "collada");
  EXPECT_EQ(r->path, path);
  EXPECT_EQ(r->meshes.size(), 2u);
  EXPECT_TRUE(r->validate().ok());
}

TEST(ColladaPlugin, ImportIsRepeatableAndStateless) {
  auto imp = makeColladaImporter();
  auto path = writeFixture(kBase);
  auto a = imp->import(path, {});
  auto broken = imp->import(writeFixture("<COLLADA"), {});
  auto b = imp->import(path, {});
  ASSERT_TRUE(a.ok());
  ASSERT_FALSE(broken.ok());
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(a->meshes[0].positions, b->meshes[0].positions);
  EXPECT_EQ(a->warnings, b->warnings);
}

}  // namespace
}  // namespace ossa::test

namespace ossa::test {
namespace {

// The loadable module (target ossa_collada_plugin; test_collada does not depend
// on it, so this skips unless it was built).
TEST(ColladaPlugin, LoadsAsModule) {
  const std::filesystem::path module = std::filesystem::path(OSSA_BINARY_DIR) / "importers/collada/ossa_collada_plugin.so";
  if (!std::filesystem::exists(module)) GTEST_SKIP() << module << " not built (cmake --build ... --target ossa_collada_plugin)";
  ImporterRegistry reg;
  Status s = reg.loadModule(module);
  ASSERT_TRUE(s.ok()) << s.error().str();
  ASSERT_EQ(reg.importers().size(), 1u);
  EXPECT_EQ(reg.importers()[0]->name(), "collada");
  auto r = reg.import(writeFixture(kBase));
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_EQ(r->meshes.size(), 2u);
}

}  // namespace
}  // namespace ossa::test
