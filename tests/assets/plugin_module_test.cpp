// Loading the COLLADA importer as a run-time module, as a third-party plugin would be.
#include <gtest/gtest.h>

#include "ossa/assets/importer.hpp"

#ifdef OSSA_COLLADA_PLUGIN
namespace ossa {
namespace {

TEST(PluginModule, LoadsTheColladaModuleAndImportsWithIt) {
  ImporterRegistry registry;
  ASSERT_TRUE(registry.importers().empty());
  auto st = registry.loadModule(OSSA_COLLADA_PLUGIN);
  ASSERT_TRUE(st.ok()) << st.error().str();
  ASSERT_EQ(registry.importers().size(), 1u);
  EXPECT_EQ(registry.importers()[0]->name(), "collada");
  auto asset = registry.import(std::string(OSSA_SOURCE_DIR) + "/assets/character.dae");
  ASSERT_TRUE(asset) << asset.error().str();
  EXPECT_EQ(asset->format, "collada");
  EXPECT_EQ(asset->clips.size(), 3u);
  EXPECT_FALSE(asset->meshes.empty());
}

}  // namespace
}  // namespace ossa
#endif
