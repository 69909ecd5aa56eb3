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
