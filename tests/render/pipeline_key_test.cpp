// PipelineKey (engine/src/gpu/pipeline_key.hpp): every field packs and unpacks,
// distinct keys pack distinctly, and normalization folds only what builds the same pipeline.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "gpu/pipeline_key.hpp"

namespace ossa::gpu {
namespace {

/// Every combination of the fields' values (samples 1, 2, 4, 8), unnormalized.
std::vector<PipelineKey> everyKey() {
  std::vector<PipelineKey> keys;
  for (int v = 0; v < 4; ++v)
    for (int s = 0; s < 3; ++s)
      for (int c = 0; c < 2; ++c)
        for (int a = 0; a < 3; ++a)
          for (int bits = 0; bits < 4; ++bits)
            for (int p = 0; p < kMaxPrograms; ++p)
              for (std::uint8_t n : {1, 2, 4, 8}) {
                PipelineKey k;
                k.vertex = static_cast<VertexSource>(v);
                k.skinning = static_cast<PaletteLayout>(s);
                k.cull = static_cast<CullMode>(c);
                k.alpha = static_cast<AlphaMode>(a);
                k.depth_only = (bits & 1) != 0;
                k.receive_shadows = (bits & 2) != 0;
                k.program = static_cast<Program>(p);
                k.samples = n;
                keys.push_back(k);
              }
  return keys;
}

bool sameFields(const PipelineKey& a, const PipelineKey& b) {
  return a.vertex == b.vertex && a.skinning == b.skinning && a.cull == b.cull && a.alpha == b.alpha &&
         a.depth_only == b.depth_only && a.receive_shadows == b.receive_shadows && a.program == b.program &&
         a.samples == b.samples;
}

TEST(PipelineKey, PackingRoundTripsEveryField) {
  for (const PipelineKey& k : everyKey()) {
    const PipelineKey back = PipelineKey::unpack(k.pack());
    ASSERT_TRUE(sameFields(k, back)) << "key " << k.pack() << k.name();
  }
}

TEST(PipelineKey, DistinctKeysPackAndCompareDistinctly) {
  const std::vector<PipelineKey> keys = everyKey();
  std::set<std::uint32_t> packed;
  for (const PipelineKey& k : keys) packed.insert(k.pack());
  EXPECT_EQ(packed.size(), keys.size()) << "two different keys packed into the same bits";
  PipelineKey a, b;
  b.skinning = PaletteLayout::dual_quaternions_scaled;
  EXPECT_FALSE(a == b);
  b.skinning = a.skinning;
  EXPECT_TRUE(a == b);
  b.samples = 4;
  EXPECT_FALSE(a == b);
}

TEST(PipelineKey, NormalizationFoldsOnlyWhatCannotChangeThePipeline) {
  const auto mesh = [](bool skinned, PaletteLayout layout, bool cull, AlphaMode alpha) {
    return meshKey(skinned, layout, cull, alpha, false).normalized();
  };
  // A static mesh has no skinning method; a skinned one keeps it.
  EXPECT_TRUE(mesh(false, PaletteLayout::dual_quaternions, true, AlphaMode::opaque) ==
              mesh(false, PaletteLayout::matrices, true, AlphaMode::opaque));
  EXPECT_FALSE(mesh(true, PaletteLayout::dual_quaternions, true, AlphaMode::opaque) ==
               mesh(true, PaletteLayout::matrices, true, AlphaMode::opaque));
  // In a colour pass mask draws as opaque (lit.frag discards by the draw's mode); blend does not.
  EXPECT_TRUE(mesh(true, PaletteLayout::matrices, true, AlphaMode::mask) ==
              mesh(true, PaletteLayout::matrices, true, AlphaMode::opaque));
  EXPECT_FALSE(mesh(true, PaletteLayout::matrices, false, AlphaMode::blend) ==
               mesh(true, PaletteLayout::matrices, false, AlphaMode::opaque));
  // Depth only: two-sided, cutout or not.
  PipelineKey mask = meshKey(false, PaletteLayout::matrices, true, AlphaMode::mask, true);
  PipelineKey blend = meshKey(false, PaletteLayout::matrices, false, AlphaMode::blend, false);
  PipelineKey opaque = meshKey(false, PaletteLayout::matrices, false, AlphaMode::opaque, false);
  mask.depth_only = blend.depth_only = opaque.depth_only = true;
  EXPECT_TRUE(mask.normalized() == blend.normalized());
  EXPECT_FALSE(mask.normalized() == opaque.normalized());
  // lit_lod is its own pipeline in a colour pass, with the mesh fields; the shadow map draws
  // depth only, so there it is lit's.
  PipelineKey lod = meshKey(true, PaletteLayout::dual_quaternions, false, AlphaMode::mask, true);
  lod.program = Program::lit_lod;
  PipelineKey full = lod;
  full.program = Program::lit;
  EXPECT_FALSE(lod.normalized() == full.normalized());
  EXPECT_EQ(lod.normalized().skinning, PaletteLayout::dual_quaternions);
  EXPECT_EQ(lod.normalized().cull, CullMode::none);
  EXPECT_TRUE(lod.normalized().receive_shadows);
  EXPECT_EQ(lod.normalized().alpha, AlphaMode::opaque) << "lit.frag discards by the draw's mode";
  lod.depth_only = full.depth_only = true;
  EXPECT_TRUE(lod.normalized() == full.normalized());
  EXPECT_EQ(lod.normalized().program, Program::lit);
  // An added program ignores the mesh fields but not its vertex source or the sample count.
  const auto first = Program::added, second = static_cast<Program>(static_cast<int>(Program::added) + 1);
  PipelineKey added = programKey(first, VertexSource::none);
  added.cull = CullMode::back;
  added.alpha = AlphaMode::blend;
  added.receive_shadows = true;
  EXPECT_TRUE(added.normalized() == programKey(first, VertexSource::none));
  added.samples = 4;
  EXPECT_FALSE(added.normalized() == programKey(first, VertexSource::none));
  EXPECT_FALSE(programKey(first, VertexSource::none) == programKey(second, VertexSource::none));
  EXPECT_FALSE(programKey(first, VertexSource::none) == programKey(first, VertexSource::lines));
  // write_back keeps its skinning method.
  PipelineKey wb = programKey(Program::write_back, VertexSource::skinned);
  wb.skinning = PaletteLayout::dual_quaternions;
  EXPECT_FALSE(wb.normalized() == programKey(Program::write_back, VertexSource::skinned));
  // Normalizing twice changes nothing.
  for (const PipelineKey& k : everyKey()) ASSERT_TRUE(k.normalized() == k.normalized().normalized()) << k.name();
}

TEST(PipelineKey, NamesTellKeysApart) {
  std::set<std::string> names;
  std::set<std::uint32_t> packed;
  for (const PipelineKey& k : everyKey()) {
    const PipelineKey n = k.normalized();
    if (packed.insert(n.pack()).second) names.insert(n.name());
  }
  EXPECT_EQ(names.size(), packed.size()) << "two normalized keys share a debug name";
}

}  // namespace
}  // namespace ossa::gpu
